// One refinement level: the inverse of one pass of irregular simplification.
//
// The coarse mesh's edges are visited in a canonical order. Each codable edge
// carries one bit: split or not. A split edge a->b gets a new vertex c; the two
// triangles on either side of the edge, together with the m coarse triangles
// behind each of them (a zig-zag strip the encoder built when it removed c),
// are replaced by the fan of triangles around c. A side with m = 1 is the
// classic 1:2 face split; larger m are the edge flips that let a removed vertex
// have any valence. Then each new vertex gets its position: a prediction from
// its ring plus a wavelet detail coefficient (on a lifted level, predicted
// once the coarse vertices the encoder moved are moved back: lifting.h).
//
// A level may instead be a subdivision level (subdivision_level.h): a bit at
// its start says which. Both share the geometry step (level_geometry.h).
//
// This header is a template over the coder so that the encoder (which runs the
// same code with an oracle that knows the answers) and the decoder can never
// disagree. Appendix A of the extension spec describes the same steps.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/codec/entropy_models.h"
#include "pwmesh/codec/format.h"
#include "pwmesh/codec/integer_coder.h"
#include "pwmesh/codec/level_geometry.h"
#include "pwmesh/codec/lifting.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/codec/refinement_state.h"
#include "pwmesh/codec/subdivision_level.h"
#include "pwmesh/codec/vertex_predictor.h"
#include "pwmesh/status.h"

namespace pwmesh::codec {

namespace detail {

// A hint that `p` will be read soon; nothing on compilers without one.
inline void prefetch(const void* p) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

inline int64_t squaredDistance(const int32_t* p, const int32_t* q) {
  const int64_t dx = int64_t(p[0]) - q[0], dy = int64_t(p[1]) - q[1], dz = int64_t(p[2]) - q[2];
  return dx * dx + dy * dy + dz * dz;
}

// Squared lengths of triangle t's half-edges, by corner: out[k] is the length
// of half-edge 3t + k. Computed from the positions when a context needs them:
// storing them per half-edge would cost as much memory as the twins.
inline void triangleLengths(const MeshState& m, uint32_t t, int64_t out[3]) {
  const int32_t* p[3] = {&m.positions[3 * size_t(m.triangles[3 * size_t(t)])], &m.positions[3 * size_t(m.triangles[3 * size_t(t) + 1])],
                         &m.positions[3 * size_t(m.triangles[3 * size_t(t) + 2])]};
  out[0] = squaredDistance(p[0], p[1]);
  out[1] = squaredDistance(p[1], p[2]);
  out[2] = squaredDistance(p[2], p[0]);
}

// The squared lengths of the two edges that half-edge e's triangle adds at its
// apex: next(e) and prev(e).
inline void apexLengths(const MeshState& m, uint32_t e, int64_t& next, int64_t& prev) {
  const int32_t* apex = &m.positions[3 * size_t(m.triangles[prevHalfEdge(e)])];
  next = squaredDistance(&m.positions[3 * size_t(m.to(e))], apex);
  prev = squaredDistance(apex, &m.positions[3 * size_t(m.from(e))]);
}

// The split-bit context of half-edge h (and its twin): is the edge strictly
// the longest of each triangle beside it (split edges usually are, since they
// span the vertex that was removed), is it on the boundary, does a
// neighbouring triangle already belong to a hole, and how long is it against
// the other edges of its triangles. `lengths` are those of h's triangle (see
// triangleLengths), and c is h's corner in it (h % 3).
// Neither triangle is in a hole, so the one across h is not: a triangle
// marked kBesideHole has a hole across one of its other two edges.
inline int splitContext(const MeshState& mesh, const uint8_t* consumed, const int64_t lengths[3], uint32_t h, int c, int32_t twin) {
  const int64_t self = lengths[c];
  int64_t others = 0;
  int count = 0, longest = 0;
  bool nearHole = false;
  // The triangle of half-edge e, whose other two edges are ln and lp long.
  auto addTriangle = [&](uint32_t e, int64_t ln, int64_t lp) {
    others += ln + lp;
    count += 2;
    longest += (self > ln && self > lp) ? 1 : 0;
    nearHole |= (consumed[e / 3] & kBesideHole) != 0;
  };
  addTriangle(h, lengths[(c + 1) % 3], lengths[(c + 2) % 3]);
  if (twin >= 0) {
    int64_t ln, lp;
    apexLengths(mesh, static_cast<uint32_t>(twin), ln, lp);
    addTriangle(static_cast<uint32_t>(twin), ln, lp);
  } else {
    ++longest;  // a boundary edge counts as longest on its missing side
  }
  // self / mean(others), in tenths, against thresholds 0.8, 1.0, ..., 2.7.
  static constexpr int kTenths[kSplitLengthBuckets - 1] = {8, 10, 12, 14, 16, 18, 20, 23, 27};
  const int64_t scaled = self * count * 10;
  // The bucket is how many thresholds k have scaled >= others * k. For whole
  // k that is floor(scaled / others) >= k: one division and a table, not nine
  // products (others == 0 reaches them all).
  static constexpr auto kBucketOf = [] {
    std::array<uint8_t, kTenths[kSplitLengthBuckets - 2] + 1> bucketOf{};
    for (size_t q = 0; q < bucketOf.size(); ++q)
      for (int k : kTenths) bucketOf[q] += q >= size_t(k) ? 1 : 0;
    return bucketOf;
  }();
  const uint64_t q = others > 0 ? static_cast<uint64_t>(scaled) / static_cast<uint64_t>(others) : UINT64_MAX;
  const int bucket = kBucketOf[std::min<uint64_t>(q, kTenths[kSplitLengthBuckets - 2])];
  return ((longest * 2 + (twin < 0 ? 1 : 0)) * 2 + (nearHole ? 1 : 0)) * kSplitLengthBuckets + bucket;
}

// The context of the bit that says whether a side's strip goes on across an
// edge after `step` triangles. The strip's inner edges are diagonals of the
// removed vertex's ring, about as long as the split edge; the ring's own
// edges, where the strip stops, are about half as long. `crossing` holds the
// squared lengths of the crossed edge and of the other two edges of the
// triangle on this side, `across` those of the triangle beyond's other two.
inline int sideContext(int kind, int step, const int64_t crossing[3], const int64_t across[2], int64_t splitLength) {
  static constexpr int kTwentieths[kSideLengthBuckets - 1] = {5, 9, 14, 20};  // ratio of squared lengths
  int bucket = 0;  // the thresholds rise: how many `crossed` reaches, without branches
  const int64_t crossed = crossing[0] * 20;
  for (int i = 0; i < kSideLengthBuckets - 1; ++i) bucket += crossed >= splitLength * kTwentieths[i] ? 1 : 0;
  const bool crossingLongest = crossing[0] > crossing[1] && crossing[0] > crossing[2];
  const bool acrossLongest = crossing[0] > across[0] && crossing[0] > across[1];
  const int longest = (crossingLongest ? 2 : 0) + (acrossLongest ? 1 : 0);
  return ((kind * kSideSteps + std::min(step, kSideSteps) - 1) * kSideLengthBuckets + bucket) * 4 + longest;
}

// Walks the zig-zag strip behind half-edge `start` (a->b), as the encoder
// built it, reading its size m as it goes: P(m+1) = a, P0 = b, and the strip
// alternates between the two ends. Appends the polygon, the hole triangles
// and the outer edges; returns m, or 0 when the strip does not fit the mesh.
//
// Triangle k of the strip is entered through the edge P(hi)->P(lo) and adds
// its third vertex z at lo+1 (odd k) or hi-1 (even k). Its edge P(lo)->z or
// z->P(hi) is the polygon edge there; the other is crossed into triangle k+1,
// or, in the last triangle, is the polygon edge that closes the side. Where
// the strip cannot go on (a boundary, a triangle already in a hole, the
// largest m) no bit is coded. `knownM` is the encoder's answer; `startLengths`
// are start's triangle's lengths by corner, or nullptr to compute them.
template <class Coder>
int walkSide(Coder& coder, RefinementModels& models, const MeshState& mesh, RefinementScratch& s, uint32_t start,
             const int64_t* startLengths, int kind, int knownM) {
  // The two ends of the polygon, built inwards: front = P0, P1, ... and back =
  // P(m+1), P(m), ...; the same for wedges and for the outer edges.
  uint32_t front[kMaxSideVertices + 2], back[kMaxSideVertices + 2];
  uint32_t frontWedge[kMaxSideVertices + 2], backWedge[kMaxSideVertices + 2];
  uint32_t frontOuter[kMaxSideVertices + 1], backOuter[kMaxSideVertices + 1];
  int nf = 0, nb = 0, nfo = 0, nbo = 0;
  const bool wedges = mesh.hasWedges();

  // Puts triangle t in the hole and marks the triangles beside it.
  auto consume = [&](uint32_t t) {
    s.holeFaces.push_back(t);
    s.consumed[t] |= kInHole;
    for (uint32_t e = 3 * t; e < 3 * t + 3; ++e) {
      const int32_t across = mesh.twins[e];
      if (across >= 0) s.consumed[static_cast<uint32_t>(across) / 3] |= kBesideHole;
    }
  };
  uint32_t current = start / 3;
  if (s.consumed[current] & kInHole) return 0;
  consume(current);
  const uint32_t startNext = nextHalfEdge(start), startPrev = prevHalfEdge(start);
  back[nb] = mesh.triangles[start];
  backWedge[nb++] = wedges ? mesh.cornerWedges[start] : 0;
  front[nf] = mesh.triangles[startNext];
  frontWedge[nf++] = wedges ? mesh.cornerWedges[startNext] : 0;
  back[nb] = mesh.triangles[startPrev];
  backWedge[nb++] = wedges ? mesh.cornerWedges[startPrev] : 0;
  backOuter[nbo++] = startPrev;   // x->a
  uint32_t crossing = startNext;  // b->x
  // Squared lengths of the current triangle's half-edges by corner, carried
  // from triangle to triangle; for the first, the caller's when it has them.
  int64_t lengths[3];
  if (startLengths) std::copy_n(startLengths, 3, lengths);
  else triangleLengths(mesh, start / 3, lengths);
  const int64_t splitLength = lengths[start % 3];
  int m = 1;
  for (;; ++m) {
    const int32_t t = mesh.twins[crossing];
    if (m >= kMaxSideVertices || t < 0 || (s.consumed[static_cast<uint32_t>(t) / 3] & kInHole)) break;
    const uint32_t entry = static_cast<uint32_t>(t);
    const int c = static_cast<int>(crossing % 3);
    const int64_t crossed[3] = {lengths[c], lengths[(c + 1) % 3], lengths[(c + 2) % 3]};
    int64_t beyond[2];
    apexLengths(mesh, entry, beyond[0], beyond[1]);
    BitModel& model = models.sideMore[sideContext(kind, m, crossed, beyond, splitLength)];
    if (!coder.codeBit(model, Coder::kIsEncoder && knownM > m ? 1 : 0)) break;
    // Into the triangle beyond: its lengths are all known now.
    const int e = static_cast<int>(entry % 3);
    lengths[e] = crossed[0];
    lengths[(e + 1) % 3] = beyond[0];
    lengths[(e + 2) % 3] = beyond[1];
    current = entry / 3;
    consume(current);
    const uint32_t entryNext = nextHalfEdge(entry), entryPrev = prevHalfEdge(entry);
    const uint32_t z = mesh.triangles[entryPrev];
    const uint32_t zWedge = wedges ? mesh.cornerWedges[entryPrev] : 0;
    if (m % 2 == 1) {
      front[nf] = z;
      frontWedge[nf++] = zWedge;
      frontOuter[nfo++] = entryNext;  // P(lo-1) -> z
      crossing = entryPrev;           // z -> P(hi)
    } else {
      back[nb] = z;
      backWedge[nb++] = zWedge;
      backOuter[nbo++] = entryPrev;   // z -> P(hi+1)
      crossing = entryNext;           // P(lo) -> z
    }
  }
  frontOuter[nfo++] = crossing;  // the last triangle's remaining edge P(lo) -> P(lo+1)
  if (Coder::kIsEncoder && m != knownM) return 0;

  // P0..P(m+1) is the front in order, then the back reversed (nf + nb = m + 2),
  // and the outer edges likewise (nfo + nbo = m + 1). Appended a range at a
  // time: push_back would write the vector's end back to memory per element.
  const size_t base = s.polygon.size();
  for (int i = 0; i < nf; ++i) s.polygon.push_back(front[i]);
  for (int i = nb - 1; i >= 0; --i) s.polygon.push_back(back[i]);
  const uint32_t* P = s.polygon.data() + base;
  if (wedges) {
    for (int i = 0; i < nf; ++i) s.polygonWedges.push_back(frontWedge[i]);
    for (int i = nb - 1; i >= 0; --i) s.polygonWedges.push_back(backWedge[i]);
  }
  for (int i = 0; i < nfo; ++i) s.outerEdges.push_back(frontOuter[i]);
  for (int i = nbo - 1; i >= 0; --i) s.outerEdges.push_back(backOuter[i]);
  // Every polygon vertex is distinct (a and b are marked by the caller).
  for (int i = 1; i <= m; ++i) {
    if (s.inSplit[P[i]]) return 0;
    s.inSplit[P[i]] = 1;
  }
  return m;
}

// Step 3's second half, for every level but the final one: links the fans'
// twins, inside each fan, across each split edge, and to the outer twins
// (which may lie in another fan, replaced in the first half). The fans are
// visited in the first half's order, so each side's appended slot follows
// from F0, the triangle count before the level.
inline void linkFanTwins(RefinementScratch& s, MeshState& mesh, uint32_t F0) {
  const std::vector<uint32_t>& fanSlots = s.holeFaces;
  // An outer edge whose old twin was in a hole too now meets that twin's replacement.
  for (int32_t& old : s.outerTwins)
    if (old >= 0 && (s.consumed[static_cast<uint32_t>(old) / 3] & kInHole)) old = mesh.twins[static_cast<uint32_t>(old)];
  size_t holeCursor = 0, outerCursor = 0;
  uint32_t appended = F0;
  for (const SplitRecord& r : s.splits) {
    uint32_t firstSlot[2] = {0, 0}, lastSlot[2] = {0, 0};
    for (int side = 0; side < 2; ++side) {
      const int m = r.sideCount[side];
      if (m == 0) continue;
      const uint32_t last = appended++;
      auto slotOf = [&](int t) { return t < m ? fanSlots[holeCursor + size_t(t)] : last; };
      for (int t = 0; t <= m; ++t) {
        const uint32_t slot = slotOf(t);
        // Fan-internal edges: (P(t+1) -> c) in fan triangle t, (c -> P(t+1)) in t+1.
        if (t < m) {
          const uint32_t nextSlot = slotOf(t + 1);
          mesh.twins[3 * slot + 2] = static_cast<int32_t>(3 * nextSlot);
          mesh.twins[3 * nextSlot] = static_cast<int32_t>(3 * slot + 2);
        }
        // Outer edge P(t) -> P(t+1) and its twin, both ways (a twin in another
        // fan gets the same link from that fan's side).
        const int32_t twin = s.outerTwins[outerCursor + size_t(t)];
        const uint32_t self = 3 * slot + 1;
        mesh.twins[self] = twin;
        if (twin >= 0) mesh.twins[static_cast<uint32_t>(twin)] = static_cast<int32_t>(self);
      }
      firstSlot[side] = slotOf(0);
      lastSlot[side] = slotOf(m);
      holeCursor += size_t(m);
      outerCursor += size_t(m) + 1;
    }
    // Across the split edge: c->b (first fan, t=0) with b->c (second fan, last),
    // and a->c (first fan, last) with c->a (second fan, t=0).
    if (r.sideCount[1] > 0) {
      mesh.twins[3 * firstSlot[0]] = static_cast<int32_t>(3 * lastSlot[1] + 2);
      mesh.twins[3 * lastSlot[1] + 2] = static_cast<int32_t>(3 * firstSlot[0]);
      mesh.twins[3 * lastSlot[0] + 2] = static_cast<int32_t>(3 * firstSlot[1]);
      mesh.twins[3 * firstSlot[1]] = static_cast<int32_t>(3 * lastSlot[0] + 2);
    } else {
      mesh.twins[3 * firstSlot[0]] = kBoundary;
      mesh.twins[3 * lastSlot[0] + 2] = kBoundary;
    }
  }
}

}  // namespace detail

// Reads (or, for the encoder, writes) one refinement level and applies it to
// `mesh`. On failure `mesh` is unchanged: the topology is only touched once
// every symbol of the level has been read and checked. After the `finalLevel`
// nothing walks the mesh again, so its twins are neither updated nor kept.
template <class Coder, class Oracle>
Status refineLevel(Coder& coder, Oracle& oracle, RefinementModels& models, RefinementScratch& s, MeshState& mesh,
                   const QuantGrid& grid, const LevelEntry& expected, const std::vector<int32_t>& attributeMaxima,
                   bool finalLevel = false) {
  const uint32_t V0 = mesh.vertexCount();
  const uint32_t F0 = mesh.triangleCount();
  auto corrupt = [](const std::string& what) { return Status(StatusCode::Corrupt, what); };

  // Clear what the previous level (or a failed attempt at this one) marked.
  std::fill(s.consumed.begin(), s.consumed.end(), uint8_t(0));
  s.splits.clear();
  s.polygon.clear();
  s.polygonWedges.clear();
  s.holeFaces.clear();
  s.outerEdges.clear();
  s.outerTwins.clear();
  s.consumed.resize(F0, 0);
  if (s.marksDirty) std::fill(s.inSplit.begin(), s.inSplit.end(), uint8_t(0));
  if (s.inSplit.size() < V0) s.inSplit.resize(V0, 0);
  // The level's kind: a subdivision level is read by subdivision_level.h.
  if (coder.codeBit(models.subdivisionLevel, Coder::kIsEncoder && oracle.subdivision() ? 1 : 0))
    return detail::refineSubdivisionLevel(coder, oracle, models, s, mesh, grid, expected, attributeMaxima, finalLevel);

  s.sidesInMesh = false;
  // Room for this level's records, from its declared counts (already checked
  // against the limits), so that they are not grown by doubling: the final
  // level's are the decoder's largest. A side of a split replaces about two
  // triangles (valence 6); more only costs a reallocation.
  if (expected.vertexCount > V0 && expected.triangleCount > F0) {
    const size_t sides = expected.triangleCount - F0, holes = 2 * sides + sides / 4;
    reserveEmpty(s.splits, expected.vertexCount - V0);
    reserveEmpty(s.holeFaces, holes);
    reserveEmpty(s.polygon, holes + 2 * sides);
    if (mesh.hasWedges()) reserveEmpty(s.polygonWedges, holes + 2 * sides);
    reserveEmpty(s.outerEdges, holes + sides);
  }
  if (finalLevel) {  // the twins are not linked after the final level
    releaseMemory(s.outerTwins);
  }

  // 1. Connectivity: split bits and side sizes, walking each hole right away so
  //    that edges inside or beside it are known not to be split.
  const uint32_t halfEdges = 3 * F0;
  const uint32_t W0 = mesh.wedgeCount();
  uint32_t addedTriangles = 0, addedWedges = 0;
  int64_t lengths[3] = {0, 0, 0};  // of triangle lengthsOf, for the contexts of its edges
  uint32_t lengthsOf = UINT32_MAX;
  s.marksDirty = true;  // until every split has unmarked its vertices
  // h = 3 f + corner, both counted along: only a twin needs dividing by 3.
  for (uint32_t f = 0, h = 0; f < F0; ++f) {
    for (uint32_t corner = 0; corner < 3; ++corner, ++h) {
      // Reaching each edge's twin triangle, its apex vertex and whether it is in
      // a hole misses the cache on large meshes: ask for them a few edges ahead
      // (5% faster on feline; the hole mark, 1% more on feline and about 3% on
      // a mesh of 2 million triangles: scripts/decoder_ab.sh).
      if (h + 2 * kPrefetchAhead < halfEdges) {
        const int32_t t = mesh.twins[h + 2 * kPrefetchAhead];
        if (t >= 0) detail::prefetch(&mesh.triangles[static_cast<uint32_t>(t)]);
        detail::prefetch(&mesh.positions[3 * size_t(mesh.triangles[h + 2 * kPrefetchAhead])]);
      }
      if (h + kPrefetchAhead < halfEdges) {
        const int32_t t = mesh.twins[h + kPrefetchAhead];
        if (t >= 0) {
          detail::prefetch(&mesh.positions[3 * size_t(mesh.triangles[prevHalfEdge(static_cast<uint32_t>(t))])]);
          detail::prefetch(&mesh.twins[static_cast<uint32_t>(t) - static_cast<uint32_t>(t) % 3]);
          detail::prefetch(&s.consumed[static_cast<uint32_t>(t) / 3]);
        }
      }
      if (s.consumed[f] & kInHole) {
        h += 3 - corner;  // the rest of this triangle is inside a hole too
        break;
      }
      const int32_t twin = mesh.twins[h];
      if (twin == kNonManifold) continue;
      if (twin >= 0 && static_cast<uint32_t>(twin) < h) continue;  // visited from its twin
      if (twin >= 0 && (s.consumed[static_cast<uint32_t>(twin) / 3] & kInHole)) continue;
      if (f != lengthsOf) {
        lengthsOf = f;
        detail::triangleLengths(mesh, lengthsOf, lengths);
      }
      const int context = detail::splitContext(mesh, s.consumed.data(), lengths, h, static_cast<int>(corner), twin);
      const typename Oracle::Split answer = Coder::kIsEncoder ? oracle.splitAt(mesh, h) : typename Oracle::Split{};
      if (!coder.codeBit(models.split[context], answer.split ? 1 : 0)) continue;

      SplitRecord r{};
      r.firstHalfEdge = h;
      s.inSplit[mesh.from(h)] = 1;
      s.inSplit[mesh.to(h)] = 1;
      r.polygonBegin = static_cast<uint32_t>(s.polygon.size());
      const int first = detail::walkSide(coder, models, mesh, s, h, lengths, twin < 0 ? 1 : 0, answer.firstSide);
      if (first == 0) return corrupt("a split edge's strip does not match the mesh");
      r.sideCount[0] = static_cast<uint8_t>(first);
      int second = 0;
      if (twin >= 0) {
        second = detail::walkSide(coder, models, mesh, s, static_cast<uint32_t>(twin), nullptr, 1 + std::min(first, 3),
                                  answer.secondSide);
        if (second == 0) return corrupt("a split edge's strip does not match the mesh");
      }
      r.sideCount[1] = static_cast<uint8_t>(second);
      // Unmark the split's vertices: both polygons, a and b included.
      for (uint32_t e = r.polygonBegin; e < s.polygon.size(); ++e) s.inSplit[s.polygon[e]] = 0;
      addedTriangles += twin >= 0 ? 2 : 1;
      if (mesh.hasWedges()) {
        // A seam runs a-c-b when the coarse edge a-b already is one: the corners
        // at a or b differ between its two sides. c then has a wedge per side.
        const uint32_t* wf = s.polygonWedges.data() + r.sideBegin(0);
        const uint32_t* wg = s.polygonWedges.data() + r.sideBegin(1);
        const bool seam = twin >= 0 && (wf[first + 1] != wg[0] || wf[0] != wg[second + 1]);
        r.assignWedges(seam, W0, addedWedges);
      }
      s.splits.push_back(r);
    }
  }
  s.marksDirty = false;
  PWMESH_RETURN_IF_ERROR(detail::checkLevelCounts(mesh, s, expected, F0, W0, addedTriangles, addedWedges));
  const uint32_t added = static_cast<uint32_t>(s.splits.size());

  // Every polygon edge whose twin lies in another hole must be on that hole's polygon too.
  for (uint32_t h : s.outerEdges) s.consumed[h / 3] |= outerEdgeBit(h);
  for (uint32_t h : s.outerEdges) {
    const int32_t t = mesh.twins[h];
    if (t >= 0 && (s.consumed[static_cast<uint32_t>(t) / 3] & kInHole) && !(s.consumed[static_cast<uint32_t>(t) / 3] & outerEdgeBit(static_cast<uint32_t>(t))))
      return corrupt("holes of one level overlap");
  }

  // 2. Geometry: a prediction from the ring plus a coded detail coefficient.
  PWMESH_RETURN_IF_ERROR(detail::codeLevelGeometry(coder, oracle, models, s, mesh, grid, attributeMaxima, finalLevel, V0));
  // 3. Topology: replace each hole by the fan around its new vertex. The first m
  //    fan triangles of a side reuse the hole's slots; the last is appended.
  const uint32_t F1 = F0 + addedTriangles;
  mesh.triangles.resize(3 * size_t(F1));
  if (mesh.hasWedges()) mesh.cornerWedges.resize(3 * size_t(F1));
  // Twins, for the next level's walks: the old twins of the holes' outer edges
  // move to outerTwins, so that mesh.twins of an old outer edge is free to say
  // which new half-edge replaced it.
  const bool linkTwins = !finalLevel;
  if (linkTwins) {
    s.outerTwins.resize(s.outerEdges.size());
    for (size_t e = 0; e < s.outerEdges.size(); ++e) s.outerTwins[e] = mesh.twins[s.outerEdges[e]];
    mesh.twins.resize(3 * size_t(F1));
  }
  uint32_t appended = F0;
  size_t holeCursor = 0, outerCursor = 0;
  const std::vector<uint32_t>& fanSlots = s.holeFaces;  // slot t < m of a side is its hole's triangle t
  for (uint32_t i = 0; i < added; ++i) {
    const SplitRecord& r = s.splits[i];
    const uint32_t c = V0 + i;
    for (int side = 0; side < 2; ++side) {
      const int m = r.sideCount[side];
      if (m == 0) continue;
      const uint32_t* P = s.polygon.data() + r.sideBegin(side);
      const uint32_t last = appended++;
      for (int t = 0; t <= m; ++t) {
        const uint32_t slot = t < m ? fanSlots[holeCursor + size_t(t)] : last;
        uint32_t* tri = &mesh.triangles[3 * size_t(slot)];
        tri[0] = c;
        tri[1] = P[t];
        tri[2] = P[t + 1];
        if (mesh.hasWedges()) {
          const uint32_t* pw = s.polygonWedges.data() + r.sideBegin(side);
          uint32_t* cw = &mesh.cornerWedges[3 * size_t(slot)];
          cw[0] = r.wedge(side);
          cw[1] = pw[t];
          cw[2] = pw[t + 1];
        }
        if (linkTwins) mesh.twins[s.outerEdges[outerCursor + size_t(t)]] = static_cast<int32_t>(3 * slot + 1);
      }
      holeCursor += size_t(m);
      outerCursor += size_t(m) + 1;
    }
  }
  if (linkTwins) detail::linkFanTwins(s, mesh, F0);
  else releaseMemory(mesh.twins);
  detail::appendNewVertexData(s, mesh, V0);
  return Status::ok();
}

}  // namespace pwmesh::codec
