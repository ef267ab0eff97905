#include "pwmesh/referenced_vertices.h"

#include <vector>

namespace pwmesh {

const Primitive& referencedVerticesOf(const Primitive& p, Primitive& storage, uint32_t* unreferenced) {
  // Each used vertex's number among the kept ones (0 marks it used until it is numbered).
  std::vector<uint32_t> newIndex(p.vertexCount(), UINT32_MAX);
  for (uint32_t v : p.indices)
    if (v < newIndex.size()) newIndex[v] = 0;
  uint32_t kept = 0;
  for (uint32_t& n : newIndex)
    if (n == 0) n = kept++;
  if (unreferenced) *unreferenced = p.vertexCount() - kept;
  if (kept == p.vertexCount()) return p;

  auto keepVertices = [&](const std::vector<float>& values, size_t n) {
    std::vector<float> out;
    out.reserve(size_t(kept) * n);
    for (size_t v = 0; v < newIndex.size(); ++v)
      if (newIndex[v] != UINT32_MAX) out.insert(out.end(), &values[v * n], &values[v * n] + n);
    return out;
  };
  storage = Primitive();
  storage.mesh = p.mesh;
  storage.primitive = p.primitive;
  storage.sourceMode = p.sourceMode;
  storage.sourceIndexed = p.sourceIndexed;
  storage.positions = keepVertices(p.positions, 3);
  for (const VertexAttribute& a : p.attributes) {
    VertexAttribute b = a;
    // A malformed attribute stays as it is, for the encoder to refuse.
    if (a.values.size() == newIndex.size() * size_t(a.components)) b.values = keepVertices(a.values, size_t(a.components));
    storage.attributes.push_back(std::move(b));
  }
  storage.indices.reserve(p.indices.size());
  for (uint32_t v : p.indices) storage.indices.push_back(v < newIndex.size() ? newIndex[v] : v);
  return storage;
}

}  // namespace pwmesh
