// Placeholder: the readers land with the foundation issue.
#include "pwmesh/scene_reader.h"

namespace pwmesh {

Result<Scene> readScene(const std::string& path) { return errorStatus(StatusCode::Unsupported, path + ": reader not implemented yet"); }

}  // namespace pwmesh
