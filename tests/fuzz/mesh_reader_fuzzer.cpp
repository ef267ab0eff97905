// libFuzzer target for the converter's file readers (OBJ, PLY, OFF, glTF, GLB),
// which take whatever file a user points `pwmesh convert` at. readScene reads a
// path, so the input goes to a file in a private temporary directory (an
// external glTF uri then resolves to nothing there). The first byte picks the
// extension (readScene sniffs the content first, the extension breaks ties).
// A scene that reads must be well formed (indices in range, attribute sizes
// right); a small one is then converted with the encoder, and the GLB that
// comes out must decode with the loader to its last level: the encoder must
// not write what its own decoder refuses. Broken invariants abort().
// Built by scripts/fuzz.sh with clang; replay_main.cpp runs it in every build.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pwmesh/gltf_converter.h"
#include "pwmesh/loader.h"
#include "pwmesh/scene_reader.h"

namespace {

void check(bool ok, const char* what, const std::string& detail = {}) {
  if (!ok) {
    std::fprintf(stderr, "mesh_reader_fuzzer: broken invariant: %s %s\n", what, detail.c_str());
    std::abort();
  }
}

const std::string& scratchDir() {
  static const std::string dir = [] {
    char pattern[] = "/tmp/pwmesh_fuzz_XXXXXX";
    check(mkdtemp(pattern) != nullptr, "mkdtemp");
    return std::string(pattern);
  }();
  return dir;
}

// Converting is slow (simplification, Hausdorff sampling): only small scenes.
constexpr size_t kMaxConvertTriangles = 2000;

void convertAndDecode(const pwmesh::Scene& scene) {
  pwmesh::ConvertOptions options;
  options.threads = 1;
  options.errorSamples = 64;
  pwmesh::Result<pwmesh::ConvertResult> converted = pwmesh::convertScene(scene, options);
  if (!converted) return;
  pwmesh::Result<pwmesh::ProgressiveAsset> asset =
      pwmesh::ProgressiveAsset::fromBytes(converted->glb.data(), converted->glb.size());
  check(asset.isOk(), "the converted GLB opens:", asset.isOk() ? "" : asset.status().message());
  for (size_t p = 0; p < asset->primitives().size(); ++p) {
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(p);
    check(mesh.isOk(), "a converted primitive opens:", mesh.isOk() ? "" : mesh.status().message());
    const pwmesh::Status status = mesh->decodeTo(mesh->levelCount() - 1);
    check(status.isOk(), "a converted primitive decodes:", status.message());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".obj", ".ply", ".off", ".gltf", ".glb"};
  const std::string path = scratchDir() + "/input" + kExtensions[data[0] % 5];
  FILE* file = std::fopen(path.c_str(), "wb");
  check(file != nullptr, "open the scratch file");
  check(std::fwrite(data + 1, 1, size - 1, file) == size - 1, "write the scratch file");
  std::fclose(file);

  pwmesh::Result<pwmesh::Scene> scene = pwmesh::readScene(path);
  std::remove(path.c_str());
  if (!scene) {
    check(scene.status().message().find('\n') == std::string::npos, "a one-line error:", scene.status().message());
    return 0;
  }
  size_t triangles = 0;
  for (const pwmesh::Primitive& p : scene->primitives) {
    const size_t vertices = p.positions.size() / 3;
    check(p.positions.size() % 3 == 0 && p.indices.size() % 3 == 0, "whole vertices and triangles");
    for (uint32_t i : p.indices) check(i < vertices, "index < vertex count");
    for (const pwmesh::VertexAttribute& a : p.attributes)
      check(a.values.size() == vertices * size_t(a.components), "attribute size", a.name);
    triangles += p.indices.size() / 3;
  }
  if (triangles <= kMaxConvertTriangles) convertAndDecode(*scene);
  return 0;
}
