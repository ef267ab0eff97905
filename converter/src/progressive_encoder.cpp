// The encoder: quantize, analyse (simplify pass by pass), then code the base
// mesh and every level from coarse to fine by running the decoder's own code
// (refinement.h, base_mesh_coder.h) with an oracle that knows the answers.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "adaptive_precision.h"
#include "carried_vertices.h"
#include "coefficient_cost.h"
#include "edge_key.h"
#include "hole_error_budget.h"
#include "lifting_analysis.h"
#include "mesh_simplifier.h"
#include "oriented_triangle.h"
#include "subdivision_midpoints.h"
#include "subdivision_pass.h"
#include "pwmesh/codec/base_mesh_coder.h"
#include "pwmesh/codec/range_encoder.h"
#include "pwmesh/codec/refinement.h"
#include "pwmesh/encoder.h"
#include "pwmesh/attribute_quantizer.h"
#include "pwmesh/position_quantizer.h"

namespace pwmesh {
namespace {

// A level costs about 4 bytes on top of its vertices (table entry, coder flush,
// predictor), while a base vertex costs about 5 bytes: measured over the shared
// models at Q10, stopping below 2 removals gives the smallest streams (3 and 1
// were 0.06% and 0.03% larger on average; with bitstream 9's larger table
// entries, 3 was best, and 8 was 0.3% larger).
constexpr size_t kMinRemovedPerLevel = 2;

// General passes that take out a subdivision's misfits before the subdivision
// level takes out the rest; past this, the subdivision is undone by general
// passes alone.
constexpr int kMaxMisfitPasses = 8;

struct BaseOracle {
  const std::vector<uint32_t>& triangles;      // decoder vertex numbering
  const std::vector<uint32_t>& cornerWedges;   // source wedge numbering, parallel to triangles
  const std::vector<int32_t>& grid;            // source vertex numbering
  const std::vector<uint32_t>& decodedToSource;
  const std::vector<uint32_t>& isolatedWedge;  // per source vertex: its wedge when no triangle uses it
  const std::vector<int32_t>& wedgeValues;     // source wedges
  int stride;
  std::vector<int64_t>& wedgeToDecoded;        // source wedge -> decoder wedge
  std::vector<uint32_t>& decodedWedgeToSource;

  uint32_t corner(uint32_t f, int k) { return triangles[3 * size_t(f) + size_t(k)]; }
  int32_t position(uint32_t v, int axis) { return grid[3 * size_t(decodedToSource[v]) + size_t(axis)]; }
  int64_t cornerWedge(uint32_t f, int k) { return wedgeToDecoded[cornerWedges[3 * size_t(f) + size_t(k)]]; }
  void wedgeCreated(uint32_t f, int k, uint32_t v, uint32_t w) {
    const uint32_t source = f == UINT32_MAX ? isolatedWedge[decodedToSource[v]] : cornerWedges[3 * size_t(f) + size_t(k)];
    wedgeToDecoded[source] = w;
    decodedWedgeToSource.push_back(source);
  }
  int32_t wedgeValue(uint32_t w, int c) { return wedgeValues[size_t(decodedWedgeToSource[w]) * size_t(stride) + size_t(c)]; }
  const std::vector<uint8_t>& shifts;  // per source vertex; empty in uniform mode
  int shift(uint32_t v) { return shifts.empty() ? 0 : shifts[decodedToSource[v]]; }
  bool raw = false;
  bool rawPositions() const { return raw; }
  const std::vector<int64_t>* parentEdges = nullptr;  // per base triangle (breadthFirstBase)
  int64_t parentEdge(uint32_t f) const { return (*parentEdges)[f]; }
};

struct LevelOracle {
  using Split = codec::NoOracle::Split;
  const std::unordered_map<uint64_t, uint32_t>& byEdge;
  const std::vector<RemovedVertex>& removed;
  const std::vector<uint32_t>& decodedToSource;
  const std::vector<int32_t>& grid;
  const codec::RangeEncoder& coder;
  const std::vector<int32_t>& wedgeValues;  // source wedges
  int stride;
  double connectivityBits = 0;
  std::vector<uint32_t> order;       // removed[] index of each split, in decoder order
  std::vector<uint8_t> firstIsX;     // per split: the decoder's first side is side X

  Split splitAt(const codec::MeshState& mesh, uint32_t h) {
    const uint32_t a = decodedToSource[mesh.from(h)], b = decodedToSource[mesh.to(h)];
    auto it = byEdge.find(edgeKey(a, b));
    if (it == byEdge.end()) return {};
    const RemovedVertex& r = removed[it->second];
    order.push_back(it->second);
    // Side X lies left of p2->p1; the decoder's first side lies left of a->b.
    const bool x = r.sideY == 0 || a == r.p2;
    firstIsX.push_back(x ? 1 : 0);
    if (r.sideY == 0) return {true, r.sideX, 0};
    return x ? Split{true, r.sideX, r.sideY} : Split{true, r.sideY, r.sideX};
  }
  uint32_t wedgeOf(uint32_t i, int side) const {
    const RemovedVertex& r = removed[order[i]];
    return (side == 0) == (firstIsX[i] != 0) ? r.wedgeX : r.wedgeY;
  }
  int32_t wedgeValue(uint32_t i, int side, int c, int32_t prediction) {
    return wedgeValues[size_t(wedgeOf(i, side)) * size_t(stride) + size_t(c)] - prediction;
  }
  // The level's predictor weights (vertex_predictor.h). The first coding of a
  // level estimates what the coefficients each choice leaves would cost
  // (estimatedBits per coordinate) and codes the best choice without the
  // curvature term; it also proposes the best one with it, when that looks at
  // least 5% cheaper. A second coding of the level may force it (encodeOnce).
  void predictor(const codec::MeshState& mesh, const codec::RefinementScratch& s, int& t, int& u) {
    connectivityBits = coder.cost();
    if (forcedT >= 0) {
      t = forcedT;
      u = forcedU;
      return;
    }
    PredictorCosts costs;
    for (uint32_t i = 0; i < s.splits.size(); ++i) {
      const codec::SplitRecord& r = s.splits[i];
      codec::SplitSides sides;
      codec::sidesOf(mesh, s, r, sides);
      codec::PredictionInputs inputs;
      codec::gatherPredictionInputs(mesh, r.firstHalfEdge, sides.P[0], r.sideCount[0], sides.P[1], r.sideCount[1], true, inputs);
      for (int k = 0; k < 3; ++k) costs.add(inputs, k, grid[3 * size_t(removed[order[i]].vertex) + size_t(k)]);
    }
    costs.best(plainT, curvedT, curvedU);
    curvatureProposed = costs.at(curvedT, curvedU) < 0.95 * costs.at(plainT, 0);
    t = plainT;
    u = 0;
  }
  const std::vector<uint8_t>& shifts;  // per source vertex; empty in uniform mode
  uint32_t maxGridValue;
  // The predictor: forced by a later coding of the level, or chosen and proposed by the first.
  int forcedT = -1, forcedU = 0;
  int plainT = 0, curvedT = 0, curvedU = 0;
  bool curvatureProposed = false;
  int shift(uint32_t i) { return shifts.empty() ? 0 : shifts[removed[order[i]].vertex]; }
  // A level of a lifted stream after (coarser than) a lifted pass: its details
  // and lifting weight come from the analysis (liftPass).
  const LiftedLevel* lifted = nullptr;
  int lifting() const { return lifted ? lifted->lambda : 0; }
  // A subdivision level's diagonals (subdivision_pass.h); null for a general level.
  const std::unordered_map<uint64_t, uint8_t>* diagonals = nullptr;
  bool subdivision() const { return diagonals != nullptr; }
  int diagonal(const codec::MeshState& mesh, uint32_t f, int k) const {
    const uint32_t from = decodedToSource[mesh.triangles[3 * size_t(f) + size_t((k + 2) % 3)]];
    const uint32_t to = decodedToSource[mesh.triangles[3 * size_t(f) + size_t(k)]];
    auto it = diagonals->find((uint64_t(from) << 32) | to);
    return it == diagonals->end() ? 0 : it->second;
  }
  // `prediction` has already dropped the vertex's shift bits (and means
  // nothing on a lifted level, whose details come from the analysis).
  int32_t coefficient(uint32_t i, int axis, int32_t prediction) {
    if (lifted) return lifted->details[3 * size_t(order[i]) + size_t(axis)];
    return (grid[3 * size_t(removed[order[i]].vertex) + size_t(axis)] >> shift(i)) - prediction;
  }
  // The plane correction weight (level_geometry.h): the one under which the
  // first coefficients' estimated bits are fewest, the first of equals.
  void addPlaneCandidates(const int64_t* firstByWeight) {
    for (int w = 0; w < codec::kPlaneWeights; ++w) planeBits[size_t(w)] += estimatedBits(std::abs(firstByWeight[w]));
  }
  int planeWeight() const {
    int best = 0;
    for (int w = 1; w < codec::kPlaneWeights; ++w)
      if (planeBits[size_t(w)] < planeBits[size_t(best)]) best = w;
    return best;
  }
  std::array<double, codec::kPlaneWeights> planeBits{};
};

// Whether the decoded triangles (decoder numbering) are the input's (source
// numbering), as oriented triangles: the analysis's passes must never lose
// or change one.
bool sameTriangles(const std::vector<uint32_t>& input, const std::vector<uint32_t>& decoded, const std::vector<uint32_t>& decodedToSource) {
  if (input.size() != decoded.size()) return false;
  // Sorted as (two corners, third corner) pairs: std::array's comparison
  // made these sorts 2.6% of cow's encode.
  auto normalizedList = [](const std::vector<uint32_t>& t, const std::vector<uint32_t>* map) {
    std::vector<std::pair<uint64_t, uint32_t>> out(t.size() / 3);
    for (size_t f = 0; f < out.size(); ++f) {
      OrientedTriangle v;
      for (int k = 0; k < 3; ++k) v[size_t(k)] = map ? (*map)[t[3 * f + size_t(k)]] : t[3 * f + size_t(k)];
      v = rotatedToSmallest(v);
      out[f] = {uint64_t(v[0]) << 32 | v[1], v[2]};
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  for (uint32_t v : decoded)
    if (v >= decodedToSource.size()) return false;
  return normalizedList(input, nullptr) == normalizedList(decoded, &decodedToSource);
}

// Orders the base triangles breadth-first over shared edges, so that the
// vertices a triangle refers to were introduced recently, and rotates each
// triangle reached over an edge so that it starts with that edge (reversed):
// the base mesh coder then codes only its third corner (base_mesh_coder.h).
// Returns the triangles, their corner wedges in `wedgesOut` (when
// `cornerWedges` is not empty), and per triangle the half-edge (in the
// returned numbering) of the earlier triangle it was reached from, or -1.
std::vector<uint32_t> breadthFirstBase(const std::vector<uint32_t>& triangles, const std::vector<uint32_t>& cornerWedges,
                                       std::vector<uint32_t>& wedgesOut, std::vector<int64_t>& parentEdge) {
  codec::MeshState m;
  m.triangles = triangles;
  codec::buildTwins(m);
  const uint32_t F = m.triangleCount();
  std::vector<uint8_t> seen(F, 0);
  std::vector<int64_t> reachedBy(F, -1);  // original half-edge of the parent
  std::vector<uint32_t> rotation(F, 0), order;
  order.reserve(F);
  for (uint32_t seed = 0; seed < F; ++seed) {
    if (seen[seed]) continue;
    seen[seed] = 1;
    size_t head = order.size();
    order.push_back(seed);
    while (head < order.size()) {
      const uint32_t f = order[head++];
      // The half-edges of f in its rotated corner order, so that the parent
      // edges' positions only grow.
      for (uint32_t j = 0; j < 3; ++j) {
        const uint32_t h = 3 * f + (j + rotation[f]) % 3;
        const int32_t t = m.twins[h];
        if (t < 0) continue;
        const uint32_t g = uint32_t(t) / 3;
        if (!seen[g]) {
          seen[g] = 1;
          reachedBy[g] = h;
          rotation[g] = uint32_t(t) % 3;
          order.push_back(g);
        }
      }
    }
  }
  std::vector<uint32_t> position(F, 0);
  for (uint32_t i = 0; i < F; ++i) position[order[i]] = i;
  std::vector<uint32_t> out;
  out.reserve(triangles.size());
  wedgesOut.clear();
  parentEdge.assign(F, -1);
  for (uint32_t i = 0; i < F; ++i) {
    const uint32_t f = order[i];
    for (uint32_t j = 0; j < 3; ++j) {
      const size_t corner = 3 * size_t(f) + (j + rotation[f]) % 3;
      out.push_back(triangles[corner]);
      if (!cornerWedges.empty()) wedgesOut.push_back(cornerWedges[corner]);
    }
    if (reachedBy[f] < 0) continue;
    const uint32_t p = uint32_t(reachedBy[f]) / 3, corner = uint32_t(reachedBy[f]) % 3;
    parentEdge[i] = 3 * int64_t(position[p]) + (corner + 3 - rotation[p]) % 3;
  }
  return out;
}

// One encoding. With `midpointsFirst`, a mesh found to be a 1:4 subdivision
// has the subdivision's vertices taken out first (subdivision_midpoints.h).
Result<EncodedStream> encodeOnce(const float* positions, uint32_t vertexCount, const uint32_t* indices, uint32_t triangleCount,
                                 const EncodeOptions& options, const std::vector<AttributeInput>& attributes, bool midpointsFirst) {
  if (options.quantBits < codec::kMinQuantBits || options.quantBits > codec::kMaxQuantBits)
    return Status(StatusCode::InvalidArgument, "quantization bits must be in 4..20, got " + std::to_string(options.quantBits));
  if (options.maxLevels < 1 || options.maxLevels > codec::kMaxLevels)
    return Status(StatusCode::InvalidArgument, "levels must be in 1..64");
  if (attributes.size() > codec::kMaxAttributes) return Status(StatusCode::InvalidArgument, "more than 32 attributes");
  if (vertexCount == 0) return Status(StatusCode::InvalidArgument, "the mesh has no vertices");
  if (options.lifting && options.adaptive) return Status(StatusCode::InvalidArgument, "lifting needs uniform precision (not --adaptive)");
  for (size_t i = 0; i < 3 * size_t(vertexCount); ++i)
    if (!std::isfinite(positions[i]))
      return Status(StatusCode::InvalidArgument, "vertex " + std::to_string(i / 3) + " has a coordinate that is not finite");
  for (uint32_t f = 0; f < triangleCount; ++f)
    for (int k = 0; k < 3; ++k)
      if (indices[3 * size_t(f) + size_t(k)] >= vertexCount)
        return Status(StatusCode::InvalidArgument, "triangle " + std::to_string(f) + " uses vertex " +
                                                       std::to_string(indices[3 * size_t(f) + size_t(k)]) + ", but only " +
                                                       std::to_string(vertexCount) + " vertices exist");

  EncodedStream out;
  const bool withWedges = !attributes.empty();

  // Geometry vertices, and with attributes the wedges: quantized attribute
  // tuples per welded position, deduplicated.
  std::vector<float> geometry;
  std::vector<uint32_t> sourceToGeometry(vertexCount), sourceToWedge;
  std::vector<int32_t> wedgeValues;
  std::vector<uint32_t> wedgeVertex, wedgeSource;
  int stride = 0;
  if (!withWedges) {
    geometry.assign(positions, positions + 3 * size_t(vertexCount));
    for (uint32_t v = 0; v < vertexCount; ++v) sourceToGeometry[v] = v;
  } else {
    for (AttributeInput a : attributes) {
      if (a.descriptor.components < 1 || a.descriptor.components > 4 || !a.values)
        return Status(StatusCode::InvalidArgument, "attribute " + a.descriptor.name + " is malformed");
      // An octahedral vector is read as x, y, z (and w): fewer components
      // (a NORMAL stored as VEC2) would read past the values.
      if (a.descriptor.kind == codec::AttributeKind::Octahedral && a.descriptor.components < 3)
        return Status(StatusCode::InvalidArgument, "attribute " + a.descriptor.name + " has " +
                                                       std::to_string(a.descriptor.components) + " components; a direction needs 3 or 4");
      stride += a.descriptor.codedComponents();
    }
    std::vector<int32_t> coded(size_t(vertexCount) * size_t(stride));
    int offset = 0;
    for (const AttributeInput& a : attributes) {
      codec::AttributeDescriptor d = a.descriptor;
      for (size_t i = 0; i < size_t(vertexCount) * d.components; ++i)
        if (!std::isfinite(a.values[i])) return Status(StatusCode::InvalidArgument, "attribute " + d.name + " has a value that is not finite");
      PWMESH_RETURN_IF_ERROR(quantizeAttribute(d, a.values, vertexCount, coded.data() + offset, stride));
      offset += d.codedComponents();
      out.attributes.push_back(d);
    }
    std::unordered_map<std::string, uint32_t> byPosition, byWedge;
    sourceToWedge.resize(vertexCount);
    for (uint32_t v = 0; v < vertexCount; ++v) {
      const std::string pkey(reinterpret_cast<const char*>(positions + 3 * size_t(v)), 3 * sizeof(float));
      auto [pit, newPosition] = byPosition.emplace(pkey, static_cast<uint32_t>(geometry.size() / 3));
      if (newPosition) geometry.insert(geometry.end(), positions + 3 * size_t(v), positions + 3 * size_t(v) + 3);
      sourceToGeometry[v] = pit->second;
      std::string wkey(reinterpret_cast<const char*>(&pit->second), sizeof(uint32_t));
      wkey.append(reinterpret_cast<const char*>(coded.data() + size_t(v) * size_t(stride)), size_t(stride) * sizeof(int32_t));
      auto [wit, newWedge] = byWedge.emplace(wkey, static_cast<uint32_t>(wedgeVertex.size()));
      if (newWedge) {
        wedgeVertex.push_back(pit->second);
        wedgeSource.push_back(v);
        wedgeValues.insert(wedgeValues.end(), coded.begin() + ptrdiff_t(size_t(v) * size_t(stride)),
                           coded.begin() + ptrdiff_t(size_t(v + 1) * size_t(stride)));
      }
      sourceToWedge[v] = wit->second;
    }
  }
  const uint32_t geometryCount = static_cast<uint32_t>(geometry.size() / 3);
  out.grid = computeQuantGrid(geometry.data(), geometryCount, options.quantBits);
  if (!isQuantizable(out.grid))
    return Status(StatusCode::InvalidArgument, "the positions span a range of " + std::to_string(out.grid.range) +
                                                   ", which a float grid cannot quantize");
  std::vector<int32_t> grid = quantizePositions(geometry.data(), geometryCount, out.grid);
  // Adaptive precision: every vertex is coded (and analysed) at the centre of its coarse cell.
  // With neighbours from each vertex's own level, that waits for the analysis,
  // which then runs on the exact positions.
  std::vector<uint8_t> shifts;
  auto applyShifts = [&] {
    for (size_t i = 0; i < grid.size(); ++i) {
      grid[i] = reconstructAtShift(grid[i], shifts[i / 3]);
      if (shifts[i / 3]) out.maxErrorGridUnits = std::max(out.maxErrorGridUnits, double(1 << (shifts[i / 3] - 1)));
    }
    out.maxError = out.maxErrorGridUnits * double(out.grid.delta());
  };
  const bool byLevel = options.adaptive && options.neighbours == EncodeOptions::Neighbours::OwnLevel;
  if (options.adaptive && !byLevel) {
    shifts = adaptivePrecisionShifts(grid, options.quantBits, options.threshold);
    applyShifts();
  }

  // Triangles that repeat a vertex carry no surface; they are dropped and counted.
  std::vector<uint32_t> triangles, cornerWedges;
  triangles.reserve(3 * size_t(triangleCount));
  for (uint32_t f = 0; f < triangleCount; ++f) {
    const uint32_t* t = indices + 3 * size_t(f);
    const uint32_t a = sourceToGeometry[t[0]], b = sourceToGeometry[t[1]], c = sourceToGeometry[t[2]];
    if (a == b || b == c || a == c) {
      ++out.droppedDegenerateTriangles;
      continue;
    }
    triangles.insert(triangles.end(), {a, b, c});
    if (withWedges) cornerWedges.insert(cornerWedges.end(), {sourceToWedge[t[0]], sourceToWedge[t[1]], sourceToWedge[t[2]]});
  }
  // Each isolated vertex keeps one wedge; wedges of used vertices that no corner uses are dropped.
  std::vector<uint32_t> isolatedWedge;
  if (withWedges) {
    std::vector<uint8_t> used(wedgeVertex.size(), 0), vertexUsed(geometryCount, 0);
    for (uint32_t w : cornerWedges) used[w] = 1;
    for (uint32_t v : triangles) vertexUsed[v] = 1;
    isolatedWedge.assign(geometryCount, UINT32_MAX);
    for (uint32_t w = 0; w < wedgeVertex.size(); ++w) {
      const uint32_t v = wedgeVertex[w];
      if (!vertexUsed[v] && isolatedWedge[v] == UINT32_MAX) isolatedWedge[v] = w;
      else if (!used[w]) ++out.droppedUnusedVertices;
    }
  }

  // Analysis, fine to coarse: first the passes that undo a 1:4 subdivision,
  // while they remove at least an eighth of what the first of them did.
  const std::vector<uint32_t> inputTriangles = triangles;  // for the check at the end
  SimplifierOptions simplifier;
  simplifier.wgc = options.wgc;
  if (options.adaptive) simplifier.coarsestErrorWeight = kCoarseErrorWeight;  // for the paper's Table 1.1 (mesh_simplifier.h)
  std::vector<CoarseEdge> midpoints;
  if (midpointsFirst) midpoints = findSubdivisionMidpoints(triangles, geometryCount);
  simplifier.midpoints = midpoints.empty() ? nullptr : &midpoints;
  HoleErrorBudget holeBudget(options.quantBits);  // for the general passes
  // A general pass that takes out too few vertices (HoleErrorBudget::tooThin,
  // or almost none) is tried again under a larger budget, until it is
  // unlimited: simplifyOnce does that itself.
  simplifier.budget = &holeBudget;
  simplifier.meshVertices = geometryCount;
  simplifier.minRemoved = kMinRemovedPerLevel;
  CarriedVertices carried(geometryCount);
  simplifier.carried = &carried;
  size_t firstMidpointPass = 0;
  std::vector<std::vector<RemovedVertex>> passes;
  // Lifting runs with the analysis, fine to coarse (lifting_analysis.h); if a
  // position would leave the decoder's bounds, the stream is coded without it.
  bool lifting = options.lifting;
  std::vector<int32_t> lifted = lifting ? grid : std::vector<int32_t>();
  std::vector<LiftedLevel> liftedLevels;
  uint32_t remaining = geometryCount;
  // Lifting's half of a pass that takes `removed` out of `triangles`, leaving `coarse`.
  auto analyseLifting = [&](const std::vector<uint32_t>& coarse, const std::vector<RemovedVertex>& removed, bool subdivision) -> Status {
    if (!lifting) return Status::ok();
    // The finest pass never lifts: moving the last coarse level's vertices
    // off the surface costs it more than it gains (horse: +11% RMS). A pass
    // finer than every lifted one is coded as without lifting.
    const bool anyLifted = std::any_of(liftedLevels.begin(), liftedLevels.end(), [](const LiftedLevel& l) { return l.lambda > 0; });
    LiftedLevel level;
    if (!passes.empty() || anyLifted) {
      const int lambda = passes.empty() ? 0 : codec::kDefaultLiftingWeight;
      if (!liftPass(lifted, triangles, coarse, removed, static_cast<int>(out.grid.maxValue()), lambda, level, subdivision))
        return Status(StatusCode::Internal, "lifting could not analyse a pass");
      if (level.lambda == 0 && !anyLifted) level = LiftedLevel();  // still exact: code it as without lifting
    }
    liftedLevels.push_back(std::move(level));
    return Status::ok();
  };
  // Per pass: a subdivision level's diagonals, when the pass is one (subdivision_pass.h).
  std::vector<std::unique_ptr<SubdivisionPass>> subdivisionPasses;
  // Keeps a pass: its coarse mesh is the one the next pass simplifies.
  auto keepPass = [&](std::vector<uint32_t>& coarse, std::vector<uint32_t>& coarseWedges, std::vector<RemovedVertex> removed,
                      std::unique_ptr<SubdivisionPass> subdivision) -> Status {
    PWMESH_RETURN_IF_ERROR(analyseLifting(coarse, removed, subdivision != nullptr));
    remaining -= static_cast<uint32_t>(removed.size());
    carried.handOver(grid, triangles, removed);
    triangles.swap(coarse);
    cornerWedges.swap(coarseWedges);
    passes.push_back(std::move(removed));
    subdivisionPasses.push_back(std::move(subdivision));
    return Status::ok();
  };
  bool trySubdivisionLevel = true;
  int misfitPasses = 0;
  while (passes.size() + 1 < options.maxLevels && (options.baseVertices == 0 || remaining > options.baseVertices)) {
    // A subdivision's vertices all at once, as one subdivision level, once the
    // misfits are out (subdivision_pass.h); when the misfits will not go,
    // general passes along the coarse edges instead.
    if (simplifier.midpoints && trySubdivisionLevel) {
      std::vector<uint32_t> coarse = triangles, coarseWedges = cornerWedges, misfits;
      auto pass = std::make_unique<SubdivisionPass>(undoSubdivision(coarse, coarseWedges, geometryCount, midpoints, misfits));
      if (pass->removed.size() >= kMinRemovedPerLevel) {
        out.subdivisionMidpoints += static_cast<uint32_t>(pass->removed.size());
        std::vector<RemovedVertex> removed = std::move(pass->removed);  // the level needs only the pass's diagonals after this
        PWMESH_RETURN_IF_ERROR(keepPass(coarse, coarseWedges, std::move(removed), std::move(pass)));
        simplifier.midpoints = nullptr;
        continue;
      }
      trySubdivisionLevel = false;
      if (!misfits.empty() && misfitPasses < kMaxMisfitPasses) {
        std::vector<CoarseEdge> misfitEdges(midpoints.size());
        for (uint32_t v : misfits) misfitEdges[v] = midpoints[v];
        SimplifierOptions misfitOptions = simplifier;
        misfitOptions.midpoints = &misfitEdges;
        std::vector<RemovedVertex> removed = simplifyOnce(grid, coarse, coarseWedges, misfitOptions);
        if (!removed.empty()) {
          ++misfitPasses;
          trySubdivisionLevel = true;
          out.subdivisionMidpoints += static_cast<uint32_t>(removed.size());
          PWMESH_RETURN_IF_ERROR(keepPass(coarse, coarseWedges, std::move(removed), nullptr));
          continue;
        }
      }
      if (misfitPasses > 0) simplifier.midpoints = nullptr;  // the subdivision is partly undone: on with the general analysis
    }
    std::vector<uint32_t> coarse = triangles, coarseWedges = cornerWedges;
    simplifier.liveVertices = remaining;
    std::vector<RemovedVertex> removed = simplifyOnce(grid, coarse, coarseWedges, simplifier);
    if (simplifier.midpoints) {
      if (firstMidpointPass == 0) firstMidpointPass = removed.size();
      if (removed.size() < std::max(kMinRemovedPerLevel, firstMidpointPass / 8)) {
        simplifier.midpoints = nullptr;  // the subdivision is undone: on with the general analysis
        continue;
      }
      out.subdivisionMidpoints += static_cast<uint32_t>(removed.size());
    }
    if (removed.size() < kMinRemovedPerLevel) break;
    PWMESH_RETURN_IF_ERROR(keepPass(coarse, coarseWedges, std::move(removed), nullptr));
  }

  // The level that introduces each vertex; 0: the base mesh.
  std::vector<uint32_t> levelOf(geometryCount, 0);
  for (size_t p = 0; p < passes.size(); ++p)
    for (const RemovedVertex& r : passes[p]) levelOf[r.vertex] = static_cast<uint32_t>(passes.size() - p);
  if (byLevel) {
    shifts = adaptivePrecisionShiftsByLevel(grid, options.quantBits, options.threshold, levelOf);
    applyShifts();
  }
  // Base mesh: decoder numbering by first use, then the isolated vertices.
  std::vector<int64_t> baseParentEdge;
  std::vector<uint32_t> baseWedges;
  std::vector<uint32_t> baseTriangles = breadthFirstBase(triangles, cornerWedges, baseWedges, baseParentEdge);  // cornerWedges is empty without attributes
  std::vector<int64_t> geometryToDecoded(geometryCount, -1);
  std::vector<uint32_t> decodedToGeometry;
  decodedToGeometry.reserve(geometryCount);
  for (uint32_t& v : baseTriangles) {
    if (geometryToDecoded[v] < 0) {
      geometryToDecoded[v] = int64_t(decodedToGeometry.size());
      decodedToGeometry.push_back(v);
    }
    v = static_cast<uint32_t>(geometryToDecoded[v]);
  }
  for (uint32_t v = 0; v < geometryCount; ++v)
    if (levelOf[v] == 0 && geometryToDecoded[v] < 0) decodedToGeometry.push_back(v);

  codec::StreamHeader header;
  header.grid = out.grid;
  if (options.adaptive) header.flags |= codec::kFlagAdaptive;
  lifting = lifting && std::any_of(liftedLevels.begin(), liftedLevels.end(), [](const LiftedLevel& l) { return l.lambda > 0; });
  if (lifting) header.flags |= codec::kFlagLifting;
  out.lifted = lifting;
  header.attributes = out.attributes;
  header.levels.resize(passes.size() + 1);
  header.levels[0].vertexCount = static_cast<uint32_t>(decodedToGeometry.size());
  header.levels[0].triangleCount = static_cast<uint32_t>(baseTriangles.size() / 3);
  const std::vector<int32_t> maxima = codec::attributeMaxima(header);
  std::vector<int64_t> wedgeToDecoded(wedgeVertex.size(), -1);
  std::vector<uint32_t> decodedWedgeToSource;
  if (withWedges) {
    std::vector<uint8_t> counted(wedgeVertex.size(), 0);
    uint32_t baseWedgeCount = 0;
    for (uint32_t w : baseWedges)
      if (!counted[w]) {
        counted[w] = 1;
        ++baseWedgeCount;
      }
    for (uint32_t v : decodedToGeometry)
      if (isolatedWedge.size() > v && isolatedWedge[v] != UINT32_MAX) ++baseWedgeCount;
    header.levels[0].wedgeCount = baseWedgeCount;
  } else {
    header.levels[0].wedgeCount = header.levels[0].vertexCount;
  }

  codec::MeshState mesh;
  std::vector<std::vector<uint8_t>> payloads;
  {
    // The base is coded both ways, predicted and as plain coordinates
    // (base_mesh_coder.h), and the shorter kept. The oracle's wedge maps are
    // rebuilt by each coding, and come out the same.
    const std::vector<int64_t> wedgeToDecodedBefore = wedgeToDecoded;
    const std::vector<uint32_t> decodedWedgeToSourceBefore = decodedWedgeToSource;
    auto codeBase = [&](bool raw, codec::RangeEncoder& coder, codec::MeshState& state) -> Status {
      wedgeToDecoded = wedgeToDecodedBefore;
      decodedWedgeToSource = decodedWedgeToSourceBefore;
      BaseOracle oracle{baseTriangles, baseWedges, lifting ? lifted : grid, decodedToGeometry, isolatedWedge, wedgeValues, stride,
                        wedgeToDecoded, decodedWedgeToSource, shifts};
      oracle.raw = raw;
      oracle.parentEdges = &baseParentEdge;
      codec::BaseMeshModels models;
      return codeBaseMesh(coder, oracle, models, state, header.levels[0], out.grid, maxima, options.adaptive, lifting, passes.empty());
    };
    codec::RangeEncoder predicted, plain;
    codec::MeshState plainMesh;
    PWMESH_RETURN_IF_ERROR(codeBase(false, predicted, mesh));
    PWMESH_RETURN_IF_ERROR(codeBase(true, plain, plainMesh));
    std::vector<uint8_t> payload = predicted.finish(), plainPayload = plain.finish();
    EncodedLevel level;
    level.geometryBits = predicted.cost();  // the base's split is not tracked; reported as geometry
    if (plainPayload.size() < payload.size()) {
      payload.swap(plainPayload);
      mesh = std::move(plainMesh);
      level.geometryBits = plain.cost();
    }
    level.vertices = mesh.vertexCount();
    level.triangles = mesh.triangleCount();
    payloads.push_back(std::move(payload));
    out.levels.push_back(level);
  }

  codec::RefinementModels models;
  codec::RefinementScratch scratch;
  for (size_t p = passes.size(); p-- > 0;) {
    const std::vector<RemovedVertex>& removed = passes[p];
    std::unordered_map<uint64_t, uint32_t> byEdge;
    byEdge.reserve(removed.size() * 2);
    for (uint32_t i = 0; i < removed.size(); ++i) byEdge[edgeKey(removed[i].p1, removed[i].p2)] = i;
    codec::LevelEntry& entry = header.levels[passes.size() - p];
    entry.vertexCount = mesh.vertexCount() + static_cast<uint32_t>(removed.size());
    uint32_t addedTriangles = 0, addedWedges = 0;
    for (const RemovedVertex& r : removed) {
      addedTriangles += r.sideY ? 2 : 1;
      addedWedges += withWedges && r.wedgeX != r.wedgeY ? 2 : 1;
    }
    entry.triangleCount = mesh.triangleCount() + addedTriangles;
    entry.wedgeCount = mesh.wedgeCount() + addedWedges;
    // Codes the level into `coder` and the given state, with the predictor
    // forced to (t, u), or with the estimate's choice when t < 0.
    auto codeLevel = [&](codec::RangeEncoder& coder, LevelOracle& oracle, int t, int u, codec::RefinementModels& m,
                         codec::RefinementScratch& sc, codec::MeshState& me) -> Status {
      oracle.forcedT = t;
      oracle.forcedU = u;
      Status st = codec::refineLevel(coder, oracle, m, sc, me, out.grid, entry, maxima, p == 0);
      if (!st) return Status(StatusCode::Internal, "encoder could not replay its own analysis: " + st.message());
      return Status::ok();
    };
    auto newOracle = [&](const codec::RangeEncoder& coder) {
      auto made = std::make_unique<LevelOracle>(
          LevelOracle{byEdge, removed, decodedToGeometry, grid, coder, wedgeValues, stride, 0, {}, {}, shifts, out.grid.maxValue()});
      if (lifting && liftedLevels[p].analysed) made->lifted = &liftedLevels[p];
      if (subdivisionPasses[p]) made->diagonals = &subdivisionPasses[p]->diagonals;
      return made;
    };
    // The estimate does not see the coefficients' sign hints, which the
    // curvature term weakens: a proposed curvature term is kept only if coding
    // the level with it really saves at least 2% of what the level codes after
    // its connectivity (geometry and attributes), for it slows the decoder.
    // The second coding starts from a copy of the state the first began with.
    codec::RefinementModels modelsBefore = models;
    codec::RefinementScratch scratchBefore = scratch;
    codec::MeshState meshBefore = mesh;
    auto coder = std::make_unique<codec::RangeEncoder>();
    std::unique_ptr<LevelOracle> oracle = newOracle(*coder);
    PWMESH_RETURN_IF_ERROR(codeLevel(*coder, *oracle, lifting && liftedLevels[p].analysed ? liftedLevels[p].weightT : -1,
                                     lifting && liftedLevels[p].analysed ? liftedLevels[p].weightU : 0, models, scratch, mesh));
    if (oracle->curvatureProposed) {
      auto curvedCoder = std::make_unique<codec::RangeEncoder>();
      std::unique_ptr<LevelOracle> curvedOracle = newOracle(*curvedCoder);
      PWMESH_RETURN_IF_ERROR(codeLevel(*curvedCoder, *curvedOracle, oracle->curvedT, oracle->curvedU, modelsBefore,
                                       scratchBefore, meshBefore));
      if (curvedCoder->cost() < coder->cost() - 0.02 * (coder->cost() - oracle->connectivityBits)) {
        std::swap(models, modelsBefore);
        std::swap(scratch, scratchBefore);
        std::swap(mesh, meshBefore);
        coder = std::move(curvedCoder);
        oracle = std::move(curvedOracle);
      }
    }
    if (oracle->order.size() != removed.size())
      return Status(StatusCode::Internal, "encoder lost vertices between analysis and coding");
    for (uint32_t i = 0; i < oracle->order.size(); ++i) {
      decodedToGeometry.push_back(removed[oracle->order[i]].vertex);
      if (withWedges) {
        decodedWedgeToSource.push_back(oracle->wedgeOf(i, 0));
        if (oracle->wedgeOf(i, 0) != oracle->wedgeOf(i, 1)) decodedWedgeToSource.push_back(oracle->wedgeOf(i, 1));
      }
    }
    EncodedLevel level;
    level.vertices = mesh.vertexCount();
    level.triangles = mesh.triangleCount();
    level.connectivityBits = oracle->connectivityBits;
    level.geometryBits = coder->cost() - oracle->connectivityBits;
    level.subdivision = subdivisionPasses[p] != nullptr;
    level.liftingWeight = oracle->lifting();
    payloads.push_back(coder->finish());
    out.levels.push_back(level);
  }

  if (!sameTriangles(inputTriangles, mesh.triangles, decodedToGeometry))
    return Status(StatusCode::Internal, "the stream does not decode to the input's triangles");
  // Lifting is exact only if the analysis predicted as the decoder does: the
  // last level must be the grid itself.
  if (lifting)
    for (size_t v = 0; v < decodedToGeometry.size(); ++v)
      for (int k = 0; k < 3; ++k)
        if (mesh.positions[3 * v + size_t(k)] != grid[3 * size_t(decodedToGeometry[v]) + size_t(k)])
          return Status(StatusCode::Internal, "lifting did not restore vertex " + std::to_string(v));
  if (options.adaptive)
    for (uint32_t v : decodedToGeometry) out.precisionShifts.push_back(shifts[v]);
  if (withWedges) {
    out.decodedToSource.reserve(decodedWedgeToSource.size());
    for (uint32_t w : decodedWedgeToSource) out.decodedToSource.push_back(wedgeSource[w]);
  } else {
    out.decodedToSource = decodedToGeometry;
  }
  for (size_t i = 1; i < payloads.size(); ++i) header.levels[i].byteLength = static_cast<uint32_t>(payloads[i].size());
  out.bytes = codec::writeStreamHeader(header, payloads[0].size());
  for (size_t i = 0; i < payloads.size(); ++i) {
    out.bytes.insert(out.bytes.end(), payloads[i].begin(), payloads[i].end());
    out.levels[i].bytes = header.levels[i].byteLength;
  }
  return out;
}

// Whether one subdivision level of `s` adds at least half of its vertices.
// Such a level codes them with about a bit per coarse edge, where the general
// analysis needs three or more passes with split and side bits (mannequin's
// stream is 43 to 46% smaller than the general analysis's; the subdivided test
// meshes check it too), so the general encoding, which would double the encode
// time, is not tried.
bool subdivisionDominates(const EncodedStream& s) {
  for (size_t i = 1; i < s.levels.size(); ++i)
    if (s.levels[i].subdivision && 2 * uint64_t(s.levels[i].vertices - s.levels[i - 1].vertices) >= s.levels.back().vertices)
      return true;
  return false;
}

}  // namespace

// A subdivided mesh is encoded both ways and the smaller stream kept (the
// general one on a tie), unless its subdivision level dominates: taking the
// subdivision's vertices out first saved bytes on every subdivided mesh
// measured, but nothing promises it will.
Result<EncodedStream> encodeMesh(const float* positions, uint32_t vertexCount, const uint32_t* indices, uint32_t triangleCount,
                                 const EncodeOptions& options, const std::vector<AttributeInput>& attributes) {
  Result<EncodedStream> first = encodeOnce(positions, vertexCount, indices, triangleCount, options, attributes, options.subdivisionAware);
  // A subdivision-aware analysis that could not code the mesh: the general one alone.
  if (!first && options.subdivisionAware && first.status().code() == StatusCode::Internal)
    return encodeOnce(positions, vertexCount, indices, triangleCount, options, attributes, false);
  if (!first || first->subdivisionMidpoints == 0 || subdivisionDominates(*first)) return first;
  Result<EncodedStream> general = encodeOnce(positions, vertexCount, indices, triangleCount, options, attributes, false);
  if (general && general->bytes.size() <= first->bytes.size()) return general;
  return first;
}

}  // namespace pwmesh
