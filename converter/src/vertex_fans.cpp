#include "vertex_fans.h"

namespace pwmesh {

VertexFans::VertexFans(const std::vector<uint32_t>& triangles, const std::vector<uint32_t>& wedges, uint32_t vertexCount)
    : tris_(triangles), wedges_(wedges), first_(vertexCount + 1, 0), faces_(triangles.size()) {
  for (uint32_t v : triangles) ++first_[v + 1];
  for (uint32_t v = 0; v < vertexCount; ++v) first_[v + 1] += first_[v];
  std::vector<uint32_t> fill(first_.begin(), first_.end() - 1);
  for (size_t c = 0; c < triangles.size(); ++c) faces_[fill[triangles[c]]++] = static_cast<uint32_t>(c / 3);
}

bool VertexFans::ringOf(uint32_t v, Ring& ring) const {
  const uint32_t begin = first_[v], end = first_[v + 1];
  const int faces = int(end - begin);
  if (faces < 2 || faces > kMaxRing) return false;
  const bool hasWedges = !wedges_.empty();
  uint32_t from[kMaxRing], to[kMaxRing];
  uint32_t wc[kMaxRing], wf[kMaxRing], wt[kMaxRing];
  for (int j = 0; j < faces; ++j) {
    const size_t f = faces_[begin + uint32_t(j)];
    const uint32_t* t = &tris_[3 * f];
    const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    from[j] = t[(k + 1) % 3];
    to[j] = t[(k + 2) % 3];
    if (hasWedges) {
      wc[j] = wedges_[3 * f + size_t(k)];
      wf[j] = wedges_[3 * f + size_t((k + 1) % 3)];
      wt[j] = wedges_[3 * f + size_t((k + 2) % 3)];
    }
  }
  // Each ring vertex may start and end at most one fan triangle. Then a
  // triangle's successor, the one that starts where it ends, is unique.
  int start = -1, starts = 0;
  int successor[kMaxRing];
  for (int j = 0; j < faces; ++j) successor[j] = -1;
  for (int j = 0; j < faces; ++j) {
    for (int i = 0; i < j; ++i)
      if (from[i] == from[j] || to[i] == to[j]) return false;
    bool hasPredecessor = false;
    for (int i = 0; i < faces; ++i)
      if (to[i] == from[j]) {
        hasPredecessor = true;
        successor[i] = j;
      }
    if (!hasPredecessor) {
      start = j;
      ++starts;
    }
  }
  if (starts > 1) return false;
  ring.boundary = starts == 1;
  int j = ring.boundary ? start : 0;
  ring.size = 0;
  for (int step = 0; step < faces; ++step) {
    if (hasWedges) {
      ring.centre[step] = wc[j];
      ring.from[step] = wf[j];
      ring.to[step] = wt[j];
    }
    ring.v[ring.size++] = from[j];
    const int next = successor[j];
    if (step + 1 < faces) {
      if (next < 0) return false;
      j = next;
    } else if (ring.boundary) {
      ring.v[ring.size++] = to[j];
    } else if (to[j] != ring.v[0]) {
      return false;  // several fans around one vertex
    }
  }
  for (int a = 0; a < ring.size; ++a)
    if (ring.v[a] == v) return false;
  return true;
}

}  // namespace pwmesh
