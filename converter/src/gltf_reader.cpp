// Placeholder: the glTF reader lands with the foundation issue.
#include "pwmesh/scene_reader.h"

namespace pwmesh {

Result<Scene> readGltf(const std::string& path) { return errorStatus(StatusCode::Unsupported, path + ": glTF reader not implemented yet"); }

}  // namespace pwmesh
