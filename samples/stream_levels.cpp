// Reads a model the way a browser or a streaming engine would: in byte ranges,
// as HTTP Range requests deliver them. The base mesh is ready after the first
// level's range; each further range refines it, and the delta says what to
// upload.
//
//   stream_levels model.glb                   one .glb, read in ranges
//   stream_levels --split-levels model.glb    levels in .bin files of their own
//                                             (pwmesh convert --split-levels; a .gltf works too)
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "pwmesh/loader.h"

// Stands in for an HTTP Range request: `length` bytes of `path` from `offset`.
static std::vector<uint8_t> fetchRange(const std::string& path, uint64_t offset, uint64_t length) {
  std::ifstream file(path, std::ios::binary);
  std::vector<uint8_t> bytes(length);
  file.seekg(static_cast<std::streamoff>(offset));
  file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(length));
  bytes.resize(file ? length : static_cast<size_t>(file.gcount()));
  return bytes;
}

static uint64_t fileSize(const std::string& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  return file ? static_cast<uint64_t>(file.tellg()) : 0;
}

int main(int argc, char** argv) {
  const bool splitLevels = argc == 3 && std::strcmp(argv[1], "--split-levels") == 0;
  if (argc != 2 && !splitLevels) {
    std::fprintf(stderr, "usage: stream_levels model.glb | stream_levels --split-levels model.glb|model.gltf\n");
    return 2;
  }
  const std::string path = argv[argc - 1];
  const std::string directory = path.substr(0, path.find_last_of('/') + 1);

  // 1. The document: a .glb's first 20 bytes say how long its JSON is (the
  //    levels come after it); a .gltf is only JSON and is fetched whole.
  std::vector<uint8_t> document = fetchRange(path, 0, 20);
  pwmesh::Result<uint64_t> jsonEnd = pwmesh::glbPrefixSize(document.data(), document.size());
  document = fetchRange(path, 0, jsonEnd ? *jsonEnd : fileSize(path));
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = pwmesh::ProgressiveAsset::fromBytes(document.data(), document.size());
  if (!asset) {
    std::fprintf(stderr, "stream_levels: %s: %s\n", path.c_str(), asset.status().message().c_str());
    return 1;
  }

  // 2. One range per level, coarsest first.
  for (size_t p = 0; p < asset->primitives().size(); ++p) {
    pwmesh::Result<pwmesh::ProgressiveMesh> mesh = asset->createMesh(p);
    if (!mesh) {
      std::fprintf(stderr, "stream_levels: %s\n", mesh.status().message().c_str());
      return 1;
    }
    std::printf("primitive %zu (mesh %u)\n", p, mesh->info().mesh);
    for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
      const pwmesh::LevelInfo& level = mesh->level(k);
      if (splitLevels && level.uri.empty()) {
        std::fprintf(stderr, "stream_levels: level %u is not in a file of its own\n", k);
        return 1;
      }
      // An empty uri means the .glb itself; otherwise a file next to it (the
      // loader has refused URIs that are absolute or climb out with "..").
      const std::string source = level.uri.empty() ? path : directory + level.uri;
      const std::vector<uint8_t> bytes = fetchRange(source, level.byteOffset, level.byteLength);
      pwmesh::Status status = mesh->decodeNext(bytes.data(), bytes.size());
      if (!status) {
        std::fprintf(stderr, "stream_levels: %s: level %u: %s\n", source.c_str(), k, status.message().c_str());
        return 1;
      }
      // What an engine uploads: the new vertices, the rewritten and the new triangles.
      const pwmesh::MeshDelta delta = mesh->delta();
      std::printf("  range %llu+%llu -> level %u: %u vertices (+%u), %u triangles (+%u, %u rewritten)\n",
                  static_cast<unsigned long long>(level.byteOffset), static_cast<unsigned long long>(level.byteLength), k,
                  mesh->view().vertexCount, delta.appendedVertices.count, mesh->view().triangleCount, delta.appendedTriangles.count,
                  delta.rewrittenTriangleCount);
    }
  }
  return 0;
}
