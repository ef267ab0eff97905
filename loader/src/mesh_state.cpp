#include "pwmesh/codec/mesh_state.h"

#include <algorithm>

namespace pwmesh::codec {

void buildTwins(MeshState& mesh) {
  const uint32_t halfEdges = static_cast<uint32_t>(mesh.triangles.size());
  struct Entry {
    uint64_t key;
    uint32_t h;
  };
  std::vector<Entry> entries(halfEdges);
  for (uint32_t h = 0; h < halfEdges; ++h) {
    uint64_t a = mesh.from(h), b = mesh.to(h);
    if (a > b) std::swap(a, b);
    entries[h] = {(a << 32) | b, h};
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return x.key != y.key ? x.key < y.key : x.h < y.h;
  });
  mesh.twins.assign(halfEdges, kBoundary);
  for (size_t i = 0; i < entries.size();) {
    size_t j = i + 1;
    while (j < entries.size() && entries[j].key == entries[i].key) ++j;
    if (j - i == 2) {
      const uint32_t h0 = entries[i].h, h1 = entries[i + 1].h;
      if (mesh.from(h0) == mesh.to(h1)) {  // opposite directions: a proper twin pair
        mesh.twins[h0] = static_cast<int32_t>(h1);
        mesh.twins[h1] = static_cast<int32_t>(h0);
      } else {
        mesh.twins[h0] = mesh.twins[h1] = kNonManifold;
      }
    } else if (j - i > 2) {
      for (size_t k = i; k < j; ++k) mesh.twins[entries[k].h] = kNonManifold;
    }
    i = j;
  }
}

}  // namespace pwmesh::codec
