#include "pwmesh/mesh_writer.h"

#include <cctype>
#include <cstdio>
#include <memory>
#include <string>

namespace pwmesh {
namespace {

bool endsWith(const std::string& s, const char* suffix) {
  const std::string x(suffix);
  if (s.size() < x.size()) return false;
  for (size_t i = 0; i < x.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - x.size() + i])) != x[i]) return false;
  return true;
}

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};

}  // namespace

Status writeMeshFile(const std::string& path, const float* positions, uint32_t vertexCount, const uint32_t* triangles,
                     uint32_t triangleCount) {
  const bool ply = endsWith(path, ".ply");
  if (!ply && !endsWith(path, ".obj")) return Status(StatusCode::InvalidArgument, path + ": write .ply or .obj");
  std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "wb"));
  if (!f) return Status(StatusCode::IoError, path + ": cannot open for writing");
  bool ok = true;
  if (ply) {
    ok = std::fprintf(f.get(),
                      "ply\nformat binary_little_endian 1.0\ncomment written by pwmesh\nelement vertex %u\n"
                      "property float x\nproperty float y\nproperty float z\nelement face %u\n"
                      "property list uchar uint vertex_indices\nend_header\n",
                      vertexCount, triangleCount) > 0;
    // x86 and ARM are little-endian, as the header says; write the bytes as they are.
    ok = ok && std::fwrite(positions, sizeof(float), 3 * size_t(vertexCount), f.get()) == 3 * size_t(vertexCount);
    for (uint32_t t = 0; ok && t < triangleCount; ++t) {
      const unsigned char three = 3;
      ok = std::fwrite(&three, 1, 1, f.get()) == 1 && std::fwrite(triangles + 3 * size_t(t), sizeof(uint32_t), 3, f.get()) == 3;
    }
  } else {
    ok = std::fprintf(f.get(), "# written by pwmesh\n") > 0;
    for (uint32_t v = 0; ok && v < vertexCount; ++v)
      ok = std::fprintf(f.get(), "v %.9g %.9g %.9g\n", positions[3 * size_t(v)], positions[3 * size_t(v) + 1], positions[3 * size_t(v) + 2]) > 0;
    for (uint32_t t = 0; ok && t < triangleCount; ++t)
      ok = std::fprintf(f.get(), "f %u %u %u\n", triangles[3 * size_t(t)] + 1, triangles[3 * size_t(t) + 1] + 1, triangles[3 * size_t(t) + 2] + 1) > 0;
  }
  if (!ok || std::fflush(f.get()) != 0) return Status(StatusCode::IoError, path + ": write failed");
  return Status::ok();
}

}  // namespace pwmesh
