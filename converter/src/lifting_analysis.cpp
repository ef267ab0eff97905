#include "lifting_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "coefficient_cost.h"
#include "edge_key.h"
#include "pwmesh/codec/lifting.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/codec/vertex_predictor.h"
#include "pwmesh/point_triangle_distance.h"
#include "vertex_fans.h"

namespace pwmesh {
namespace {

// The sum over `points` (fine positions, each with the coarse vertices whose
// triangles lie next to it) of the squared distance to the nearest of those
// coarse triangles, with the coarse mesh at `coarse` positions. Local, so that
// a pass costs what it removes; the removed vertex's hole is among the
// triangles round its split edge's ends.
struct NearPoint {
  Vec3d point;
  uint32_t around[2];  // coarse vertices; the second may repeat the first
};
double squaredDistanceSum(const std::vector<int64_t>& coarse, const VertexFans& coarseFans, const std::vector<uint32_t>& coarseTriangles,
                          const std::vector<NearPoint>& points) {
  auto at = [&](uint32_t v) { return Vec3d{double(coarse[3 * size_t(v)]), double(coarse[3 * size_t(v) + 1]), double(coarse[3 * size_t(v) + 2])}; };
  double sum = 0;
  for (const NearPoint& p : points) {
    double best = std::numeric_limits<double>::infinity();
    for (uint32_t v : p.around)
      for (uint32_t j = coarseFans.first(v); j < coarseFans.first(v + 1); ++j) {
        const uint32_t* t = &coarseTriangles[3 * size_t(coarseFans.faces()[j])];
        best = std::min(best, closestPointOnTriangle(p.point, at(t[0]), at(t[1]), at(t[2])).squaredDistance);
      }
    if (best < std::numeric_limits<double>::infinity()) sum += best;
  }
  return sum;
}

}  // namespace

bool liftPass(std::vector<int32_t>& positions, const std::vector<uint32_t>& fineTriangles, const std::vector<uint32_t>& coarseTriangles,
              const std::vector<RemovedVertex>& removed, int maxValue, int lambda, LiftedLevel& out, bool subdivision) {
  const uint32_t vertexCount = static_cast<uint32_t>(positions.size() / 3);
  const std::vector<uint32_t> noWedges;
  const VertexFans fans(fineTriangles, noWedges, vertexCount);
  // What the decoder's gatherPredictionInputs sums: the split edge's ends and
  // c's whole ring (the two sides' polygons are that ring); in a subdivision
  // level, the ends and the apexes of the coarse triangles beside the edge.
  std::unordered_map<uint64_t, uint32_t> apexOf;  // directed coarse edge -> the apex of its triangle
  if (subdivision)
    for (size_t t = 0; t + 2 < coarseTriangles.size(); t += 3)
      for (int k = 0; k < 3; ++k)
        apexOf[(uint64_t(coarseTriangles[t + size_t(k)]) << 32) | coarseTriangles[t + size_t((k + 1) % 3)]] = coarseTriangles[t + size_t((k + 2) % 3)];
  std::vector<codec::PredictionInputs> inputs(removed.size());
  Ring ring;
  for (size_t i = 0; i < removed.size(); ++i) {
    const RemovedVertex& r = removed[i];
    if (subdivision) {
      ring.size = 0;
      ring.v[ring.size++] = r.p1;
      ring.v[ring.size++] = r.p2;
      for (uint64_t side : {(uint64_t(r.p2) << 32) | r.p1, (uint64_t(r.p1) << 32) | r.p2}) {
        auto it = apexOf.find(side);
        if (it != apexOf.end()) ring.v[ring.size++] = it->second;
      }
    } else if (!fans.ringOf(r.vertex, ring)) {
      return false;  // the pass removed it, so it has one
    }
    codec::PredictionInputs& in = inputs[i];
    for (int k = 0; k < 3; ++k) {
      in.ends[k] = int64_t(positions[3 * size_t(r.p1) + size_t(k)]) + positions[3 * size_t(r.p2) + size_t(k)];
      in.sum[k] = 0;
      for (int t = 0; t < ring.size; ++t) in.sum[k] += positions[3 * size_t(ring.v[t]) + size_t(k)];
    }
    in.ring = ring.size;
  }
  // The curvature term's inputs (vertex_predictor.h): the one-rings of each
  // split edge's ends in the coarse mesh, walked as the decoder walks them.
  {
    codec::MeshState coarse;
    coarse.positions = positions;
    coarse.triangles = coarseTriangles;
    codec::buildTwins(coarse);
    std::unordered_map<uint64_t, uint32_t> halfEdgeOf;  // split edge -> a half-edge of it
    for (const RemovedVertex& r : removed) halfEdgeOf.emplace(edgeKey(r.p1, r.p2), UINT32_MAX);
    for (uint32_t h = 0; h < coarse.triangles.size(); ++h) {
      auto it = halfEdgeOf.find(edgeKey(coarse.from(h), coarse.to(h)));
      if (it != halfEdgeOf.end() && it->second == UINT32_MAX) it->second = h;
    }
    for (size_t i = 0; i < removed.size(); ++i) {
      const uint32_t h = halfEdgeOf[edgeKey(removed[i].p1, removed[i].p2)];
      if (h == UINT32_MAX) return false;  // the pass made this edge, so it is there
      int64_t sa[3], sb[3], na = 0, nb = 0;
      if (!codec::oneRingSum(coarse, h, sa, na) || !codec::oneRingSum(coarse, codec::nextHalfEdge(h), sb, nb)) continue;
      codec::PredictionInputs& in = inputs[i];
      in.ringProduct = na * nb;
      for (int k = 0; k < 3; ++k) in.curve[k] = in.ringProduct * in.ends[k] - nb * sa[k] - na * sb[k];
    }
  }
  // The weights whose details look cheapest, as the level oracle estimates
  // them; the curvature term only when it looks clearly cheaper, since a
  // lifted level cannot be coded again to check (its details feed the coarser levels).
  PredictorCosts costs;
  for (size_t i = 0; i < removed.size(); ++i)
    for (int k = 0; k < 3; ++k) costs.add(inputs[i], k, positions[3 * size_t(removed[i].vertex) + size_t(k)]);
  out.analysed = true;
  out.weightU = 0;
  out.lambda = 0;
  int curvedT, curvedU;
  costs.best(out.weightT, curvedT, curvedU);
  // 5%, as the level oracle proposes it; checked on mannequin (a subdivision
  // surface, whose levels want the term): always taking it is 0.2% smaller
  // there but 3% larger on fandisk.
  if (costs.at(curvedT, curvedU) < 0.95 * costs.at(out.weightT, 0)) {
    out.weightT = curvedT;
    out.weightU = curvedU;
  }
  out.details.resize(3 * removed.size());
  for (size_t i = 0; i < removed.size(); ++i)
    for (int k = 0; k < 3; ++k)
      out.details[3 * i + size_t(k)] =
          positions[3 * size_t(removed[i].vertex) + size_t(k)] - codec::predictAxis(inputs[i], k, out.weightT, out.weightU, maxValue);
  if (lambda <= 0) return true;

  // The moves, summed apart so that `positions` stays as it is unless they help.
  std::vector<int64_t> lifted(positions.begin(), positions.end());
  std::vector<uint8_t> moved(vertexCount, 0);
  for (size_t i = 0; i < removed.size(); ++i)
    for (uint32_t v : {removed[i].p1, removed[i].p2}) {
      moved[v] = 1;
      for (int k = 0; k < 3; ++k) lifted[3 * size_t(v) + size_t(k)] += codec::liftingMove(lambda, out.details[3 * i + size_t(k)]);
    }
  const codec::PositionBounds bounds = codec::positionBounds(uint32_t(maxValue), true, false);  // a lifted level is never the last
  for (int64_t p : lifted)
    if (p < bounds.low || p > bounds.high) return true;
  // Does the coarse surface come closer to the fine vertices it stands for:
  // each removed vertex, and each moved one at its place before the move?
  const VertexFans coarseFans(coarseTriangles, noWedges, vertexCount);
  std::vector<NearPoint> points;
  points.reserve(removed.size() * 3);
  auto at = [&](uint32_t v) {
    return Vec3d{double(positions[3 * size_t(v)]), double(positions[3 * size_t(v) + 1]), double(positions[3 * size_t(v) + 2])};
  };
  for (const RemovedVertex& r : removed) points.push_back({at(r.vertex), {r.p1, r.p2}});
  for (uint32_t v = 0; v < vertexCount; ++v)
    if (moved[v]) points.push_back({at(v), {v, v}});
  const std::vector<int64_t> plain(positions.begin(), positions.end());
  if (squaredDistanceSum(lifted, coarseFans, coarseTriangles, points) >= squaredDistanceSum(plain, coarseFans, coarseTriangles, points))
    return true;
  out.lambda = lambda;
  for (size_t j = 0; j < lifted.size(); ++j) positions[j] = static_cast<int32_t>(lifted[j]);
  return true;
}

}  // namespace pwmesh
