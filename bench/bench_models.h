// What the benchmarks share: where the shared models are, and reading one
// single-primitive model.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "pwmesh/scene_reader.h"

namespace pwmesh_bench {

// PWMESH_SHARED_MODELS, or ../shared/models beside the source tree.
inline std::string modelsDir() {
  if (const char* env = std::getenv("PWMESH_SHARED_MODELS")) return env;
  return std::string(PWMESH_SOURCE_DIR) + "/../shared/models";
}

// The positions and indices of a model with exactly one primitive; false otherwise.
inline bool readSingleMesh(const std::string& path, std::vector<float>& positions, std::vector<uint32_t>& indices) {
  pwmesh::Result<pwmesh::Scene> scene = pwmesh::readScene(path);
  if (!scene || scene->primitives.size() != 1) return false;
  positions = std::move(scene->primitives[0].positions);
  indices = std::move(scene->primitives[0].indices);
  return !indices.empty();
}

}  // namespace pwmesh_bench
