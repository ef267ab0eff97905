// Step 2 of every refinement level, whatever its connectivity: each new
// vertex's position, a prediction from its ring plus a detail coefficient, and
// the attributes of its wedges. The level's splits (SplitRecord) are already
// read, and their sides are known (sidesOf). Appendix A.7.6 to A.7.9 of the extension
// spec describes the same steps.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/codec/integer_coder.h"
#include "pwmesh/codec/lifting.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/codec/refinement_state.h"
#include "pwmesh/codec/vertex_predictor.h"
#include "pwmesh/status.h"

namespace pwmesh::codec {
namespace detail {

// The axes in decreasing order of the normal estimate's squared components
// `sq` (which it fills), ties by axis index. The detail mostly lies along the
// normal, so the axis nearest to it is coded first, and its sign tells the
// others which way the detail points (coefficientSignContext). Against x, y, z
// in turn, the shared models' mean size ratio to Draco falls 0.7% at Q12 and
// 1.0% at Q10; the order alone gives about half of it.
inline void axesByNormal(const int64_t normal[3], __int128 sq[3], int order[3]) {
  for (int k = 0; k < 3; ++k) {
    sq[k] = static_cast<__int128>(normal[k]) * normal[k];
    order[k] = k;
  }
  if (sq[order[1]] > sq[order[0]]) std::swap(order[0], order[1]);
  if (sq[order[2]] > sq[order[1]]) std::swap(order[1], order[2]);
  if (sq[order[1]] > sq[order[0]]) std::swap(order[0], order[1]);
}

// Rounded n / d for d != 0, halves up (towards +infinity), for either sign.
inline int64_t roundedDivision(int64_t n, int64_t d) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  return floorDivide(2 * n + d, 2 * d);
}

// The plane correction of a new vertex's first coefficient (axis order[0]):
// w/4 of the value a detail lying in the plane normal to `normal` would have
// there, given its components `second` and `third` on the other two axes.
// A detail is mostly a slip along the surface, and on a surface tilted
// against the axes a slip moves every axis, the normal's main axis too; the
// decoder reads the first coefficient less this correction. The normal is cut
// to 20 bits first (its direction is what counts) so that the products fit 64
// bits: |second|, |third| < 2^24 give |w n second| < 2^47.
inline int64_t planeCorrection(const int64_t normal[3], const int order[3], int64_t second, int64_t third, int w) {
  const int64_t largest = normal[order[0]] < 0 ? -normal[order[0]] : normal[order[0]];
  if (w == 0 || largest == 0) return 0;
  int64_t n0 = normal[order[0]], n1 = normal[order[1]], n2 = normal[order[2]];
  if (largest >= (int64_t(1) << 20)) {  // most normals are smaller: nothing to cut
    int cut = 0;
    while ((largest >> cut) >= (int64_t(1) << 20)) ++cut;
    n0 = floorDivide(n0, int64_t(1) << cut);
    n1 = floorDivide(n1, int64_t(1) << cut);
    n2 = floorDivide(n2, int64_t(1) << cut);
  }
  return roundedDivision(-w * (n1 * second + n2 * third), 4 * n0);
}

// The sign model of the coefficient coded `rank`th (axis order[rank]), whose
// share of the normal is `share`, after the coefficients d of the earlier
// ranks. The first axis, or any axis while the first coefficient is 0: the
// normal's sign on the axis, when the axis has a share (contexts 0 to 2).
// Later axes: the detail is taken to point along the normal the way the first
// coefficient does, which predicts their signs, in contexts by their share and,
// on the third axis, by whether the second's sign came out as predicted.
inline int coefficientSignContext(const int64_t normal[3], const int order[3], const int32_t d[3], int rank, int share) {
  const int k = order[rank];
  const int32_t first = d[order[0]];
  if (rank == 0 || first == 0 || normal[k] == 0) return share == 0 ? kNoSignHint : (normal[k] > 0 ? 2 : 0);
  const bool along = (first > 0) == (normal[order[0]] > 0);  // the detail points the normal's way
  auto predicted = [&](int axis) { return along == (normal[axis] > 0); };  // a positive coefficient on that axis
  int group = share > 0 ? 1 : 0;
  if (rank == 2 && d[order[1]] != 0) group += (d[order[1]] > 0) == predicted(order[1]) ? 2 : 4;
  return 3 + 2 * group + (predicted(k) ? 1 : 0);
}

inline int coefficientClass(int32_t v) {
  const uint32_t a = v < 0 ? static_cast<uint32_t>(-int64_t(v)) : static_cast<uint32_t>(v);
  return a == 0 ? 0 : (a < 4 ? 1 : 2);
}

// The context of a new vertex's precision shift: four times the mean shift of
// its ring, rounded (both sides' polygons, so the split edge's ends count
// twice). A shift follows the distance to the vertex's nearest neighbour, and
// the shifts already read around it say how dense the mesh is there: on cow
// this codes the shifts in 17% fewer bits than the parents' smaller shift did.
inline int ringShiftContext(const MeshState& mesh, const SplitSides& sides, const SplitRecord& r) {
  uint32_t sum = 0, count = 0;
  for (int side = 0; side < 2; ++side) {
    const int m = r.sideCount[side];
    if (m == 0) continue;
    for (int t = 0; t < m + 2; ++t) sum += mesh.precisionShift[sides.P[side][t]];
    count += static_cast<uint32_t>(m) + 2;
  }
  // Side 0 always has a triangle (walkSide and the subdivision level see to
  // it), so count >= 3.
  return static_cast<int>(std::min<uint32_t>((8 * sum + count) / (2 * count), kRingShiftContexts - 1));
}

// What a new vertex's coefficients are read against: its prediction (when
// `predict`: a lifted level predicts later), the span of its split edge, and
// the normal estimate. The detail mostly lies along the surface normal,
// estimated from the split edge and the two apexes: its axis shares select
// the models and its sign (the surface is oriented) hints at the detail's
// sign. `sidesOut`, when given, receives the split's sides.
struct VertexFrame {
  int32_t prediction[3] = {0, 0, 0};
  int64_t span = 0;
  int64_t normal[3] = {0, 0, 0};
};

// Inlined into both callers on GCC and Clang: out of line, it cost the decoder
// 2% more instructions on feline (callgrind), as gatherPredictionInputs did.
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
inline void vertexFrame(const MeshState& mesh, const RefinementScratch& s, const SplitRecord& r, bool predict, int weightT,
                        int weightU, int32_t maxValue, VertexFrame& f, SplitSides* sidesOut = nullptr) {
  const uint32_t a = mesh.from(r.firstHalfEdge), b = mesh.to(r.firstHalfEdge);
  for (int k = 0; k < 3; ++k) {
    const int64_t pa = mesh.positions[3 * a + k], pb = mesh.positions[3 * b + k];
    f.span = std::max<int64_t>(f.span, pa > pb ? pa - pb : pb - pa);
  }
  SplitSides local;
  SplitSides& sides = sidesOut ? *sidesOut : local;
  sidesOf(mesh, s, r, sides);
  if (predict) {
    PredictionInputs inputs;
    gatherPredictionInputs(mesh, r.firstHalfEdge, sides.P[0], r.sideCount[0], sides.P[1], r.sideCount[1], weightU > 0, inputs);
    for (int k = 0; k < 3; ++k) f.prediction[k] = predictAxis(inputs, k, weightT, weightU, maxValue);
  }
  const uint32_t x = sides.P[0][r.sideCount[0]];
  int64_t across[3], edge[3];
  for (int k = 0; k < 3; ++k) {
    const int64_t pa = mesh.positions[3 * a + k], pb = mesh.positions[3 * b + k], px = mesh.positions[3 * x + k];
    edge[k] = pb - pa;
    across[k] = r.sideCount[1] ? px - mesh.positions[3 * sides.P[1][r.sideCount[1]] + k] : 2 * px - pa - pb;
  }
  f.normal[0] = edge[1] * across[2] - edge[2] * across[1];
  f.normal[1] = edge[2] * across[0] - edge[0] * across[2];
  f.normal[2] = edge[0] * across[1] - edge[1] * across[0];
}

// Reads (or writes) the geometry of the level whose splits `s` holds, and
// appends the new vertices to mesh.positions (and their shifts and wedge
// values to `s`). On failure the mesh's positions are as they were. V0 is the
// vertex count before the level.
template <class Coder, class Oracle>
Status codeLevelGeometry(Coder& coder, Oracle& oracle, RefinementModels& models, RefinementScratch& s, MeshState& mesh,
                         const QuantGrid& grid, const std::vector<int32_t>& attributeMaxima, bool finalLevel, uint32_t V0) {
  auto corrupt = [](const std::string& what) { return Status(StatusCode::Corrupt, what); };
  const uint32_t added = static_cast<uint32_t>(s.splits.size());
  int weightT = 0, weightU = 0;
  if constexpr (Coder::kIsEncoder) oracle.predictor(mesh, s, weightT, weightU);
  weightT = coder.codeSymbol(models.predictorWeight, weightT);
  if (coder.codeBit(models.curvature, weightU > 0 ? 1 : 0))
    weightU = 1 + static_cast<int>(coder.codeDirect(kCurvatureWeightBits, static_cast<uint32_t>(weightU - 1)));
  else
    weightU = 0;
  // A lifted level codes every coefficient first (its contexts see the moved
  // coarse vertices), then puts the coarse vertices back, then predicts.
  int lift = 0;
  if (mesh.lifting) {
    const int known = Coder::kIsEncoder ? oracle.lifting() : 0;
    if (coder.codeBit(models.lifting, known > 0 ? 1 : 0))
      lift = 1 + static_cast<int>(coder.codeDirect(kLiftingWeightBits, static_cast<uint32_t>(known - 1)));
  }
  const int32_t maxValue = static_cast<int32_t>(grid.maxValue());
  // The level's plane correction weight, which the encoder estimates from the
  // level's true details (each split's frame is computed again below).
  int planeWeight = 0;
  if constexpr (Coder::kIsEncoder) {
    for (uint32_t i = 0; i < static_cast<uint32_t>(s.splits.size()); ++i) {
      VertexFrame f;
      vertexFrame(mesh, s, s.splits[i], lift == 0, weightT, weightU, maxValue, f);
      const int shift = mesh.adaptive ? oracle.shift(i) : 0;
      int64_t truth[3];
      for (int k = 0; k < 3; ++k) truth[k] = oracle.coefficient(i, k, f.prediction[k] >> shift);
      __int128 sq[3];
      int order[3];
      detail::axesByNormal(f.normal, sq, order);
      int64_t first[kPlaneWeights];
      for (int w = 0; w < kPlaneWeights; ++w)
        first[w] = truth[order[0]] - detail::planeCorrection(f.normal, order, truth[order[1]], truth[order[2]], w);
      oracle.addPlaneCandidates(first);
    }
    planeWeight = oracle.planeWeight();
  }
  planeWeight = coder.codeSymbol(models.planeWeight, planeWeight);
  const PositionBounds bounds = positionBounds(grid.maxValue(), mesh.lifting, finalLevel);
  // The new vertices go straight to the end of mesh.positions (their
  // predictions read old vertices only); a failure takes them off again, and
  // puts back the coarse vertices a lifted level restored (`restored` splits).
  mesh.positions.resize(3 * (size_t(V0) + added));
  s.details.clear();
  s.liftedVertices.clear();
  uint32_t restored = 0;
  // Moves the ends of split i by `sign` times its lifting move.
  auto moveEnds = [&](uint32_t i, int sign) {
    const SplitRecord& r = s.splits[i];
    const int shift = mesh.adaptive ? s.newShifts[i] : 0;
    const uint32_t ends[2] = {mesh.from(r.firstHalfEdge), mesh.to(r.firstHalfEdge)};
    int64_t moved[2][3];
    for (int e = 0; e < 2; ++e)
      for (int k = 0; k < 3; ++k) {
        moved[e][k] = mesh.positions[3 * size_t(ends[e]) + size_t(k)] +
                      sign * liftingMove(lift, int64_t(s.details[3 * size_t(i) + size_t(k)]) * (int64_t(1) << shift));
        // Far outside what any valid stream holds, and within int32.
        if (moved[e][k] < -(int64_t(1) << 30) || moved[e][k] > (int64_t(1) << 30)) return false;
      }
    for (int e = 0; e < 2; ++e)
      for (int k = 0; k < 3; ++k) mesh.positions[3 * size_t(ends[e]) + size_t(k)] = static_cast<int32_t>(moved[e][k]);
    return true;
  };
  auto failGeometry = [&](Status status) {
    while (restored > 0) moveEnds(--restored, +1);
    mesh.positions.resize(3 * size_t(V0));
    s.liftedVertices.clear();
    return status;
  };
  s.newWedgeValues.clear();
  s.newShifts.clear();
  const int maxShift = grid.bits - kMinAdaptiveBits;
  const int stride = mesh.attributeStride;
  models.addAttributeModels(stride);
  bool ok = true;
  for (uint32_t i = 0; i < added; ++i) {
    const SplitRecord& r = s.splits[i];
    SplitSides sides;
    VertexFrame frame;
    vertexFrame(mesh, s, r, lift == 0, weightT, weightU, maxValue, frame, &sides);
    int32_t* prediction = frame.prediction;
    int64_t span = frame.span;
    // Adaptive precision: the vertex is sent without its `shift` low bits and
    // rebuilt at the centre of its cell; the prediction drops the same bits.
    int shift = 0;
    if (mesh.adaptive) {
      const int context = detail::ringShiftContext(mesh, sides, r);
      shift = coder.codeSymbol(models.shift[size_t(context)], Coder::kIsEncoder ? oracle.shift(i) : 0);
      if (shift > maxShift) return failGeometry(corrupt("a vertex's precision is below the minimum"));
      for (int k = 0; k < 3; ++k) prediction[k] >>= shift;
      span >>= shift;
      s.newShifts.push_back(static_cast<uint8_t>(shift));
    }
    const int scale = std::min(bitLength(static_cast<uint32_t>(std::min<int64_t>(span, UINT32_MAX))), kCoefficientScaleBuckets - 1);
    const int64_t* normal = frame.normal;
    IntegerModel* scaleModels = &models.coefficient[scale * kCoefficientAxisContexts];
    int32_t d[3] = {0, 0, 0};
    __int128 sq[3];
    int order[3];
    detail::axesByNormal(normal, sq, order);
    const __int128 n2 = sq[0] + sq[1] + sq[2];
    // The values coded by rank: the details, but the first less its plane
    // correction, which is added back once the other two are read.
    int32_t coded[3] = {0, 0, 0};
    if constexpr (Coder::kIsEncoder) {
      int64_t truth[3];
      for (int k = 0; k < 3; ++k) truth[k] = oracle.coefficient(i, k, prediction[k]);
      coded[0] = static_cast<int32_t>(truth[order[0]] - detail::planeCorrection(normal, order, truth[order[1]], truth[order[2]], planeWeight));
      coded[1] = static_cast<int32_t>(truth[order[1]]);
      coded[2] = static_cast<int32_t>(truth[order[2]]);
    }
    int earlier = 0;
    for (int rank = 0; rank < 3; ++rank) {
      const int k = order[rank];
      const int share = 2 * sq[k] > n2 ? 2 : (8 * sq[k] > n2 ? 1 : 0);
      const int sign = detail::coefficientSignContext(normal, order, d, rank, share);
      d[k] = codeInteger(coder, scaleModels[share * 3 + earlier], coded[rank], ok, sign);
      earlier = std::max(earlier, detail::coefficientClass(d[k]));
    }
    // |d| < 2^24 each, so the first stays below 2^26.
    d[order[0]] = static_cast<int32_t>(d[order[0]] + detail::planeCorrection(normal, order, d[order[1]], d[order[2]], planeWeight));
    for (int k = 0; k < 3 && lift == 0; ++k) {
      const int64_t v = int64_t(prediction[k]) + d[k];
      if (!ok || v < (bounds.low >> shift) || v > (bounds.high >> shift))
        return failGeometry(corrupt("a vertex falls outside the quantization grid"));
      mesh.positions[3 * (size_t(V0) + i) + k] = static_cast<int32_t>(cellCentre(v, shift));
    }
    if (lift > 0) {
      if (!ok) return failGeometry(corrupt("a coefficient is out of range"));
      s.details.insert(s.details.end(), d, d + 3);
    }
    // Attributes of the new wedges, predicted from the parents' wedges on the same side.
    for (int side = 0; side < (mesh.hasWedges() ? 2 : 0); ++side) {
      if (side == 1 && !r.seam) break;
      const uint32_t* pw = sides.W[side];
      const int m = r.sideCount[side];
      const uint32_t wa = pw[side == 0 ? m + 1 : 0], wb = pw[side == 0 ? 0 : m + 1];
      for (int c = 0; c < stride; ++c) {
        const int64_t va = mesh.wedgeValues[size_t(wa) * size_t(stride) + size_t(c)];
        const int64_t vb = mesh.wedgeValues[size_t(wb) * size_t(stride) + size_t(c)];
        const int64_t both = va + vb;
        const int32_t pred = static_cast<int32_t>(both >= 0 ? both / 2 : -((-both + 1) / 2));  // floor((va + vb) / 2)
        const int bucket = std::min(bitLength(static_cast<uint32_t>(va > vb ? va - vb : vb - va)), kAttributeScaleBuckets - 1);
        const int32_t delta = codeInteger(coder, models.attribute[size_t(c) * kAttributeScaleBuckets + size_t(bucket)],
                                          Coder::kIsEncoder ? oracle.wedgeValue(i, side, c, pred) : 0, ok);
        const int64_t value = int64_t(pred) + delta;
        if (!ok || !attributeValueInRange(value, attributeMaxima[size_t(c)]))
          return failGeometry(corrupt("an attribute value falls outside its range"));
        s.newWedgeValues.push_back(static_cast<int32_t>(value));
      }
    }
  }
  if constexpr (!Coder::kIsEncoder) {
    if (coder.overran()) return failGeometry(Status(StatusCode::Truncated, "level ends before its last symbol"));
  }
  if (lift > 0) {
    // Restore the coarse vertices, then predict from them as an unlifted level would.
    for (; restored < added; ++restored) {
      if (!moveEnds(restored, -1)) return failGeometry(corrupt("a lifted vertex moves out of range"));
      const SplitRecord& r = s.splits[restored];
      s.liftedVertices.push_back(mesh.from(r.firstHalfEdge));
      s.liftedVertices.push_back(mesh.to(r.firstHalfEdge));
    }
    for (uint32_t i = 0; i < added; ++i) {
      const SplitRecord& r = s.splits[i];
      for (uint32_t v : {mesh.from(r.firstHalfEdge), mesh.to(r.firstHalfEdge)})
        for (int k = 0; k < 3; ++k) {
          const int64_t p = mesh.positions[3 * size_t(v) + size_t(k)];
          if (p < bounds.low || p > bounds.high) return failGeometry(corrupt("a lifted vertex moves out of range"));
        }
    }
    for (uint32_t i = 0; i < added; ++i) {
      const SplitRecord& r = s.splits[i];
      SplitSides sides;
      sidesOf(mesh, s, r, sides);
      PredictionInputs inputs;
      gatherPredictionInputs(mesh, r.firstHalfEdge, sides.P[0], r.sideCount[0], sides.P[1], r.sideCount[1], weightU > 0, inputs);
      const int shift = mesh.adaptive ? s.newShifts[i] : 0;
      for (int k = 0; k < 3; ++k) {
        const int64_t v = int64_t(predictAxis(inputs, k, weightT, weightU, maxValue) >> shift) + s.details[3 * size_t(i) + size_t(k)];
        if (v < (bounds.low >> shift) || v > (bounds.high >> shift))
          return failGeometry(corrupt("a vertex falls outside the quantization grid"));
        mesh.positions[3 * (size_t(V0) + i) + k] = static_cast<int32_t>(cellCentre(v, shift));
      }
    }
  }
  // The last level of a lifted stream lies on the grid: the vertices no later
  // level moved back are checked here.
  if (mesh.lifting && finalLevel) {
    for (size_t j = 0; j < 3 * size_t(V0); ++j)
      if (mesh.positions[j] < 0 || mesh.positions[j] > maxValue) return failGeometry(corrupt("the last level lies off the grid"));
  }
  return Status::ok();
}

}  // namespace detail
}  // namespace pwmesh::codec
