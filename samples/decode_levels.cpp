// Opens a converted .glb or .gltf and decodes each progressive primitive level
// by level, printing every level's counts, bytes and error as it goes.
//
//   decode_levels model.glb
#include <cstdio>

#include "pwmesh/loader.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: decode_levels model.glb\n");
    return 2;
  }
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::openFile(argv[1]);
  if (!asset) {
    std::fprintf(stderr, "decode_levels: %s\n", asset.status().message().c_str());
    return 1;
  }
  int exitCode = 0;
  for (size_t p = 0; p < asset->primitives().size(); ++p) {
    const pwmesh::PrimitiveInfo& info = asset->primitives()[p];
    std::printf("mesh %u primitive %u: %zu levels\n", info.mesh, info.primitive, info.levels.size());
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(p);
    if (!mesh) {
      std::fprintf(stderr, "decode_levels: %s\n", mesh.status().message().c_str());
      exitCode = 1;
      continue;
    }
    for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
      // All bytes are in memory: decodeTo fetches level k from the asset.
      pwmesh::Status status = mesh->decodeTo(k);
      if (!status) {
        std::fprintf(stderr, "decode_levels: %s\n", status.message().c_str());
        exitCode = 1;
        break;
      }
      const pwmesh::MeshView view = mesh->view();
      const pwmesh::LevelInfo& level = mesh->level(k);
      std::printf("  level %u: %u vertices, %u triangles, %llu bytes, error %g\n", k, view.vertexCount, view.triangleCount,
                  static_cast<unsigned long long>(level.byteLength), static_cast<double>(level.error));
    }
  }
  return exitCode;
}
