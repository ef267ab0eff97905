// The lifting update step (stream flag kFlagLifting). When the encoder takes a
// level's new vertices out, it also moves each split edge's two ends by a
// fraction of the detail it just computed, so that the coarser mesh follows the
// finer surface instead of only sampling it. A decoder undoes the move exactly
// before it predicts: the coarse levels are closer to the surface (a quarter
// less error on the shared models), and the final level is still lossless.
// Appendix A.7.9 of the extension spec describes the same steps.
#pragma once

#include <cstdint>

#include "pwmesh/codec/format.h"
#include "pwmesh/codec/vertex_predictor.h"

namespace pwmesh::codec {

constexpr int kLiftingWeightBits = 3;  // lambda: 1..8 sixteenths, coded as lambda - 1
constexpr int kMaxLiftingWeight = 1 << kLiftingWeightBits;
// The weight pwmesh's encoder uses: 4/16 of each detail to each end. 3/16 to
// 5/16 were within 1% of each other on horse; 8/16 undoes the gain.
constexpr int kDefaultLiftingWeight = 4;

// How far one detail moves each end of its split edge, in grid units:
// round(lambda / 16 * detail), halves rounded up. `detail` is the coded
// coefficient times 2^shift (its vertex's adaptive precision).
inline int64_t liftingMove(int lambda, int64_t detail) { return floorDivide(lambda * detail + 8, 16); }

// The positions a lifted stream's levels may hold before the last one: one
// grid span either side of the grid, [-(max + 1), 2 max + 1]. The last level
// lies on the grid itself, like every level of a stream without lifting.
struct PositionBounds {
  int64_t low = 0, high = 0;
};
// `maxValue` is the grid's largest coordinate, QuantGrid::maxValue().
inline PositionBounds positionBounds(uint32_t maxValue, bool lifting, bool finalLevel) {
  const int64_t max = maxValue;
  if (!lifting || finalLevel) return {0, max};
  return {-(max + 1), 2 * max + 1};
}

}  // namespace pwmesh::codec
