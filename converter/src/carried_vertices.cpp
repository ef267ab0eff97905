#include "carried_vertices.h"

#include <algorithm>
#include <utility>

#include "vertex_fans.h"

namespace pwmesh {

namespace {

double squaredDistance(const std::vector<int32_t>& p, uint32_t a, uint32_t b) {
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = double(p[3 * size_t(a) + size_t(k)]) - double(p[3 * size_t(b) + size_t(k)]);
    sum += d * d;
  }
  return sum;
}

}  // namespace

void CarriedVertices::add(const std::vector<int32_t>& positions, uint32_t v, uint32_t u) {
  uint32_t* list = &slots_[size_t(v) * kMaxCarried];
  uint8_t& count = counts_[v];
  if (count < kMaxCarried) {
    list[count++] = u;
    return;
  }
  // Full: u replaces the furthest from v (the last of equals by index), if that is further than u.
  auto further = [&](uint32_t a, uint32_t b) {
    const double da = squaredDistance(positions, a, v), db = squaredDistance(positions, b, v);
    return da != db ? da < db : a < b;
  };
  uint32_t* furthest = std::max_element(list, list + count, further);
  if (further(u, *furthest)) *furthest = u;
}

void CarriedVertices::handOver(const std::vector<int32_t>& positions, const std::vector<uint32_t>& fineTriangles,
                               const std::vector<RemovedVertex>& removed) {
  const std::vector<uint32_t> noWedges;
  const VertexFans fans(fineTriangles, noWedges, static_cast<uint32_t>(counts_.size()));
  // A subdivision level removes neighbours together, so an owner must be a
  // ring vertex that stays (the split edge's ends always do).
  std::vector<uint8_t> goes(counts_.size(), 0);
  for (const RemovedVertex& r : removed) goes[r.vertex] = 1;
  std::vector<std::pair<uint32_t, uint32_t>> moves;  // (vertex, new owner)
  Ring ring;
  for (const RemovedVertex& r : removed) {
    const bool hasRing = fans.ringOf(r.vertex, ring);
    auto ownerOf = [&](uint32_t u) {
      uint32_t owner = r.p1;
      double nearest = squaredDistance(positions, u, r.p1);
      auto consider = [&](uint32_t w) {
        const double d = squaredDistance(positions, u, w);
        if (d < nearest) nearest = d, owner = w;
      };
      consider(r.p2);
      for (int t = 0; hasRing && t < ring.size; ++t)
        if (!goes[ring.v[t]]) consider(ring.v[t]);
      return owner;
    };
    moves.emplace_back(r.vertex, ownerOf(r.vertex));
    for (uint32_t u : of(r.vertex)) moves.emplace_back(u, ownerOf(u));
  }
  for (const RemovedVertex& r : removed) counts_[r.vertex] = 0;
  for (const auto& [u, owner] : moves) add(positions, owner, u);
}

}  // namespace pwmesh
