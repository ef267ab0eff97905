// Draco's position quantization grid, computed the way Draco 1.5.5's
// AttributeQuantizationTransform::ComputeParameters does (see the header).
#include <cmath>
#include <string>

#include "pwmesh/draco_baseline.h"

namespace pwmesh::draco_baseline {

Result<DracoGrid> positionGrid(const float* positions, size_t vertexCount, int bits) {
  if (bits < 1 || bits > 30)
    return errorStatus(StatusCode::InvalidArgument,
                       "position quantization must be 1..30 bits, got " + std::to_string(bits));
  if (vertexCount == 0 || positions == nullptr)
    return errorStatus(StatusCode::InvalidArgument, "a grid needs at least one position");

  float minimum[3], maximum[3];
  for (int c = 0; c < 3; ++c) minimum[c] = maximum[c] = positions[c];
  for (size_t v = 0; v < vertexCount; ++v) {
    for (int c = 0; c < 3; ++c) {
      const float value = positions[3 * v + c];
      if (!std::isfinite(value))
        return errorStatus(StatusCode::InvalidArgument,
                           "position " + std::to_string(v) + " is not finite");
      // Strict comparisons, as in Draco: the first of equal values (0.0 or -0.0) wins.
      if (value < minimum[c]) minimum[c] = value;
      if (value > maximum[c]) maximum[c] = value;
    }
  }

  DracoGrid grid{};
  grid.bits = bits;
  grid.range = 0.0f;
  for (int c = 0; c < 3; ++c) {
    grid.origin[c] = minimum[c];
    const float extent = maximum[c] - minimum[c];
    if (extent > grid.range) grid.range = extent;
  }
  // A single point (or all points equal): Draco uses a unit range.
  if (grid.range == 0.0f) grid.range = 1.0f;
  return grid;
}

}  // namespace pwmesh::draco_baseline
