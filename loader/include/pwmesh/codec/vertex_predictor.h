// Where a refinement level predicts each new vertex c of a split edge a-b:
// between the edge's midpoint and the centroid of c's ring, by a weight t the
// level chooses, plus, on levels that ask for it, a curvature term u from the
// umbrella Laplacians of a and b. Every step is integer arithmetic, so the
// encoder and every decoder predict the same grid point. Appendix A.7.6 of the
// extension spec describes the same computation.
#pragma once

#include <algorithm>
#include <cstdint>

#include "pwmesh/codec/mesh_state.h"

namespace pwmesh::codec {

constexpr int kPredictorWeights = 9;     // t: the ring centroid's weight against the midpoint, 0..8 eighths
constexpr int kCurvatureWeightBits = 3;  // u: the curvature term's weight, 1..8 sixteenths, coded as u - 1
constexpr int kMaxCurvatureWeight = 1 << kCurvatureWeightBits;
constexpr int kMaxRingWalk = 256;        // a one-ring with more neighbours gets no curvature term

// What the prediction of one new vertex needs.
struct PredictionInputs {
  int64_t ends[3] = {0, 0, 0};   // pos[a] + pos[b]
  int64_t sum[3] = {0, 0, 0};    // the sum of c's ring: a, b and both sides' polygon vertices
  int64_t ring = 2;              // the ring's size
  int64_t ringProduct = 1;       // na * nb, the sizes of the one-rings of a and b (1 without a curvature term)
  int64_t curve[3] = {0, 0, 0};  // na nb (pos[a] + pos[b]) - nb Sa - na Sb: 2 na nb times the mean Laplacian of a and b
};

// The size and sum of the one-ring of from(h), walking round it from h.
// False at a boundary or a non-manifold edge, or past kMaxRingWalk
// neighbours: the vertex then gets no curvature term.
inline bool oneRingSum(const MeshState& m, uint32_t h, int64_t sum[3], int64_t& count) {
  int64_t s[3] = {0, 0, 0};
  uint32_t e = h;
  for (int n = 1; n <= kMaxRingWalk; ++n) {
    const int32_t* p = &m.positions[3 * size_t(m.to(e))];
    for (int k = 0; k < 3; ++k) s[k] += p[k];
    const int32_t back = m.twins[prevHalfEdge(e)];  // the half-edge after e round from(h)
    if (back < 0) return false;
    e = static_cast<uint32_t>(back);
    if (e == h) {
      std::copy_n(s, 3, sum);
      count = n;
      return true;
    }
  }
  return false;
}

// The inputs for the split of half-edge h (a -> b), whose sides' polygons are
// P0[0..m0+1] and P1[0..m1+1] (m1 = 0 on a boundary edge). The one-rings are
// walked only when the level uses a curvature term.
// Inlined into its callers on GCC and Clang: out of line, it cost the decoder
// 1.4% more instructions on feline (callgrind).
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
inline void gatherPredictionInputs(const MeshState& m, uint32_t h, const uint32_t* P0, int m0, const uint32_t* P1, int m1,
                                   bool curvature, PredictionInputs& in) {
  const int32_t* pa = &m.positions[3 * size_t(m.from(h))];
  const int32_t* pb = &m.positions[3 * size_t(m.to(h))];
  for (int k = 0; k < 3; ++k) in.sum[k] = in.ends[k] = int64_t(pa[k]) + pb[k];
  for (int j = 1; j <= m0; ++j)
    for (int k = 0; k < 3; ++k) in.sum[k] += m.positions[3 * size_t(P0[j]) + size_t(k)];
  for (int j = 1; j <= m1; ++j)
    for (int k = 0; k < 3; ++k) in.sum[k] += m.positions[3 * size_t(P1[j]) + size_t(k)];
  in.ring = m0 + m1 + 2;
  in.ringProduct = 1;
  std::fill_n(in.curve, 3, int64_t(0));
  int64_t sa[3], sb[3], na = 0, nb = 0;
  // next(h) leaves b in h's triangle.
  if (!curvature || !oneRingSum(m, h, sa, na) || !oneRingSum(m, nextHalfEdge(h), sb, nb)) return;
  in.ringProduct = na * nb;
  for (int k = 0; k < 3; ++k) in.curve[k] = in.ringProduct * in.ends[k] - nb * sa[k] - na * sb[k];
}

// floor(n / d) for d > 0.
inline int64_t floorDivide(int64_t n, int64_t d) { return n >= 0 ? n / d : -((-n + d - 1) / d); }

// round(midpoint + t/8 (centroid - midpoint) + u/16 Laplacian) on axis k,
// halves rounded up, clamped to the grid. With positions below 2^20, rings of
// at most 2 kMaxSideVertices + 2 and one-rings of at most kMaxRingWalk, every
// term stays below 2^50.
inline int32_t predictAxis(const PredictionInputs& in, int k, int t, int u, int32_t maxValue) {
  const int64_t nn = in.ringProduct, e = in.ends[k];
  const int64_t numerator = 16 * in.ring * nn * e + t * (4 * nn * in.sum[k] - 2 * in.ring * nn * e) + u * in.ring * in.curve[k] +
                            16 * in.ring * nn;
  const int64_t v = floorDivide(numerator, 32 * in.ring * nn);
  return static_cast<int32_t>(std::clamp<int64_t>(v, 0, maxValue));
}

}  // namespace pwmesh::codec
