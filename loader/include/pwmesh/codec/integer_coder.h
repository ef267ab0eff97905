// Signed integers as exponent, top mantissa bit, remaining mantissa bits and
// sign. Written once as a template over the coder, so the encoder and the
// decoder cannot disagree about models or their order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include "pwmesh/codec/entropy_models.h"

namespace pwmesh::codec {

constexpr int kExponentTreeBits = 5;  // exponents 0..31
constexpr int kMaxExponent = 24;      // |value| < 2^24; larger is a corrupt stream

// Sign models, by a context the caller picks: 0, 1 and 2 for a hint that the
// value is negative, no hint, positive; the refinement's coefficients use the
// others too (refinement.h, coefficientSignContext).
constexpr int kSignContexts = 15;
constexpr int kNoSignHint = 1;

struct IntegerModel {
  BitModel exponent[1 << kExponentTreeBits];
  BitModel topMantissa[kMaxExponent + 1];
  BitModel sign[kSignContexts];
};

inline int bitLength(uint32_t v) {
  int n = 0;
  while (v) {
    ++n;
    v >>= 1;
  }
  return n;
}

// Starts m's exponent tree from a guess instead of from even odds: exponents
// weighted 2^12 >> |e - mode| (plus 1; exponents above kMaxExponent weigh 1),
// and each node's probability of a 0 the weight of its lower half over its
// whole subtree. Small meshes code too few values to learn the models from
// scratch; this guess saves 1.5 to 4% of them. `uses` starts at 4, so the
// models still adapt fast.
inline void setExponentPrior(IntegerModel& m, int mode) {
  uint32_t weight[1 << kExponentTreeBits];
  for (int e = 0; e < (1 << kExponentTreeBits); ++e) {
    weight[e] = e > kMaxExponent ? 1u : (4096u >> std::min(std::abs(e - mode), 12)) + 1u;
  }
  for (unsigned node = 1; node < (1u << kExponentTreeBits); ++node) {
    const int depth = bitLength(node) - 1;
    const unsigned span = (1u << kExponentTreeBits) >> depth, first = (node - (1u << depth)) * span;
    uint32_t lower = 0, all = 0;
    for (unsigned e = first; e < first + span; ++e) {
      all += weight[e];
      if (e < first + span / 2) lower += weight[e];
    }
    const uint32_t p = static_cast<uint32_t>(uint64_t(lower) * kProbOne / all);
    m.exponent[node].p = static_cast<uint16_t>(std::clamp<uint32_t>(p, 64, kProbOne - 64));
    m.exponent[node].uses = 4;
  }
}

// `signContext` (0 .. kSignContexts - 1) selects the sign model.
// Encoder: codes `value` and returns it. Decoder: ignores `value`, returns the
// decoded one. `ok` is cleared when a decoder meets an impossible exponent.
template <class Coder>
int32_t codeInteger(Coder& coder, IntegerModel& m, int32_t value, bool& ok, int signContext = kNoSignHint) {
  const uint32_t mag = value < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(value)) : static_cast<uint32_t>(value);
  const int e = Coder::kIsEncoder ? bitLength(mag) : 0;
  unsigned node = 1;
  for (int i = kExponentTreeBits - 1; i >= 0; --i) {
    const int b = coder.codeBit(m.exponent[node], (e >> i) & 1);
    node = (node << 1) | static_cast<unsigned>(b);
  }
  const int exponent = static_cast<int>(node) - (1 << kExponentTreeBits);
  if (exponent == 0) return 0;
  if (exponent > kMaxExponent) {
    ok = false;
    return 0;
  }
  uint32_t result = 1;
  if (exponent >= 2) {
    const int top = coder.codeBit(m.topMantissa[exponent], static_cast<int>((mag >> (exponent - 2)) & 1u));
    result = (result << 1) | static_cast<uint32_t>(top);
    if (exponent >= 3) {
      const int rest = exponent - 2;
      result = (result << rest) | coder.codeDirect(rest, mag & ((1u << rest) - 1u));
    }
  }
  const int negative = coder.codeBit(m.sign[signContext], value < 0 ? 1 : 0);
  return negative ? -static_cast<int32_t>(result) : static_cast<int32_t>(result);
}

}  // namespace pwmesh::codec
