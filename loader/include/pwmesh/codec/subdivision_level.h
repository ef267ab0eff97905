// A subdivision level: the inverse of a pass that took out, all at once, the
// vertices a 1:4 subdivision added. Each coarse edge carries one bit: split or
// not. Then every coarse triangle splits by how many of its edges split: 1:2,
// 1:3 (one more bit picks the diagonal of the quad it leaves), 1:4, or not at
// all. There are no walks; in a regular region every bit is a 1 and costs
// almost nothing, where general levels (refinement.h) would take three or four
// passes, each with a bit per coarse edge that is far from certain.
//
// The geometry is a general level's (level_geometry.h): each split is recorded
// as a general split whose sides are the single triangles beside its edge.
// Appendix A.7.11 of the extension spec describes the same steps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/codec/level_geometry.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/codec/refinement_state.h"
#include "pwmesh/status.h"

namespace pwmesh::codec {

// The first of the two split half-edges of a triangle with exactly two.
inline int firstOfTwoSplits(int mask) { return mask == 3 ? 0 : (mask == 6 ? 1 : 2); }

// The children of a coarse triangle as corner codes: 0..2 is coarse corner k,
// 3..5 the new vertex on half-edge k (corner k -> corner k+1). `mask` has bit
// k set when half-edge k splits. With two split half-edges k and k+1, the quad
// c_k, m_k, m_(k+1), c_(k+2) is cut along c_k - m_(k+1) (diagonal 0) or
// m_k - c_(k+2) (diagonal 1). Returns the number of children, 1 + the number
// of split edges; the first takes the coarse triangle's place.
inline int subdivideTriangle(int mask, int diagonal, uint8_t out[4][3]) {
  auto put = [&](int i, int x, int y, int z) {
    out[i][0] = static_cast<uint8_t>(x);
    out[i][1] = static_cast<uint8_t>(y);
    out[i][2] = static_cast<uint8_t>(z);
  };
  auto corner = [](int k) { return k % 3; };
  auto mid = [](int k) { return 3 + k % 3; };
  switch (mask) {
    case 0:
      put(0, 0, 1, 2);
      return 1;
    case 1: case 2: case 4: {
      const int k = mask == 1 ? 0 : (mask == 2 ? 1 : 2);
      put(0, corner(k), mid(k), corner(k + 2));
      put(1, mid(k), corner(k + 1), corner(k + 2));
      return 2;
    }
    case 3: case 6: case 5: {
      const int k = firstOfTwoSplits(mask);  // half-edges k and k+1 split
      put(0, mid(k), corner(k + 1), mid(k + 1));
      if (diagonal == 0) {
        put(1, corner(k), mid(k), mid(k + 1));
        put(2, corner(k), mid(k + 1), corner(k + 2));
      } else {
        put(1, corner(k), mid(k), corner(k + 2));
        put(2, mid(k), mid(k + 1), corner(k + 2));
      }
      return 3;
    }
    default:
      put(0, mid(0), mid(1), mid(2));
      put(1, corner(0), mid(0), mid(2));
      put(2, mid(0), corner(1), mid(1));
      put(3, mid(2), mid(1), corner(2));
      return 4;
  }
}

namespace detail {

// Where the child edge from corner code x to y lies: along coarse half-edge
// k (c_k -> m_k, or c_k -> c_(k+1) unsplit, is part 0; m_k -> c_(k+1) part 1),
// or inside the coarse triangle (k = -1).
inline void childEdgeAlong(int x, int y, int& k, int& part) {
  k = -1;
  part = 0;
  if (x < 3 && (y == 3 + x || y == (x + 1) % 3)) k = x;
  else if (x >= 3 && y == (x - 2) % 3) k = x - 3, part = 1;
}

// The split bit's context: how many of the four other edges of the triangles
// beside the edge are already decided (visited, or never split because they
// are non-manifold), and how many of those split; and whether the edge is on
// the boundary.
inline int subdivisionSplitContext(const MeshState& mesh, const std::vector<uint32_t>& midpointOf, uint32_t h, int32_t twin) {
  int decided = 0, split = 0;
  auto wing = [&](uint32_t x) {
    const int32_t t = mesh.twins[x];
    if (t == kNonManifold) {
      ++decided;
      return;
    }
    const uint32_t canonical = t >= 0 && static_cast<uint32_t>(t) < x ? static_cast<uint32_t>(t) : x;
    if (canonical >= h) return;
    ++decided;
    if (midpointOf[x] != kNoMidpoint) ++split;
  };
  wing(nextHalfEdge(h));
  wing(prevHalfEdge(h));
  if (twin >= 0) {
    wing(nextHalfEdge(static_cast<uint32_t>(twin)));
    wing(prevHalfEdge(static_cast<uint32_t>(twin)));
  }
  return (twin < 0 ? 15 : 0) + decided * (decided + 1) / 2 + split;
}

// The diagonal bit's context, from the coarse corners alone (the new vertices
// are not decoded yet): which diagonal would be shorter if m_k and m_(k+1)
// were the midpoints of their edges.
inline int diagonalContext(const MeshState& mesh, uint32_t f, int k) {
  const int32_t* A = &mesh.positions[3 * size_t(mesh.triangles[3 * size_t(f) + size_t(k)])];
  const int32_t* B = &mesh.positions[3 * size_t(mesh.triangles[3 * size_t(f) + size_t((k + 1) % 3)])];
  const int32_t* C = &mesh.positions[3 * size_t(mesh.triangles[3 * size_t(f) + size_t((k + 2) % 3)])];
  int64_t d0 = 0, d1 = 0;  // twice each diagonal, squared: 2A - B - C and A + B - 2C
  for (int a = 0; a < 3; ++a) {
    const int64_t x = 2 * int64_t(A[a]) - B[a] - C[a], y = int64_t(A[a]) + B[a] - 2 * int64_t(C[a]);
    d0 += x * x;
    d1 += y * y;
  }
  return d0 < d1 ? 0 : (d0 > d1 ? 1 : 2);
}

// Reads (or writes) a subdivision level and applies it to `mesh`; as
// refineLevel, which has read the level's kind and cleared the scratch. On
// failure `mesh` is unchanged.
template <class Coder, class Oracle>
Status refineSubdivisionLevel(Coder& coder, Oracle& oracle, RefinementModels& models, RefinementScratch& s, MeshState& mesh,
                              const QuantGrid& grid, const LevelEntry& expected, const std::vector<int32_t>& attributeMaxima,
                              bool finalLevel) {
  const uint32_t V0 = mesh.vertexCount(), F0 = mesh.triangleCount(), W0 = mesh.wedgeCount();
  auto corrupt = [](const std::string& what) { return Status(StatusCode::Corrupt, what); };
  const bool wedges = mesh.hasWedges();

  // 1. Connectivity: a bit per codable edge, then a diagonal per 1:3 triangle.
  //    The records are sized once from the level's declared counts (already
  //    checked against the limits), not grown by doubling.
  // A general level's buffers are not needed here; this level is usually the largest.
  releaseMemory(s.polygon);
  releaseMemory(s.polygonWedges);
  releaseMemory(s.outerEdges);
  releaseMemory(s.outerTwins);
  if (expected.vertexCount > V0) reserveEmpty(s.splits, expected.vertexCount - V0);
  s.sidesInMesh = true;  // the sides are the triangles beside each edge (sidesOf)
  s.midpointOf.assign(3 * size_t(F0), kNoMidpoint);
  uint32_t addedTriangles = 0, addedWedges = 0;
  for (uint32_t h = 0; h < 3 * F0; ++h) {
    const int32_t twin = mesh.twins[h];
    if (twin == kNonManifold) continue;
    if (twin >= 0 && static_cast<uint32_t>(twin) < h) continue;  // visited from its twin
    const int context = subdivisionSplitContext(mesh, s.midpointOf, h, twin);
    const bool known = Coder::kIsEncoder && oracle.splitAt(mesh, h).split;
    if (!coder.codeBit(models.subdivisionSplit[context], known ? 1 : 0)) continue;
    const uint32_t c = V0 + static_cast<uint32_t>(s.splits.size());
    if (c >= expected.vertexCount) return corrupt("a subdivision level splits more edges than its table entry says");
    s.midpointOf[h] = c;
    SplitRecord r{};
    r.firstHalfEdge = h;
    r.sideCount[0] = 1;
    if (twin >= 0) {
      s.midpointOf[static_cast<uint32_t>(twin)] = c;
      r.sideCount[1] = 1;
    }
    addedTriangles += twin >= 0 ? 2 : 1;
    if (wedges) {
      // As in a general level: a seam along a-b runs on along a-c-b (the
      // corners of a and of b differ between the two sides).
      const uint32_t t = static_cast<uint32_t>(twin);
      const bool seam = twin >= 0 && (mesh.cornerWedges[h] != mesh.cornerWedges[nextHalfEdge(t)] ||
                                      mesh.cornerWedges[nextHalfEdge(h)] != mesh.cornerWedges[t]);
      r.assignWedges(seam, W0, addedWedges);
    }
    s.splits.push_back(r);
  }
  PWMESH_RETURN_IF_ERROR(checkLevelCounts(mesh, s, expected, F0, W0, addedTriangles, addedWedges));
  auto maskOf = [&](uint32_t f) {
    int mask = 0;
    for (int k = 0; k < 3; ++k)
      if (s.midpointOf[3 * size_t(f) + size_t(k)] != kNoMidpoint) mask |= 1 << k;
    return mask;
  };
  s.diagonals.assign(F0, 0);
  for (uint32_t f = 0; f < F0; ++f) {
    const int mask = maskOf(f);
    if (mask != 3 && mask != 5 && mask != 6) continue;
    const int k = firstOfTwoSplits(mask);
    const int known = Coder::kIsEncoder ? oracle.diagonal(mesh, f, k) : 0;
    s.diagonals[f] = static_cast<uint8_t>(coder.codeBit(models.diagonal[diagonalContext(mesh, f, k)], known));
  }

  // 2. Geometry, as in a general level.
  PWMESH_RETURN_IF_ERROR(codeLevelGeometry(coder, oracle, models, s, mesh, grid, attributeMaxima, finalLevel, V0));

  // 3. Topology: each coarse triangle's first child takes its place; the
  //    others are appended in triangle order, from childBase[f]. For the next
  //    level's walks, a child edge along a coarse half-edge takes its twin
  //    among the children of the coarse twin's triangle; inside a coarse
  //    triangle, its children pair up among themselves.
  const uint32_t F1 = F0 + addedTriangles;
  mesh.triangles.resize(3 * size_t(F1));
  if (wedges) mesh.cornerWedges.resize(3 * size_t(F1));
  // Linked locally, the twins are what A.7.2's rule gives for the new
  // triangles, except where two coarse triangles share all three corners
  // across a split edge (a two-triangle pillow, closed or with non-manifold
  // other edges): their children meet along the same new edges. Then the rule
  // itself is run.
  bool pillow = false;
  for (uint32_t h = 0; h < 3 * F0 && !finalLevel && !pillow; ++h) {
    const int32_t t = mesh.twins[h];
    pillow = t >= 0 && s.midpointOf[h] != kNoMidpoint &&
             mesh.triangles[prevHalfEdge(static_cast<uint32_t>(t))] == mesh.triangles[prevHalfEdge(h)];
  }
  const bool linkTwins = !finalLevel && !pillow;
  s.childBase.resize(F0);
  for (uint32_t f = 0, next = F0; f < F0; ++f) {
    s.childBase[f] = next;
    const int mask = maskOf(f);
    next += uint32_t((mask & 1) + ((mask >> 1) & 1) + ((mask >> 2) & 1));
  }
  // The child half-edge of coarse triangle g along its half-edge k: from
  // corner k (part 0) or from the new vertex on it (part 1).
  auto alongEdge = [&](uint32_t g, int k, int part) {
    uint8_t child[4][3];
    const int n = subdivideTriangle(maskOf(g), s.diagonals[g], child);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 3; ++j) {
        int along, alongPart;
        childEdgeAlong(child[i][j], child[i][(j + 1) % 3], along, alongPart);
        if (along == k && alongPart == part) return 3 * (i == 0 ? g : s.childBase[g] + uint32_t(i) - 1) + uint32_t(j);
      }
    return 3 * g + uint32_t(k);  // not reached: every coarse half-edge has its children
  };
  if (linkTwins) mesh.twins.resize(3 * size_t(F1));
  for (uint32_t f = 0; f < F0; ++f) {
    const int mask = maskOf(f);
    // f's coarse twins, before its children's twins take their slots (no
    // earlier triangle writes to f's slot).
    int32_t coarseTwin[3] = {0, 0, 0};
    if (linkTwins)
      for (int k = 0; k < 3; ++k) coarseTwin[k] = mesh.twins[3 * size_t(f) + size_t(k)];
    uint8_t child[4][3];
    const int n = subdivideTriangle(mask, s.diagonals[f], child);
    if (mask != 0) {
      s.holeFaces.push_back(f);  // the slots a caller's index buffer must rewrite (StreamDecoder::rewrittenTriangles)
      uint32_t vertex[6], wedge[6] = {0, 0, 0, 0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        const uint32_t h = 3 * f + uint32_t(k);
        vertex[k] = mesh.triangles[h];
        vertex[3 + k] = s.midpointOf[h];
        if (!wedges) continue;
        wedge[k] = mesh.cornerWedges[h];
        if (vertex[3 + k] != kNoMidpoint) {
          const SplitRecord& r = s.splits[vertex[3 + k] - V0];
          wedge[3 + k] = r.wedge(r.firstHalfEdge == h ? 0 : 1);  // side 0 lies in the triangle of firstHalfEdge
        }
      }
      for (int i = 0; i < n; ++i) {
        const uint32_t slot = i == 0 ? f : s.childBase[f] + uint32_t(i) - 1;
        for (int j = 0; j < 3; ++j) {
          mesh.triangles[3 * size_t(slot) + size_t(j)] = vertex[child[i][j]];
          if (wedges) mesh.cornerWedges[3 * size_t(slot) + size_t(j)] = wedge[child[i][j]];
        }
      }
    }
    if (!linkTwins) continue;
    uint32_t inner[12];  // child half-edges inside the coarse triangle
    int innerCount = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 3; ++j) {
        const uint32_t e = 3 * (i == 0 ? f : s.childBase[f] + uint32_t(i) - 1) + uint32_t(j);
        int k, part;
        childEdgeAlong(child[i][j], child[i][(j + 1) % 3], k, part);
        if (k < 0) {
          inner[innerCount++] = e;
          continue;
        }
        const int32_t t = coarseTwin[k];
        if (t < 0) {  // a boundary or a non-manifold edge stays one
          mesh.twins[e] = t;
          continue;
        }
        // The twin runs the other way: on a split edge, its part 1 meets this part 0.
        const bool split = s.midpointOf[3 * size_t(f) + size_t(k)] != kNoMidpoint;
        mesh.twins[e] = static_cast<int32_t>(alongEdge(static_cast<uint32_t>(t) / 3, static_cast<int>(t % 3), split ? 1 - part : 0));
      }
    for (int i = 0; i < innerCount; ++i)
      for (int j = i + 1; j < innerCount; ++j)
        if (mesh.from(inner[i]) == mesh.to(inner[j]) && mesh.to(inner[i]) == mesh.from(inner[j])) {
          mesh.twins[inner[i]] = static_cast<int32_t>(inner[j]);
          mesh.twins[inner[j]] = static_cast<int32_t>(inner[i]);
        }
  }
  if (pillow) buildTwins(mesh);
  else if (finalLevel) releaseMemory(mesh.twins);
  // What only this kind of level needs goes, before the next level's buffers grow.
  releaseMemory(s.midpointOf);
  releaseMemory(s.diagonals);
  releaseMemory(s.childBase);
  appendNewVertexData(s, mesh, V0);
  // A subdivision level is usually the largest but one: its records would
  // otherwise stay while the caller builds this level's output.
  releaseMemory(s.splits);
  return Status::ok();
}

}  // namespace detail
}  // namespace pwmesh::codec
