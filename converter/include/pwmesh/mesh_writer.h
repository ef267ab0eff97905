// Writing a bare triangle mesh as PLY (binary little-endian) or OBJ, for
// looking at decoded levels in any viewer.
#pragma once

#include <cstdint>
#include <string>

#include "pwmesh/status.h"

namespace pwmesh {

// Picks the format from the extension: .ply or .obj.
Status writeMeshFile(const std::string& path, const float* positions, uint32_t vertexCount, const uint32_t* triangles,
                     uint32_t triangleCount);

}  // namespace pwmesh
