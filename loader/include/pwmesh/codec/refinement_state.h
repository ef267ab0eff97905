// What the refinement levels share: the adaptive models, which persist from
// level to level, the records of a level's new vertices, the scratch buffers,
// and what the encoder's oracle answers (the decoder's knows nothing).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/codec/entropy_models.h"
#include "pwmesh/codec/format.h"
#include "pwmesh/codec/integer_coder.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/status.h"

namespace pwmesh::codec {

constexpr int kSplitLengthBuckets = 10;
constexpr uint32_t kPrefetchAhead = 16;  // half-edges
constexpr int kSplitContexts = 3 * 2 * 2 * kSplitLengthBuckets;  // longest-edge class x boundary x near-a-hole x length
constexpr int kApexClasses = 5;
constexpr int kSideKinds = 5;         // first side (interior, boundary edge), second side after m = 1, 2, 3+
constexpr int kSideSteps = 4;         // the walk's step: 1, 2, 3, 4+
constexpr int kSideLengthBuckets = 5; // the crossed edge's length against the split edge's
constexpr int kSideContexts = kSideKinds * kSideSteps * kSideLengthBuckets * 4;  // x longest in each triangle
constexpr int kCoefficientScaleBuckets = 16;
constexpr int kCoefficientAxisContexts = 9;  // the axis's share of the normal x the earlier axes' magnitude
constexpr int kAttributeScaleBuckets = 8;
constexpr int kPlaneWeights = 5;  // each level's plane correction weight, 0..4 quarters (level_geometry.h)
// A subdivision level's split bits: boundary x how many of the four wing edges
// are decided (0..4) and how many of those split.
constexpr int kSubdivisionSplitContexts = 2 * 15;
constexpr int kDiagonalContexts = 3;  // which of a 1:3 quad's diagonals looks shorter, or neither
constexpr uint32_t kNoMidpoint = UINT32_MAX;

// The shift models start from their context's guess, the ring's mean shift
// rounded (context / 4), as if seen four times and its neighbours once: a mesh
// of a few thousand vertices codes too few shifts to learn 29 models from even
// odds.
inline std::vector<FrequencyModel> ringShiftModels() {
  std::vector<FrequencyModel> models(kRingShiftContexts, FrequencyModel(kMaxQuantBits - kMinAdaptiveBits + 1));
  for (int c = 0; c < kRingShiftContexts; ++c) {
    const int guess = (c + 2) / 4;
    models[size_t(c)].favour(guess, 4);
    models[size_t(c)].favour(guess - 1, 1);
    models[size_t(c)].favour(guess + 1, 1);
  }
  return models;
}

// Adaptive models of the refinement levels. They persist from level to level,
// so decoding level k needs levels 0..k-1 first (as it must anyway).
struct RefinementModels {
  BitModel split[kSplitContexts];
  // Side sizes, one "the strip goes on" bit per step of the walk (see walkSide).
  BitModel sideMore[kSideContexts];
  IntegerModel coefficient[kCoefficientScaleBuckets * kCoefficientAxisContexts];
  std::vector<IntegerModel> attribute;  // per coded attribute integer x kAttributeScaleBuckets
  // Adaptive precision: a new vertex's shift, by its ring's mean shift
  // (level_geometry.h, ringShiftContext).
  std::vector<FrequencyModel> shift = ringShiftModels();
  // Each level's predictor (see vertex_predictor.h): the centroid's weight t,
  // and whether a curvature term follows.
  FrequencyModel predictorWeight = FrequencyModel(kPredictorWeights);
  // Each level's weight of the first coefficient's plane correction (level_geometry.h).
  FrequencyModel planeWeight = FrequencyModel(kPlaneWeights);
  BitModel curvature;
  // In a lifted stream: whether the level lifts (its weight follows as direct bits).
  BitModel lifting;
  // Each level's kind: general (splits with walked sides) or subdivision
  // (every coarse edge may split, and the triangles split 1:2, 1:3 or 1:4).
  BitModel subdivisionLevel;
  BitModel subdivisionSplit[kSubdivisionSplitContexts];
  BitModel diagonal[kDiagonalContexts];

  // A detail is typically a sixteenth of its split edge's span: the exponent
  // models of scale bucket s start from mode max(1, s - 4) (measured on the
  // shared models, whose trained models peak there).
  RefinementModels() {
    for (int s = 0; s < kCoefficientScaleBuckets; ++s) {
      IntegerModel prior;
      setExponentPrior(prior, std::max(1, s - 4));
      std::fill_n(&coefficient[s * kCoefficientAxisContexts], kCoefficientAxisContexts, prior);
    }
  }
  // The attribute models, made at the first level that needs them: an
  // attribute delta is typically a half of its parents' difference, so bucket
  // b starts from mode max(1, b - 1).
  void addAttributeModels(int stride) {
    if (attribute.size() >= size_t(stride) * kAttributeScaleBuckets) return;
    const size_t made = attribute.size();
    attribute.resize(size_t(stride) * kAttributeScaleBuckets);
    for (size_t j = made; j < attribute.size(); ++j) {
      const int bucket = static_cast<int>(j % kAttributeScaleBuckets);
      setExponentPrior(attribute[j], std::max(1, bucket - 1));
    }
  }
};

// One new vertex found while reading a level. 16 bytes: the largest level
// holds one per new vertex.
struct SplitRecord {
  uint32_t firstHalfEdge;  // a->b, in the triangle where the edge was visited
  uint32_t polygonBegin;   // offset into RefinementScratch::polygon of side 0's polygon; side 1's follows it
  uint32_t firstWedge;     // the new vertex's wedge on side 0
  uint8_t sideCount[2];    // m of each side (0 for the missing side of a boundary edge)
  uint8_t seam;            // 1 when a seam runs a-c-b: side 1 then has the next wedge
  uint32_t sideBegin(int side) const { return side == 0 ? polygonBegin : polygonBegin + sideCount[0] + 2u; }
  uint32_t wedge(int side) const { return side == 0 ? firstWedge : firstWedge + seam; }
  // Numbers the new vertex's wedges from W0 + added (which it advances): one,
  // or one per side on a seam.
  void assignWedges(bool onSeam, uint32_t W0, uint32_t& added) {
    firstWedge = W0 + added;
    seam = onSeam ? 1 : 0;
    added += onSeam ? 2 : 1;
  }
};

// RefinementScratch::consumed's bits (described there).
constexpr uint8_t kInHole = 1, kBesideHole = 16;
constexpr uint8_t outerEdgeBit(uint32_t h) { return static_cast<uint8_t>(2u << (h % 3)); }

// Buffers reused from level to level so that refinement allocates only when the
// mesh grows.
struct RefinementScratch {
  std::vector<SplitRecord> splits;
  std::vector<uint32_t> polygon;       // per side: m+2 vertices P0..P(m+1)
  std::vector<uint32_t> polygonWedges; // parallel to polygon: each vertex's wedge on that side
  std::vector<uint32_t> holeFaces;     // per side: the m coarse triangles it replaces, in walk order
  std::vector<uint32_t> outerEdges;    // per side: the old half-edge of each polygon edge P(t)->P(t+1)
  std::vector<int32_t> outerTwins;     // per side: that half-edge's twin before the level
  // Per coarse triangle: bit 0 (kInHole), replaced in this level; bit 1 + k,
  // its half-edge k is an outer edge of its hole; bit 4 (kBesideHole), a
  // triangle across one of its edges is replaced. Cleared whole at the start
  // of a level, which visits every coarse triangle anyway.
  std::vector<uint8_t> consumed;
  // Per vertex: 1 while the split being read uses it (the distinctness check).
  // All clear between splits; marksDirty says a failed level left some set.
  std::vector<uint8_t> inSplit;
  bool marksDirty = false;
  std::vector<int32_t> newWedgeValues; // attributeStride per new wedge
  std::vector<uint8_t> newShifts;      // adaptive precision of each new vertex
  std::vector<int32_t> details;        // a lifted level's coefficients, 3 per split, until its coarse vertices are restored
  // The old vertices a lifted level moved, in split order (a vertex that ends
  // several split edges appears once for each); empty when it did not lift.
  std::vector<uint32_t> liftedVertices;
  // A subdivision level stores no polygons: each side is the triangle beside
  // the split edge, read off the mesh (sidesOf), which saves a sixth of the
  // decoder's memory on the largest level.
  bool sidesInMesh = false;
  // A subdivision level's new vertex on each coarse half-edge (kNoMidpoint
  // where the edge does not split), and the diagonal of each triangle that
  // splits 1:3.
  std::vector<uint32_t> midpointOf;
  std::vector<uint8_t> diagonals;
  // Where a subdivision level appends each coarse triangle's children after the first.
  std::vector<uint32_t> childBase;

  // Heap bytes of every buffer above: a new one goes in here too.
  size_t memoryBytes() const {
    return capacityBytes(splits) + capacityBytes(polygon) + capacityBytes(polygonWedges) + capacityBytes(holeFaces) +
           capacityBytes(outerEdges) + capacityBytes(outerTwins) + capacityBytes(consumed) + capacityBytes(inSplit) +
           capacityBytes(newWedgeValues) +
           capacityBytes(newShifts) + capacityBytes(details) + capacityBytes(liftedVertices) + capacityBytes(midpointOf) +
           capacityBytes(diagonals) + capacityBytes(childBase);
  }
};

namespace detail {

// Both kinds of level, once their splits are read: what they add must be what
// the level table declares.
inline Status checkLevelCounts(const MeshState& mesh, const RefinementScratch& s, const LevelEntry& expected, uint32_t F0,
                               uint32_t W0, uint32_t addedTriangles, uint32_t addedWedges) {
  const uint32_t added = static_cast<uint32_t>(s.splits.size());
  if (!mesh.hasWedges()) addedWedges = added;
  if (uint64_t(mesh.vertexCount()) + added != expected.vertexCount || uint64_t(F0) + addedTriangles != expected.triangleCount ||
      uint64_t(W0) + addedWedges != expected.wedgeCount)
    return Status(StatusCode::Corrupt, "level adds " + std::to_string(added) + " vertices and " + std::to_string(addedTriangles) +
                                           " triangles, but its table entry says otherwise");
  return Status::ok();
}

// Both kinds of level, at their end: the new vertices' shifts and wedges
// (their positions are already appended).
inline void appendNewVertexData(const RefinementScratch& s, MeshState& mesh, uint32_t V0) {
  if (mesh.adaptive) mesh.precisionShift.insert(mesh.precisionShift.end(), s.newShifts.begin(), s.newShifts.end());
  if (!mesh.hasWedges()) return;
  for (uint32_t i = 0; i < s.splits.size(); ++i) {
    mesh.wedgeVertex.push_back(V0 + i);
    if (s.splits[i].seam) mesh.wedgeVertex.push_back(V0 + i);
  }
  mesh.wedgeValues.insert(mesh.wedgeValues.end(), s.newWedgeValues.begin(), s.newWedgeValues.end());
}

}  // namespace detail

// The two side polygons of a split, P[side][0..m+1], and their wedges when the
// mesh has any: the stored ones, or the single triangles beside the edge.
struct SplitSides {  // filled by sidesOf; left uninitialized, since it is made once per new vertex
  const uint32_t* P[2];
  const uint32_t* W[2];
  uint32_t local[2][3];
  uint32_t localWedges[2][3];
};

inline void sidesOf(const MeshState& mesh, const RefinementScratch& s, const SplitRecord& r, SplitSides& out) {
  if (!s.sidesInMesh) {
    for (int side = 0; side < 2; ++side) {
      out.P[side] = s.polygon.data() + r.sideBegin(side);
      out.W[side] = mesh.hasWedges() ? s.polygonWedges.data() + r.sideBegin(side) : nullptr;
    }
    return;
  }
  for (int side = 0; side < 2; ++side) {
    out.P[side] = out.local[side];
    out.W[side] = mesh.hasWedges() ? out.localWedges[side] : nullptr;
    if (r.sideCount[side] == 0) continue;
    const uint32_t e = side == 0 ? r.firstHalfEdge : static_cast<uint32_t>(mesh.twins[r.firstHalfEdge]);
    const uint32_t corner[3] = {nextHalfEdge(e), prevHalfEdge(e), e};  // P = to(e), apex(e), from(e)
    for (int j = 0; j < 3; ++j) {
      out.local[side][j] = mesh.triangles[corner[j]];
      if (mesh.hasWedges()) out.localWedges[side][j] = mesh.cornerWedges[corner[j]];
    }
  }
}

// What the encoder knows and the decoder reads. The decoder uses NoOracle.
struct NoOracle {
  struct Split {
    bool split = false;
    int firstSide = 0, secondSide = 0;
  };
  Split splitAt(const MeshState&, uint32_t /*halfEdge*/) { return {}; }
  // The level's predictor weights t and u (see vertex_predictor.h).
  void predictor(const MeshState&, const RefinementScratch&, int& /*t*/, int& /*u*/) {}
  int32_t coefficient(uint32_t /*split*/, int /*axis*/, int32_t /*prediction*/) { return 0; }
  int32_t wedgeValue(uint32_t /*split*/, int /*side*/, int /*component*/, int32_t /*prediction*/) { return 0; }
  int shift(uint32_t /*split*/) { return 0; }
  // The encoder's choice of the level's plane correction weight: it is shown
  // each new vertex's first coefficient under every weight.
  void addPlaneCandidates(const int64_t* /*firstByWeight*/) {}
  int planeWeight() { return 0; }
  // The level's lifting weight (lifting.h), 0 for none.
  int lifting() { return 0; }
  // Whether the level is a subdivision level (subdivision_level.h), and the
  // diagonal of coarse triangle f, which splits 1:3 with half-edges k and k+1 split.
  bool subdivision() { return false; }
  int diagonal(const MeshState&, uint32_t /*f*/, int /*k*/) { return 0; }
};

}  // namespace pwmesh::codec
