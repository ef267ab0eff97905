#include "pwmesh/bare_mesh.h"

#include <cstring>
#include <unordered_map>

namespace pwmesh {
namespace {

struct PositionKey {
  uint32_t bits[3];
  bool operator==(const PositionKey& o) const { return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2]; }
};
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t b : k.bits) h = (h ^ b) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

}  // namespace

BareMesh bareMeshOf(const Primitive& primitive) {
  BareMesh out;
  if (primitive.attributes.empty()) {
    out.positions = primitive.positions;
    out.triangles = primitive.indices;
    return out;
  }
  const uint32_t n = primitive.vertexCount();
  std::unordered_map<PositionKey, uint32_t, PositionHash> first;
  first.reserve(n);
  std::vector<uint32_t> remap(n);
  for (uint32_t v = 0; v < n; ++v) {
    PositionKey key;
    std::memcpy(key.bits, &primitive.positions[3 * size_t(v)], sizeof key.bits);
    auto [it, inserted] = first.emplace(key, out.vertexCount());
    if (inserted) out.positions.insert(out.positions.end(), &primitive.positions[3 * size_t(v)], &primitive.positions[3 * size_t(v)] + 3);
    remap[v] = it->second;
  }
  out.triangles.reserve(primitive.indices.size());
  for (uint32_t i : primitive.indices) out.triangles.push_back(i < n ? remap[i] : i);
  return out;
}

}  // namespace pwmesh
