// An oriented triangle in a form that compares equal for equal triangles:
// rotated to start at its smallest vertex (the orientation is kept).
#pragma once

#include <array>
#include <cstdint>

namespace pwmesh {

using OrientedTriangle = std::array<uint32_t, 3>;

inline OrientedTriangle rotatedToSmallest(const OrientedTriangle& t) {
  const int first = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
  return {t[size_t(first)], t[size_t((first + 1) % 3)], t[size_t((first + 2) % 3)]};
}

}  // namespace pwmesh
