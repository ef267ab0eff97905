// Counts that describe one triangle primitive: sizes, bounds and topology
// defects. Used by `pwmesh info` and the tests. Near-linear in the mesh size
// (sorting, union-find); nothing is quadratic.
#pragma once

#include <array>
#include <cstdint>

#include "pwmesh/mesh.h"

namespace pwmesh {

// Topology over a set of vertices and the triangles between them.
//
// Rules:
// - Edges are the distinct undirected vertex pairs of the triangles whose
//   three vertices are distinct; triangles with a repeated vertex add no edge.
// - A component is a maximal set of vertices joined by triangles (any
//   triangle joins its vertices, even a degenerate one). A vertex used by no
//   triangle is a component of its own, so components - isolatedVertices is
//   the number of connected pieces of surface.
// - A boundary edge has one incident triangle; a non-manifold edge more than
//   two.
// - A vertex is non-manifold when its incident triangles form more than one
//   fan, that is, more than one group of triangles linked through edges at
//   that vertex (a "pinched" or bow-tie vertex). Triangles around a
//   non-manifold edge count as linked, so those defects are reported once,
//   as edges.
struct MeshTopology {
  uint64_t vertices = 0;
  uint64_t edges = 0;
  uint64_t components = 0;
  uint64_t boundaryEdges = 0;
  uint64_t nonManifoldEdges = 0;
  uint64_t nonManifoldVertices = 0;
  uint64_t isolatedVertices = 0;  // used by no triangle
};

struct MeshStats {
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  bool hasBounds = false;  // false when there are no vertices
  std::array<float, 3> boundsMin{}, boundsMax{};  // over all vertices, used or not

  // Over vertex indices, as the codec sees the primitive.
  MeshTopology topology;
  // The same after merging vertices with exactly equal positions: split
  // vertices (UV seams, hard normals) no longer cut the surface apart.
  MeshTopology welded;

  uint64_t degenerateTriangles = 0;  // a repeated index, or exactly zero area
  uint64_t duplicatePositions = 0;   // vertices whose position equals an earlier vertex's
  uint64_t invalidTriangles = 0;     // an index >= vertex count: left out of every other count
};

MeshStats computeMeshStats(const Primitive& primitive);

}  // namespace pwmesh
