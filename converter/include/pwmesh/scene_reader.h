// Reading meshes from files: OBJ, PLY, OFF and glTF 2.0 (.gltf, .glb).
// Every error names the file and the problem in one line.
#pragma once

#include <string>

#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh {

// Picks the reader from the file's content (magic) and extension.
Result<Scene> readScene(const std::string& path);

Result<Scene> readObj(const std::string& path);
Result<Scene> readPly(const std::string& path);
Result<Scene> readOff(const std::string& path);
Result<Scene> readGltf(const std::string& path);  // .gltf or .glb

}  // namespace pwmesh
