// Meshes made by 1:4 subdivision (and the remeshers and modellers that output
// them) hold a coarser mesh inside: each vertex the subdivision added sits on
// an edge of the coarser mesh, near its midpoint. Such a vertex has valence 6,
// and the two ends of its coarse edge face each other across its ring. Taking
// these vertices out first, each along its coarse edge, undoes the subdivision
// in about three passes, and their details are small.
#pragma once

#include <cstdint>
#include <vector>

namespace pwmesh {

// The coarse edge a vertex splits, or none (a == b == kNoCoarseEdge).
struct CoarseEdge {
  static constexpr uint32_t kNoCoarseEdge = UINT32_MAX;
  uint32_t a = kNoCoarseEdge, b = kNoCoarseEdge;
  bool exists() const { return a != kNoCoarseEdge; }
};

// Per vertex of `triangles` (3 per triangle, over vertexCount vertices), its
// coarse edge when the mesh is, in large part, a 1:4 subdivision: empty when
// fewer than half the vertices fit that pattern. From connectivity alone, and
// deterministic.
std::vector<CoarseEdge> findSubdivisionMidpoints(const std::vector<uint32_t>& triangles, uint32_t vertexCount);

}  // namespace pwmesh
