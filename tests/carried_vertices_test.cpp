// The original vertices each live vertex of the analysis stands for
// (converter/src/carried_vertices.h), and how the simplifier's hole error
// weighs them (SimplifierOptions::carried).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <vector>

#include "carried_vertices.h"
#include "flat_grid.h"
#include "mesh_simplifier.h"

namespace pwmesh {
namespace {

// A flat n x n grid about 100 grid units apart, moved in the plane by up to
// 15 units so that no two removals weigh the same.
test::FlatGrid jitteredGrid(int n) {
  test::FlatGrid g;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      g.positions.insert(g.positions.end(), {100 * x + (x * 37 + y * 91) % 31 - 15, 100 * y + (x * 53 + y * 17) % 31 - 15, 0});
  g.triangles = test::gridTriangles(n);
  return g;
}

double squaredDistance(const std::vector<int32_t>& p, uint32_t a, uint32_t b) {
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = double(p[3 * a + uint32_t(k)]) - double(p[3 * b + uint32_t(k)]);
    sum += d * d;
  }
  return sum;
}

std::set<uint32_t> neighboursOf(const std::vector<uint32_t>& triangles, uint32_t v) {
  std::set<uint32_t> out;
  for (size_t t = 0; t < triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k)
      if (triangles[t + size_t(k)] == v) {
        out.insert(triangles[t + size_t((k + 1) % 3)]);
        out.insert(triangles[t + size_t((k + 2) % 3)]);
      }
  return out;
}

bool standsFor(const CarriedVertices& carried, uint32_t v, uint32_t u) {
  const CarriedList list = carried.of(v);
  return std::find(list.begin(), list.end(), u) != list.end();
}

TEST(CarriedVertices, ARemovedVertexGoesToTheNearestVertexOfItsRing) {
  test::FlatGrid g = jitteredGrid(9);
  const uint32_t count = uint32_t(g.positions.size() / 3);
  CarriedVertices carried(count);
  std::vector<uint32_t> fine = g.triangles, wedges;
  const std::vector<RemovedVertex> removed = simplifyOnce(g.positions, g.triangles, wedges, SimplifierOptions());
  ASSERT_GT(removed.size(), 10u);
  carried.handOver(g.positions, fine, removed);
  for (const RemovedVertex& r : removed) {
    SCOPED_TRACE(r.vertex);
    // Exactly one neighbour stands for it, and no other neighbour is nearer.
    double nearest = 1e300, ownerDistance = -1;
    int owners = 0;
    for (uint32_t w : neighboursOf(fine, r.vertex)) {
      nearest = std::min(nearest, squaredDistance(g.positions, r.vertex, w));
      if (standsFor(carried, w, r.vertex)) ++owners, ownerDistance = squaredDistance(g.positions, r.vertex, w);
    }
    EXPECT_EQ(owners, 1);
    EXPECT_EQ(ownerDistance, nearest);
    EXPECT_TRUE(carried.of(r.vertex).empty());
  }

  // A second pass hands on what the first pass's owners stood for: nothing is
  // lost while no vertex stands for more than kMaxCarried.
  fine = g.triangles;
  const std::vector<RemovedVertex> second = simplifyOnce(g.positions, g.triangles, wedges, SimplifierOptions());
  ASSERT_GT(second.size(), 5u);
  carried.handOver(g.positions, fine, second);
  size_t total = 0;
  bool capped = false;
  for (uint32_t v = 0; v < count; ++v) {
    total += carried.of(v).size();
    capped = capped || carried.of(v).size() == kMaxCarried;
  }
  if (!capped) {
    EXPECT_EQ(total, removed.size() + second.size());
  }
  EXPECT_LE(total, removed.size() + second.size());
  for (const RemovedVertex& r : second) EXPECT_TRUE(carried.of(r.vertex).empty());
}

TEST(CarriedVertices, AVertexKeepsTheNearestOfThoseItStandsFor) {
  // Vertex 0 at the origin, vertices 1..12 at distances 12, 11, ..., 1.
  std::vector<int32_t> positions = {0, 0, 0};
  for (int i = 1; i <= 12; ++i) positions.insert(positions.end(), {13 - i, 0, 0});
  CarriedVertices carried(13);
  for (uint32_t u = 1; u <= 12; ++u) carried.add(positions, 0, u);
  const CarriedList list = carried.of(0);
  std::vector<uint32_t> kept(list.begin(), list.end());
  std::sort(kept.begin(), kept.end());
  ASSERT_EQ(kept.size(), kMaxCarried);
  for (size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(kept[i], uint32_t(12 - kMaxCarried + 1 + i));  // the nearest ones
}

TEST(CarriedVertices, AVertexStandingForAPeakWaitsUnderTheLimit) {
  // Each interior vertex in turn is lifted by 4 units and stands for a vertex
  // just where it is (the tip of a peak an earlier pass took out): its own
  // hole error is about 4, under the limit of 5, but taking it out moves the
  // tip 4 units from the surface, which weighs 1.5 x 4 = 6.
  const int n = 11;
  int takenAlone = 0, takenCarrying = 0;
  for (int y = 1; y + 1 < n; ++y)
    for (int x = 1; x + 1 < n; ++x) {
      const uint32_t v = uint32_t(y * n + x);
      test::FlatGrid g = jitteredGrid(n);
      g.positions[3 * v + 2] = 4;
      const uint32_t tip = uint32_t(g.positions.size() / 3);  // in no triangle: never a candidate itself
      g.positions.insert(g.positions.end(), {g.positions[3 * v], g.positions[3 * v + 1], 4});
      CarriedVertices carried(tip + 1);
      carried.add(g.positions, v, tip);
      auto taken = [&](const CarriedVertices* with) {
        std::vector<uint32_t> triangles = g.triangles, wedges;
        SimplifierOptions options;
        options.maxHoleError = 5.0;
        options.carried = with;
        const std::vector<RemovedVertex> removed = simplifyOnce(g.positions, triangles, wedges, options);
        return std::any_of(removed.begin(), removed.end(), [v](const RemovedVertex& r) { return r.vertex == v; });
      };
      takenAlone += taken(nullptr) ? 1 : 0;
      takenCarrying += taken(&carried) ? 1 : 0;
    }
  EXPECT_GT(takenAlone, 5);  // alone, it goes wherever the greedy reaches it first
  EXPECT_EQ(takenCarrying, 0);
}

}  // namespace
}  // namespace pwmesh
