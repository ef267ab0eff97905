// The triangles around each vertex, and a vertex's ring of neighbours in
// order: what the analysis and the subdivision search walk.
#pragma once

#include <cstdint>
#include <vector>

#include "pwmesh/codec/format.h"

namespace pwmesh {

// A removable vertex has at most two sides of kMaxSideVertices each, plus the split edge's ends.
constexpr int kMaxRing = 2 * codec::kMaxSideVertices + 2;

// The ring of a vertex in counter-clockwise order, when its triangles form one
// consistently oriented fan (closed for an interior vertex, open on a boundary).
struct Ring {
  uint32_t v[kMaxRing + 1];
  int size = 0;
  bool boundary = false;
  // With wedges, for fan triangle t = (c, v[t], v[t+1]): the wedges at its three corners.
  uint32_t centre[kMaxRing], from[kMaxRing], to[kMaxRing];
};

class VertexFans {
 public:
  // `wedges`: the wedge of every triangle corner, or empty. Both are held by
  // reference and must not change while this is used.
  VertexFans(const std::vector<uint32_t>& triangles, const std::vector<uint32_t>& wedges, uint32_t vertexCount);

  // Triangle indices around v: faces()[first(v)] .. faces()[first(v + 1) - 1].
  uint32_t first(uint32_t v) const { return first_[v]; }
  const std::vector<uint32_t>& faces() const { return faces_; }
  bool isolated(uint32_t v) const { return first_[v] == first_[v + 1]; }

  // False when v's triangles are not one fan of at most kMaxRing triangles.
  bool ringOf(uint32_t v, Ring& ring) const;

 private:
  const std::vector<uint32_t>& tris_;
  const std::vector<uint32_t>& wedges_;
  std::vector<uint32_t> first_, faces_;  // CSR
};

}  // namespace pwmesh
