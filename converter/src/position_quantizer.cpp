#include "pwmesh/position_quantizer.h"

#include <algorithm>
#include <cmath>

namespace pwmesh {

codec::QuantGrid computeQuantGrid(const float* positions, size_t vertexCount, int bits) {
  codec::QuantGrid grid;
  grid.bits = bits;
  float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t v = 0; v < vertexCount; ++v)
    for (int k = 0; k < 3; ++k) {
      const float x = positions[3 * v + size_t(k)];
      if (v == 0 || x < lo[k]) lo[k] = x;
      if (v == 0 || x > hi[k]) hi[k] = x;
    }
  float range = 0;
  for (int k = 0; k < 3; ++k) {
    grid.origin[k] = lo[k];
    range = std::max(range, hi[k] - lo[k]);
  }
  grid.range = range > 0 ? range : 1.0f;
  return grid;
}

bool isQuantizable(const codec::QuantGrid& grid) {
  return std::isfinite(grid.range) && std::isfinite(static_cast<float>(grid.maxValue()) / grid.range);
}

std::vector<int32_t> quantizePositions(const float* positions, size_t vertexCount, const codec::QuantGrid& grid) {
  std::vector<int32_t> q(3 * vertexCount);
  const float inverseDelta = static_cast<float>(grid.maxValue()) / grid.range;
  for (size_t i = 0; i < 3 * vertexCount; ++i) {
    const float value = (positions[i] - grid.origin[i % 3]) * inverseDelta;
    q[i] = static_cast<int32_t>(std::floor(value + 0.5f));
  }
  return q;
}

}  // namespace pwmesh
