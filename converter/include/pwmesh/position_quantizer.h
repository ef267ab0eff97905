// Position quantization on one cube for all axes, rounding to nearest: the
// same arithmetic as Draco's position quantization (float, origin = per-axis
// minimum, range = largest extent), so "lossless at Q" means the grid points
// Draco keeps at -qp Q.
#pragma once

#include <cstdint>
#include <vector>

#include "pwmesh/codec/format.h"

namespace pwmesh {

codec::QuantGrid computeQuantGrid(const float* positions, size_t vertexCount, int bits);
// Whether points can be put on `grid`. Finite positions can still span more
// than a float holds (range inf), or so little that grid steps per mesh unit
// overflow; quantizing would then turn inf or NaN into integers (undefined).
bool isQuantizable(const codec::QuantGrid& grid);
std::vector<int32_t> quantizePositions(const float* positions, size_t vertexCount, const codec::QuantGrid& grid);

}  // namespace pwmesh
