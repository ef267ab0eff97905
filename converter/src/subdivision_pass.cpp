#include "subdivision_pass.h"

#include <algorithm>
#include <array>
#include <map>

#include "edge_key.h"
#include "oriented_triangle.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/codec/subdivision_level.h"

namespace pwmesh {
namespace {

using Triangle = OrientedTriangle;

uint64_t directedKey(uint32_t from, uint32_t to) { return (uint64_t(from) << 32) | to; }

// A coarse triangle that reproduces a group of fine triangles.
struct CoarseFace {
  Triangle corners;
  uint8_t diagonal = 0;
  int mask = 0;
  // With attributes: the wedge of each corner, and of the new vertex on each
  // split half-edge, as the fine triangles have them.
  uint32_t wedge[3] = {0, 0, 0};
  uint32_t midpointWedge[3] = {0, 0, 0};
};

class Undo {
 public:
  Undo(const std::vector<uint32_t>& fine, const std::vector<uint32_t>& fineWedges, uint32_t vertexCount,
       const std::vector<CoarseEdge>& midpoints)
      : fine_(fine), fineWedges_(fineWedges), midpoints_(midpoints), removed_(vertexCount, 0) {
    std::vector<uint8_t> used(vertexCount, 0);
    for (uint32_t v : fine) used[v] = 1;
    for (uint32_t v = 0; v < vertexCount && v < midpoints.size(); ++v)
      removed_[v] = used[v] && midpoints[v].exists() && midpoints[v].a < vertexCount && midpoints[v].b < vertexCount ? 1 : 0;
    // A coarse edge's ends stay.
    for (uint32_t v = 0; v < vertexCount; ++v)
      if (removed_[v] && (removed_[midpoints[v].a] || removed_[midpoints[v].b])) removed_[v] = 0;
  }

  // Groups the fine triangles into coarse ones. The midpoints of every group
  // that does not fit are the misfits; true when there are none.
  bool run(std::vector<uint32_t>& misfits) {
    misfits.clear();
    buildEdgeMidpoints(misfits);
    if (misfits.empty()) buildFaces(misfits);
    if (misfits.empty()) checkCoarseEdges(misfits);
    if (misfits.empty()) checkDiagonalKeys(misfits);
    if (misfits.empty() && !fineWedges_.empty()) checkSeams(misfits);
    std::sort(misfits.begin(), misfits.end());
    misfits.erase(std::unique(misfits.begin(), misfits.end()), misfits.end());
    return misfits.empty();
  }

  SubdivisionPass pass(std::vector<uint32_t>& coarse, std::vector<uint32_t>& coarseWedges) const {
    SubdivisionPass out;
    coarse.clear();
    coarseWedges.clear();
    const std::unordered_map<uint64_t, uint32_t> directed = facesByDirectedEdge();
    for (const CoarseFace& f : faces_) {
      coarse.insert(coarse.end(), f.corners.begin(), f.corners.end());
      if (!fineWedges_.empty()) coarseWedges.insert(coarseWedges.end(), f.wedge, f.wedge + 3);
      if (f.mask == 3 || f.mask == 5 || f.mask == 6) {
        const int k = codec::firstOfTwoSplits(f.mask);
        out.diagonals[directedKey(f.corners[size_t((k + 2) % 3)], f.corners[size_t(k)])] = f.diagonal;
      }
    }
    for (uint32_t v = 0; v < removed_.size(); ++v) {
      if (!removed_[v]) continue;
      RemovedVertex r;
      r.vertex = v;
      // Side X lies left of p2 -> p1: the direction some coarse triangle has.
      uint32_t a = midpoints_[v].a, b = midpoints_[v].b;
      if (!directed.count(directedKey(a, b))) std::swap(a, b);
      r.p2 = a;
      r.p1 = b;
      r.sideX = 1;
      r.sideY = directed.count(directedKey(b, a)) ? 1 : 0;
      if (!fineWedges_.empty()) {
        r.wedgeX = midpointWedgeIn(directed.at(directedKey(a, b)), a, b);
        r.wedgeY = r.sideY ? midpointWedgeIn(directed.at(directedKey(b, a)), b, a) : r.wedgeX;
      }
      out.removed.push_back(r);
    }
    return out;
  }

 private:
  // Each coarse triangle by its directed edges.
  std::unordered_map<uint64_t, uint32_t> facesByDirectedEdge() const {
    std::unordered_map<uint64_t, uint32_t> out;
    for (uint32_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) out[directedKey(faces_[i].corners[size_t(k)], faces_[i].corners[size_t((k + 1) % 3)])] = i;
    return out;
  }

  // The wedge of the new vertex on edge from -> to of coarse triangle f.
  uint32_t midpointWedgeIn(uint32_t f, uint32_t from, uint32_t to) const {
    for (int k = 0; k < 3; ++k)
      if (faces_[f].corners[size_t(k)] == from && faces_[f].corners[size_t((k + 1) % 3)] == to) return faces_[f].midpointWedge[k];
    return 0;
  }

  uint32_t cornerWedgeIn(uint32_t f, uint32_t v) const {
    for (int k = 0; k < 3; ++k)
      if (faces_[f].corners[size_t(k)] == v) return faces_[f].wedge[k];
    return 0;
  }

  // A decoder gives the new vertex a wedge per side exactly where a seam runs
  // along its coarse edge (the ends' wedges differ between the sides): the
  // fine mesh must agree.
  void checkSeams(std::vector<uint32_t>& bad) const {
    const std::unordered_map<uint64_t, uint32_t> directed = facesByDirectedEdge();
    for (uint32_t v = 0; v < removed_.size(); ++v) {
      if (!removed_[v]) continue;
      const uint32_t a = midpoints_[v].a, b = midpoints_[v].b;
      auto x = directed.find(directedKey(a, b)), y = directed.find(directedKey(b, a));
      if (x == directed.end() || y == directed.end()) continue;  // a boundary edge: one side
      const bool seam = cornerWedgeIn(x->second, a) != cornerWedgeIn(y->second, a) || cornerWedgeIn(x->second, b) != cornerWedgeIn(y->second, b);
      if (seam != (midpointWedgeIn(x->second, a, b) != midpointWedgeIn(y->second, b, a))) bad.push_back(v);
    }
  }

  // The removed midpoint of each coarse edge; two on one edge are both dropped.
  void buildEdgeMidpoints(std::vector<uint32_t>& clash) {
    edgeMidpoint_.clear();
    for (uint32_t v = 0; v < removed_.size(); ++v) {
      if (!removed_[v]) continue;
      auto [it, fresh] = edgeMidpoint_.emplace(edgeKey(midpoints_[v].a, midpoints_[v].b), v);
      if (!fresh) {
        clash.push_back(v);
        clash.push_back(it->second);
      }
    }
  }

  uint32_t midpointOn(uint32_t a, uint32_t b) const {
    auto it = edgeMidpoint_.find(edgeKey(a, b));
    return it == edgeMidpoint_.end() ? codec::kNoMidpoint : it->second;
  }

  // The coarse triangle of each fine triangle: its kept vertices and the
  // coarse edge ends of its removed ones. Each group must be exactly what
  // splitting that coarse triangle gives.
  void buildFaces(std::vector<uint32_t>& bad) {
    faces_.clear();
    std::map<Triangle, std::vector<uint32_t>> groups;  // sorted corners -> fine triangles
    std::vector<Triangle> order;                        // groups by first fine triangle
    for (uint32_t t = 0; 3 * size_t(t) < fine_.size(); ++t) {
      uint32_t corners[6];
      int n = 0;
      auto add = [&](uint32_t v) {
        for (int i = 0; i < n; ++i)
          if (corners[i] == v) return;
        corners[n++] = v;
      };
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = fine_[3 * size_t(t) + size_t(k)];
        if (removed_[v]) {
          add(midpoints_[v].a);
          add(midpoints_[v].b);
        } else {
          add(v);
        }
      }
      if (n != 3) {
        dropRemovedOf(t, bad);
        continue;
      }
      Triangle key{corners[0], corners[1], corners[2]};
      std::sort(key.begin(), key.end());
      auto [it, fresh] = groups.emplace(key, std::vector<uint32_t>());
      if (fresh) order.push_back(key);
      it->second.push_back(t);
    }
    for (const Triangle& key : order) {
      const std::vector<uint32_t>& group = groups[key];
      std::vector<Triangle> want;
      for (uint32_t t : group) want.push_back(rotatedToSmallest({fine_[3 * size_t(t)], fine_[3 * size_t(t) + 1], fine_[3 * size_t(t) + 2]}));
      std::sort(want.begin(), want.end());
      CoarseFace face;
      if (fits(key, group, want, face)) {
        faces_.push_back(face);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const uint32_t m = midpointOn(key[size_t(k)], key[size_t((k + 1) % 3)]);
        if (m != codec::kNoMidpoint) bad.push_back(m);
      }
      const size_t before = bad.size();
      for (uint32_t t : group) dropRemovedOf(t, bad);
      if (bad.size() > before) continue;
      // Triangles on the same three kept corners (a duplicated or two-sided
      // face): each stays a coarse triangle of its own, which no split touches.
      for (uint32_t t : group) {
        CoarseFace own;
        for (int k = 0; k < 3; ++k) {
          own.corners[size_t(k)] = fine_[3 * size_t(t) + size_t(k)];
          if (!fineWedges_.empty()) own.wedge[k] = fineWedges_[3 * size_t(t) + size_t(k)];
        }
        faces_.push_back(own);
      }
    }
  }

  // A 1:3 triangle's diagonal is found again by its unsplit directed edge:
  // two such triangles on one directed edge (a non-manifold edge) would
  // share a key, so their midpoints are misfits.
  void checkDiagonalKeys(std::vector<uint32_t>& bad) const {
    std::unordered_map<uint64_t, uint32_t> owner;
    for (uint32_t i = 0; i < faces_.size(); ++i) {
      const CoarseFace& f = faces_[i];
      if (f.mask != 3 && f.mask != 5 && f.mask != 6) continue;
      const int k = codec::firstOfTwoSplits(f.mask);
      auto [it, fresh] = owner.emplace(directedKey(f.corners[size_t((k + 2) % 3)], f.corners[size_t(k)]), i);
      if (fresh) continue;
      for (const CoarseFace* g : {&f, &faces_[it->second]})
        for (int j = 0; j < 3; ++j) {
          const uint32_t m = midpointOn(g->corners[size_t(j)], g->corners[size_t((j + 1) % 3)]);
          if (m != codec::kNoMidpoint) bad.push_back(m);
        }
    }
  }

  // The one wedge each of the coarse triangle's six vertices (vertex[], as in
  // subdivideTriangle's corner codes) has in the group's fine triangles;
  // false when a vertex has two there.
  bool wedgesOf(const std::vector<uint32_t>& group, const uint32_t vertex[6], CoarseFace& face) const {
    uint32_t found[6] = {0, 0, 0, 0, 0, 0};
    bool seen[6] = {false, false, false, false, false, false};
    for (uint32_t t : group)
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = fine_[3 * size_t(t) + size_t(k)], w = fineWedges_[3 * size_t(t) + size_t(k)];
        for (int j = 0; j < 6; ++j) {
          if (vertex[j] != v) continue;
          if (seen[j] && found[j] != w) return false;
          seen[j] = true;
          found[j] = w;
        }
      }
    for (int j = 0; j < 3; ++j) {
      face.wedge[j] = found[j];
      face.midpointWedge[j] = seen[3 + j] ? found[3 + j] : 0;
    }
    return true;
  }

  // Whether one orientation and diagonal of the coarse triangle gives exactly
  // the group's fine triangles (`want`, normalized and sorted), with one wedge
  // per vertex when there are attributes.
  bool fits(const Triangle& key, const std::vector<uint32_t>& group, const std::vector<Triangle>& want, CoarseFace& face) const {
    for (const Triangle& c : {key, Triangle{key[0], key[2], key[1]}}) {
      uint32_t vertex[6] = {c[0], c[1], c[2], 0, 0, 0};
      int mask = 0;
      for (int k = 0; k < 3; ++k) {
        vertex[3 + k] = midpointOn(c[size_t(k)], c[size_t((k + 1) % 3)]);
        if (vertex[3 + k] != codec::kNoMidpoint) mask |= 1 << k;
      }
      const bool twoSplits = mask == 3 || mask == 5 || mask == 6;
      for (int d = 0; d < (twoSplits ? 2 : 1); ++d) {
        uint8_t child[4][3];
        const int n = codec::subdivideTriangle(mask, d, child);
        if (size_t(n) != want.size()) continue;
        std::vector<Triangle> got;
        for (int i = 0; i < n; ++i) got.push_back(rotatedToSmallest({vertex[child[i][0]], vertex[child[i][1]], vertex[child[i][2]]}));
        std::sort(got.begin(), got.end());
        if (got != want) continue;
        face.corners = c;
        face.mask = mask;
        face.diagonal = static_cast<uint8_t>(d);
        return fineWedges_.empty() || wedgesOf(group, vertex, face);
      }
    }
    return false;
  }

  void dropRemovedOf(uint32_t t, std::vector<uint32_t>& bad) const {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = fine_[3 * size_t(t) + size_t(k)];
      if (removed_[v]) bad.push_back(v);
    }
  }

  // The decoder splits only manifold edges: a midpoint whose coarse edge is
  // not one stays.
  void checkCoarseEdges(std::vector<uint32_t>& bad) const {
    codec::MeshState coarse;
    for (const CoarseFace& f : faces_) coarse.triangles.insert(coarse.triangles.end(), f.corners.begin(), f.corners.end());
    codec::buildTwins(coarse);
    for (uint32_t h = 0; h < coarse.triangles.size(); ++h) {
      if (coarse.twins[h] != codec::kNonManifold) continue;
      const uint32_t m = midpointOn(coarse.from(h), coarse.to(h));
      if (m != codec::kNoMidpoint) bad.push_back(m);
    }
  }

  const std::vector<uint32_t>& fine_;
  const std::vector<uint32_t>& fineWedges_;  // parallel to fine_, or empty
  const std::vector<CoarseEdge>& midpoints_;
  std::vector<uint8_t> removed_;
  std::unordered_map<uint64_t, uint32_t> edgeMidpoint_;
  std::vector<CoarseFace> faces_;
};

}  // namespace

SubdivisionPass undoSubdivision(std::vector<uint32_t>& triangles, std::vector<uint32_t>& cornerWedges, uint32_t vertexCount,
                                const std::vector<CoarseEdge>& midpoints, std::vector<uint32_t>& misfits) {
  const std::vector<uint32_t> fine = triangles, fineWedges = cornerWedges;
  Undo undo(fine, fineWedges, vertexCount, midpoints);
  if (!undo.run(misfits)) return {};
  return undo.pass(triangles, cornerWedges);
}

}  // namespace pwmesh
