// Writes every level of every progressive primitive as an OBJ file, e.g. to
// look at the levels in a mesh viewer.
//
//   export_lods model.glb out/    writes out/model_m0_p0_level0.obj, ...
#include <cstdio>
#include <string>

#include "pwmesh/loader.h"

static bool writeObj(const std::string& path, const pwmesh::MeshView& view) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  for (uint32_t v = 0; v < view.vertexCount; ++v)
    std::fprintf(f, "v %.9g %.9g %.9g\n", view.positions[3 * v], view.positions[3 * v + 1], view.positions[3 * v + 2]);
  // One glTF vertex is one OBJ vertex, so the same index serves v, vt and vn.
  const pwmesh::AttributeView* uv = view.findAttribute("TEXCOORD_0");
  const pwmesh::AttributeView* normal = view.findAttribute("NORMAL");
  for (uint32_t v = 0; uv && v < view.vertexCount; ++v) std::fprintf(f, "vt %.9g %.9g\n", uv->data[2 * v], 1 - uv->data[2 * v + 1]);
  for (uint32_t v = 0; normal && v < view.vertexCount; ++v)
    std::fprintf(f, "vn %.9g %.9g %.9g\n", normal->data[3 * v], normal->data[3 * v + 1], normal->data[3 * v + 2]);
  for (uint32_t t = 0; t < view.triangleCount; ++t) {
    std::fprintf(f, "f");
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = view.indices[3 * t + k] + 1;
      if (uv && normal) std::fprintf(f, " %u/%u/%u", i, i, i);
      else if (uv) std::fprintf(f, " %u/%u", i, i);
      else if (normal) std::fprintf(f, " %u//%u", i, i);
      else std::fprintf(f, " %u", i);
    }
    std::fprintf(f, "\n");
  }
  return std::fclose(f) == 0;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: export_lods model.glb output-directory\n");
    return 2;
  }
  const std::string input = argv[1];
  const size_t slash = input.find_last_of('/') + 1;
  const std::string stem = input.substr(slash, input.find_last_of('.') - slash);
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::openFile(input);
  if (!asset) {
    std::fprintf(stderr, "export_lods: %s\n", asset.status().message().c_str());
    return 1;
  }
  for (size_t p = 0; p < asset->primitives().size(); ++p) {
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(p);
    if (!mesh) {
      std::fprintf(stderr, "export_lods: %s\n", mesh.status().message().c_str());
      return 1;
    }
    const pwmesh::PrimitiveInfo& info = mesh->info();
    for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
      pwmesh::Status status = mesh->decodeTo(k);
      if (!status) {
        std::fprintf(stderr, "export_lods: %s\n", status.message().c_str());
        return 1;
      }
      const std::string out = std::string(argv[2]) + "/" + stem + "_m" + std::to_string(info.mesh) + "_p" +
                              std::to_string(info.primitive) + "_level" + std::to_string(k) + ".obj";
      if (!writeObj(out, mesh->view())) {
        std::fprintf(stderr, "export_lods: %s: cannot write\n", out.c_str());
        return 1;
      }
      std::printf("%s: %u vertices, %u triangles\n", out.c_str(), mesh->view().vertexCount, mesh->view().triangleCount);
    }
  }
  return 0;
}
