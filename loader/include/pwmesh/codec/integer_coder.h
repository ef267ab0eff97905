// Signed integers as exponent, top mantissa bit, remaining mantissa bits and
// sign. Written once as a template over the coder, so the encoder and the
// decoder cannot disagree about models or their order.
#pragma once

#include <cstdint>

#include "pwmesh/codec/entropy_models.h"

namespace pwmesh::codec {

constexpr int kExponentTreeBits = 5;  // exponents 0..31
constexpr int kMaxExponent = 24;      // |value| < 2^24; larger is a corrupt stream

struct IntegerModel {
  BitModel exponent[1 << kExponentTreeBits];
  BitModel topMantissa[kMaxExponent + 1];
  BitModel sign[3];  // by a hint of the sign: negative, none, positive
};

inline int bitLength(uint32_t v) {
  int n = 0;
  while (v) {
    ++n;
    v >>= 1;
  }
  return n;
}

// `signHint` (-1, 0, +1) selects the sign model.
// Encoder: codes `value` and returns it. Decoder: ignores `value`, returns the
// decoded one. `ok` is cleared when a decoder meets an impossible exponent.
template <class Coder>
int32_t codeInteger(Coder& coder, IntegerModel& m, int32_t value, bool& ok, int signHint = 0) {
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
  const int negative = coder.codeBit(m.sign[signHint + 1], value < 0 ? 1 : 0);
  return negative ? -static_cast<int32_t>(result) : static_cast<int32_t>(result);
}

}  // namespace pwmesh::codec
