// What the OBJ, PLY and OFF readers have in common: each file holds one mesh,
// which becomes one Primitive, and the same rules decide when a file holds
// nothing pwmesh can use.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh {

// Wraps the primitive into a Scene, or fails (without the path prefix, which
// the caller adds) when it has no vertices or no triangles: OBJ, PLY and OFF
// have no document in which pwmesh could pass a point cloud through.
Result<Scene> finishSingleMeshScene(const std::string& path, const char* format, Primitive primitive,
                                    std::vector<std::string> warnings);

// double -> float without the undefined behaviour of an out-of-range cast:
// values beyond the float range become +-infinity (and are then rejected).
inline float toFloatSaturating(double d) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (d > kMax) return std::numeric_limits<float>::infinity();
  if (d < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(d);
}

// "face 812 uses vertex 40000, but only 35947 vertices exist"
std::string vertexOutOfRange(const std::string& where, int64_t index, uint64_t count);

// Appends a warning for faces dropped because they have fewer than 3 corners.
void warnShortFaces(std::vector<std::string>& warnings, uint64_t shortFaces);

}  // namespace pwmesh
