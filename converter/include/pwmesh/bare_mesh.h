// A mesh reduced to what the geometry codec sees: positions and triangles.
#pragma once

#include <cstdint>
#include <vector>

#include "pwmesh/mesh.h"

namespace pwmesh {

struct BareMesh {
  std::vector<float> positions;     // 3 per vertex
  std::vector<uint32_t> triangles;  // 3 per triangle
  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
  uint32_t triangleCount() const { return static_cast<uint32_t>(triangles.size() / 3); }
};

// The primitive's positions and triangles. When the primitive carries other
// attributes, vertices that were split only for them (bit-identical positions)
// are welded back, so the surface is coded once; without attributes the
// vertices are kept exactly as they are.
BareMesh bareMeshOf(const Primitive& primitive);

}  // namespace pwmesh
