#include "pwmesh/referenced_vertices.h"

#include <vector>

namespace pwmesh {
namespace {

std::vector<uint8_t> usedVertices(const Primitive& p) {
  std::vector<uint8_t> used(p.vertexCount(), 0);
  for (uint32_t v : p.indices)
    if (v < used.size()) used[v] = 1;
  return used;
}

}  // namespace

uint32_t unreferencedVertexCount(const Primitive& p) {
  uint32_t count = 0;
  for (uint8_t u : usedVertices(p)) count += u ? 0 : 1;
  return count;
}

Primitive withReferencedVerticesOnly(const Primitive& p) {
  const std::vector<uint8_t> used = usedVertices(p);
  std::vector<uint32_t> newIndex(used.size(), UINT32_MAX);
  uint32_t kept = 0;
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) newIndex[v] = kept++;

  Primitive out;
  out.mesh = p.mesh;
  out.primitive = p.primitive;
  out.sourceMode = p.sourceMode;
  out.sourceIndexed = p.sourceIndexed;
  out.positions.reserve(3 * size_t(kept));
  for (size_t v = 0; v < used.size(); ++v)
    if (used[v]) out.positions.insert(out.positions.end(), &p.positions[3 * v], &p.positions[3 * v] + 3);
  for (const VertexAttribute& a : p.attributes) {
    VertexAttribute b = a;
    b.values.clear();
    const size_t n = size_t(a.components);
    if (a.values.size() == used.size() * n) {
      b.values.reserve(size_t(kept) * n);
      for (size_t v = 0; v < used.size(); ++v)
        if (used[v]) b.values.insert(b.values.end(), &a.values[v * n], &a.values[v * n] + n);
    } else {
      b.values = a.values;  // a malformed attribute stays as it is, for the encoder to refuse
    }
    out.attributes.push_back(std::move(b));
  }
  out.indices.reserve(p.indices.size());
  for (uint32_t v : p.indices) out.indices.push_back(v < newIndex.size() ? newIndex[v] : v);
  return out;
}

}  // namespace pwmesh
