// The simplifier's hole error (converter/src/mesh_simplifier.cpp, holeError):
// how far a removal's new triangles lie from the surface they replace, both
// ways, and infinite for a fold. A removal whose re-triangulated hole has a
// triangle facing away from the removed vertex's star is not taken while
// another chord or a later pass can do better. In the coarse passes the hole
// error counts kCoarseErrorWeight times in an option's score, and in the
// coarsest passes kCoarsestErrorWeight times.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "flat_grid.h"
#include "mesh_simplifier.h"
#include "xorshift.h"

namespace pwmesh {
namespace {

// A flat n x n grid in the plane z = 0, 100 grid units apart, each vertex
// moved in the plane by up to `jitter` units: many rings are far from convex,
// so some zig-zag strips across them would turn over (the encoder before the
// check folded 5 to 17 triangles of each pass here).
test::FlatGrid jitteredGrid(int n, int jitter, uint64_t seed, uint32_t raised = UINT32_MAX, int32_t bump = 0) {
  test::XorShift random{seed};
  test::FlatGrid g;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool edge = x == 0 || y == 0 || x == n - 1 || y == n - 1;
      const int dx = edge ? 0 : int(random.below(size_t(2 * jitter + 1))) - jitter;
      const int dy = edge ? 0 : int(random.below(size_t(2 * jitter + 1))) - jitter;
      g.positions.insert(g.positions.end(), {1000 + 100 * x + dx, 1000 + 100 * y + dy, uint32_t(y * n + x) == raised ? bump : 0});
    }
  g.triangles = test::gridTriangles(n);
  return g;
}

// Twice the signed area of triangle t seen from +z.
int64_t signedArea(const std::vector<int32_t>& p, const uint32_t* t) {
  const int64_t ax = p[3 * t[0]], ay = p[3 * t[0] + 1];
  return (int64_t(p[3 * t[1]]) - ax) * (int64_t(p[3 * t[2] + 1]) - ay) - (int64_t(p[3 * t[1] + 1]) - ay) * (int64_t(p[3 * t[2]]) - ax);
}

TEST(HoleError, CoarseLevelsOfAJitteredPlaneKeepFacingUp) {
  for (uint64_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE(seed);
    test::FlatGrid g = jitteredGrid(24, 30, seed);
    for (const uint32_t* t = g.triangles.data(); t < g.triangles.data() + g.triangles.size(); t += 3)
      ASSERT_GT(signedArea(g.positions, t), 0);  // the input has no fold
    std::vector<uint32_t> wedges;
    size_t removed = 0;
    for (int pass = 0; pass < 6; ++pass) {
      removed += simplifyOnce(g.positions, g.triangles, wedges, SimplifierOptions()).size();
      int folded = 0;
      for (const uint32_t* t = g.triangles.data(); t < g.triangles.data() + g.triangles.size(); t += 3)
        folded += signedArea(g.positions, t) <= 0 ? 1 : 0;
      EXPECT_EQ(folded, 0) << "after pass " << pass;
    }
    EXPECT_GT(removed, 300u);  // the passes still simplify: 576 vertices, 484 of them inside
  }
}

// A vertex next to a raised one: the best chord can leave it on a flat new
// triangle (no distance from it), while the new triangles that reach up to the
// raised vertex run far from the old ones. Under a small budget it waits.
TEST(HoleError, CountsHowFarTheNewTrianglesLeaveTheOldOnes) {
  const int n = 12;
  int ringRemoved = 0, flatRemoved = 0;
  for (int y = 2; y + 2 < n; y += 3)
    for (int x = 2; x + 2 < n; x += 3) {
      const uint32_t raised = uint32_t(y * n + x);
      SCOPED_TRACE(raised);
      const test::FlatGrid grid = jitteredGrid(n, 10, raised + 1, raised, 40);
      std::vector<uint32_t> triangles = grid.triangles, wedges;
      SimplifierOptions options;
      options.maxHoleError = 2.0;
      const std::vector<RemovedVertex> removed = simplifyOnce(grid.positions, triangles, wedges, options);
      std::vector<uint8_t> besideRaised(size_t(n) * size_t(n), 0);
      for (size_t t = 0; t < grid.triangles.size(); t += 3)
        for (int k = 0; k < 3; ++k)
          if (grid.triangles[t + size_t(k)] == raised)
            for (int j = 0; j < 3; ++j) besideRaised[grid.triangles[t + size_t(j)]] = grid.triangles[t + size_t(j)] != raised;
      for (const RemovedVertex& r : removed) (besideRaised[r.vertex] ? ringRemoved : flatRemoved) += 1;
    }
  EXPECT_EQ(ringRemoved, 0);
  EXPECT_GT(flatRemoved, 100);  // the flat vertices still go
}

TEST(HoleError, WeighsMoreOnceNoMoreThan60PercentOfTheVerticesRemain) {
  EXPECT_EQ(coarseErrorWeight(1000, 1000), 1.0);
  EXPECT_EQ(coarseErrorWeight(601, 1000), 1.0);
  EXPECT_EQ(coarseErrorWeight(600, 1000), kCoarseErrorWeight);
  EXPECT_EQ(coarseErrorWeight(301, 1000), kCoarseErrorWeight);
  EXPECT_EQ(coarseErrorWeight(10, 0), 1.0);  // no mesh size given: as before
  EXPECT_GT(kCoarseErrorWeight, 1.0);
}

TEST(HoleError, WeighsMostOnceNoMoreThan30PercentOfTheVerticesRemain) {
  EXPECT_EQ(coarseErrorWeight(300, 1000), kCoarsestErrorWeight);
  EXPECT_EQ(coarseErrorWeight(10, 1000), kCoarsestErrorWeight);
  EXPECT_GT(kCoarsestErrorWeight, kCoarseErrorWeight);
  // An adaptive stream asks for the coarse weight there too.
  EXPECT_EQ(coarseErrorWeight(10, 1000, kCoarseErrorWeight), kCoarseErrorWeight);
}

// A bumpy grid: the same pass, told that it runs over 60% or over all of the
// mesh's vertices. Each vertex both take out leaves no more hole error in the
// first, where the error outweighs the chord's midpoint distance (were it
// more, the fine pass's chord would have scored better in the coarse pass
// too), and some leave less.
TEST(HoleError, ACoarsePassPrefersChordsNearerTheSurface) {
  for (uint64_t seed : {11u, 12u, 13u}) {
    SCOPED_TRACE(seed);
    test::XorShift random{seed};
    test::FlatGrid g = jitteredGrid(20, 20, seed);
    const size_t vertices = g.positions.size() / 3;
    for (size_t v = 0; v < vertices; ++v) g.positions[3 * v + 2] = int32_t(random.below(81)) - 40;
    auto pass = [&](size_t live) {
      std::vector<uint32_t> triangles = g.triangles, wedges;
      SimplifierOptions options;
      options.meshVertices = vertices;
      options.liveVertices = live;
      std::vector<double> error(vertices, -1);
      for (const RemovedVertex& r : simplifyOnce(g.positions, triangles, wedges, options)) error[r.vertex] = r.holeError;
      return error;
    };
    const std::vector<double> coarse = pass(vertices * 6 / 10), fine = pass(vertices);
    int both = 0, lower = 0;
    for (size_t v = 0; v < vertices; ++v) {
      if (coarse[v] < 0 || fine[v] < 0) continue;
      ++both;
      EXPECT_LE(coarse[v], fine[v] + 1e-9) << "vertex " << v;
      lower += coarse[v] < fine[v] - 1e-9 ? 1 : 0;
    }
    EXPECT_GT(both, 40);
    EXPECT_GT(lower, 0);
  }
}

}  // namespace
}  // namespace pwmesh
