#include "single_mesh_scene.h"

#include <utility>

namespace pwmesh {

Result<Scene> finishSingleMeshScene(const std::string& path, const char* format, Primitive primitive,
                                    std::vector<std::string> warnings) {
  if (primitive.vertexCount() == 0) return errorStatus(StatusCode::ParseError, "the file has no vertices");
  if (primitive.triangleCount() == 0)
    return errorStatus(StatusCode::Unsupported, "the file has no faces (point clouds are not supported)");
  primitive.mesh = 0;
  primitive.primitive = 0;
  primitive.sourceIndexed = true;
  Scene scene;
  scene.sourcePath = path;
  scene.format = format;
  scene.primitives.push_back(std::move(primitive));
  scene.warnings = std::move(warnings);
  return scene;
}

std::string vertexOutOfRange(const std::string& where, int64_t index, uint64_t count) {
  return where + " uses vertex " + std::to_string(index) + ", but only " + std::to_string(count) +
         (count == 1 ? " vertex exists" : " vertices exist");
}

void warnShortFaces(std::vector<std::string>& warnings, uint64_t shortFaces) {
  if (shortFaces == 0) return;
  warnings.push_back("dropped " + std::to_string(shortFaces) + (shortFaces == 1 ? " face" : " faces") +
                     " with fewer than 3 vertices");
}

}  // namespace pwmesh
