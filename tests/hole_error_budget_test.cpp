// The general passes' hole-error budget (converter/src/hole_error_budget.h)
// and the simplifier's use of it (SimplifierOptions::maxHoleError).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "flat_grid.h"
#include "hole_error_budget.h"
#include "mesh_simplifier.h"

namespace pwmesh {
namespace {

TEST(HoleErrorBudget, StartsAtTwoGridUnits) {
  EXPECT_DOUBLE_EQ(HoleErrorBudget(12).limit(), HoleErrorBudget::kStart);
  EXPECT_DOUBLE_EQ(HoleErrorBudget(6).limit(), 2.0);
}

TEST(HoleErrorBudget, APassOfLessThan22PercentIsTooThinToKeep) {
  HoleErrorBudget budget(12);
  EXPECT_FALSE(budget.tooThin(22, 100, 100));
  EXPECT_TRUE(budget.tooThin(21, 100, 100));
  EXPECT_TRUE(budget.tooThin(0, 100, 100));
  EXPECT_TRUE(budget.tooThin(20, 100, 399));  // more than a quarter of the mesh left: not a coarse pass
  budget.grow();
  EXPECT_DOUBLE_EQ(budget.limit(), 4.0);
  while (!budget.unlimited()) budget.grow();
  EXPECT_FALSE(budget.tooThin(0, 100, 100));  // with no limit left to raise, any pass is kept
}

TEST(HoleErrorBudget, ACoarsePassUnderASmallLimitIsKeptFrom12Percent) {
  HoleErrorBudget budget(12);  // limits 2, 4, 8 are small
  for (int i = 0; i < 3; ++i, budget.grow()) {
    SCOPED_TRACE(budget.limit());
    EXPECT_FALSE(budget.tooThin(12, 100, 400));  // a quarter of the mesh left
    EXPECT_TRUE(budget.tooThin(11, 100, 400));
  }
  EXPECT_DOUBLE_EQ(budget.limit(), 16.0);  // past kThinPassLimit: full passes again
  EXPECT_TRUE(budget.tooThin(12, 100, 400));
  EXPECT_FALSE(budget.tooThin(22, 100, 400));
}

TEST(HoleErrorBudget, BecomesUnlimitedPastTheGrid) {
  HoleErrorBudget budget(6);  // 2, 4, 8, 16, 32, 64, 128; past 2^7: unlimited
  int growths = 0;
  for (; !budget.unlimited() && growths < 100; ++growths) budget.grow();
  EXPECT_EQ(growths, 7);
}

TEST(HoleErrorBudget, PrefersLowErrorsOnlyInTheCoarserPasses) {
  HoleErrorBudget budget(12);  // limit 2
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(budget.lowErrorLimit(61, 100), inf);  // a fine pass: the plain order
  EXPECT_DOUBLE_EQ(budget.lowErrorLimit(60, 100), HoleErrorBudget::kLowErrorShare * 2.0);
  budget.grow();
  EXPECT_DOUBLE_EQ(budget.lowErrorLimit(10, 100), HoleErrorBudget::kLowErrorShare * 4.0);
  while (!budget.unlimited()) budget.grow();
  EXPECT_EQ(budget.lowErrorLimit(10, 100), inf);  // nothing to prefer against
}

// A flat n x n grid, about 100 grid units apart, with vertex `raised` lifted
// by `bump`. The vertices are moved in the plane by up to 15 units, so that
// no removal is free of detail and the greedy order is not set by the bump.
test::FlatGrid flatGrid(int n, uint32_t raised, int32_t bump) {
  test::FlatGrid g;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      g.positions.insert(g.positions.end(), {100 * x + (x * 37 + y * 91) % 31 - 15, 100 * y + (x * 53 + y * 17) % 31 - 15, 0});
  g.positions[3 * size_t(raised) + 2] = bump;
  g.triangles = test::gridTriangles(n);
  return g;
}

std::vector<RemovedVertex> simplified(const test::FlatGrid& g, double maxHoleError,
                                      double lowErrorLimit = std::numeric_limits<double>::infinity()) {
  std::vector<uint32_t> triangles = g.triangles, wedges;
  SimplifierOptions options;
  options.maxHoleError = maxHoleError;
  options.lowErrorLimit = lowErrorLimit;
  return simplifyOnce(g.positions, triangles, wedges, options);
}

bool removes(const std::vector<RemovedVertex>& removed, uint32_t v) {
  return std::any_of(removed.begin(), removed.end(), [v](const RemovedVertex& r) { return r.vertex == v; });
}

TEST(HoleErrorBudget, AVertexOffThePlaneWaitsWhileTheFlatOnesGo) {
  // Each interior vertex in turn is lifted by 4 units: over spokes of 100
  // that is below the roughness cap's floor, so only the budget can hold it
  // back. Its hole error is 4 whichever way its ring is re-triangulated.
  const int n = 11;
  int takenWithoutLimit = 0;
  for (int y = 1; y + 1 < n; ++y)
    for (int x = 1; x + 1 < n; ++x) {
      const uint32_t v = uint32_t(y * n + x);
      SCOPED_TRACE(v);
      const test::FlatGrid grid = flatGrid(n, v, 4);
      const std::vector<RemovedVertex> limited = simplified(grid, 2.0);
      EXPECT_FALSE(removes(limited, v));
      EXPECT_GT(limited.size(), 20u);  // the flat vertices still go
      takenWithoutLimit += removes(simplified(grid, 1e9), v) ? 1 : 0;
    }
  // Without a limit the same pass takes the lifted vertex out wherever the
  // greedy order reaches it first (14 of the 81 positions).
  EXPECT_GT(takenWithoutLimit, 5);
}

TEST(HoleErrorBudget, ALowErrorLimitTakesTheFlatVerticesFirst) {
  // Every fifth vertex raised by 3 units: all are within the budget of 8, but
  // only the flat ones within the low-error limit of 2 (a vertex beside a
  // raised one may leave a hole error too).
  const int n = 21;
  test::FlatGrid grid = flatGrid(n, 0, 0);
  std::vector<bool> raised(size_t(n) * n, false);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if ((x + 2 * y) % 5 == 0) {
        raised[size_t(y * n + x)] = true;
        grid.positions[3 * size_t(y * n + x) + 2] = 3;
      }
  auto raisedTaken = [&](const std::vector<RemovedVertex>& removed) {
    return std::count_if(removed.begin(), removed.end(), [&](const RemovedVertex& r) { return raised[r.vertex]; });
  };
  const std::vector<RemovedVertex> plain = simplified(grid, 8.0), preferring = simplified(grid, 8.0, 2.0);
  EXPECT_LT(2 * raisedTaken(preferring), raisedTaken(plain)) << raisedTaken(preferring) << " raised vertices taken against " << raisedTaken(plain);
  EXPECT_GT(raisedTaken(plain), 10);
  EXPECT_GT(preferring.size(), 60u) << preferring.size() << " of " << n * n << " removed";  // the pass stays full
}

// The flat grid with every vertex up to 6 units off the plane: at the
// starting limit of 2 units almost nothing may go.
test::FlatGrid roughGrid(int n) {
  test::FlatGrid grid = flatGrid(n, 0, 0);
  for (size_t v = 0; v < size_t(n) * size_t(n); ++v) grid.positions[3 * v + 2] = int32_t((v * 7919) % 13) - 6;
  return grid;
}

// One pass over all of `grid` under `budget`, as the encoder runs it when the
// mesh has `meshVertices` vertices; `triangles` becomes the coarse mesh.
std::vector<RemovedVertex> budgetedPass(const test::FlatGrid& grid, HoleErrorBudget& budget, size_t meshVertices,
                                        std::vector<uint32_t>& triangles) {
  triangles = grid.triangles;
  std::vector<uint32_t> wedges;
  SimplifierOptions options;
  options.budget = &budget;
  options.liveVertices = grid.positions.size() / 3;
  options.meshVertices = meshVertices;
  options.minRemoved = 2;
  return simplifyOnce(grid.positions, triangles, wedges, options);
}

// On the rough grid the pass runs again under 4, 8, ... until it takes out
// 22% of the vertices. It is then the very pass that a fixed limit at the
// budget's final value gives.
TEST(HoleErrorBudget, AThinPassIsTriedAgainUnderTheNextLimit) {
  const int n = 21;
  const test::FlatGrid grid = roughGrid(n);
  ASSERT_LT(simplified(grid, HoleErrorBudget::kStart).size(), size_t(0.22 * n * n));  // else nothing to retry

  HoleErrorBudget budget(12);
  std::vector<uint32_t> triangles, wedges;
  const std::vector<RemovedVertex> retried = budgetedPass(grid, budget, size_t(n) * n, triangles);
  EXPECT_GT(budget.limit(), HoleErrorBudget::kStart);
  EXPECT_FALSE(budget.unlimited());
  EXPECT_GE(retried.size(), size_t(0.22 * n * n));

  // The same pass at a fixed limit: the retry left nothing of its failed tries behind.
  std::vector<uint32_t> fixedTriangles = grid.triangles;
  SimplifierOptions fixed;
  fixed.maxHoleError = budget.limit();
  fixed.lowErrorLimit = budget.lowErrorLimit(size_t(n) * n, size_t(n) * n);
  const std::vector<RemovedVertex> direct = simplifyOnce(grid.positions, fixedTriangles, wedges, fixed);
  ASSERT_EQ(retried.size(), direct.size());
  for (size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(retried[i].vertex, direct[i].vertex);
    EXPECT_EQ(retried[i].p1, direct[i].p1);
    EXPECT_EQ(retried[i].p2, direct[i].p2);
  }
  EXPECT_EQ(triangles, fixedTriangles);
}

// The same rough grid as what is left of a mesh four times its size: a coarse
// pass, kept once it takes out 12%, so the limit stops growing earlier.
TEST(HoleErrorBudget, ACoarsePassStopsRaisingTheLimitAt12Percent) {
  const int n = 21;
  const size_t live = size_t(n) * n;
  const test::FlatGrid grid = roughGrid(n);
  HoleErrorBudget full(12), coarse(12);
  std::vector<uint32_t> triangles;
  const size_t fullRemoved = budgetedPass(grid, full, live, triangles).size();
  const size_t coarseRemoved = budgetedPass(grid, coarse, 4 * live, triangles).size();
  EXPECT_GE(coarseRemoved, size_t(0.12 * double(live)));
  EXPECT_LT(coarseRemoved, fullRemoved);
  EXPECT_LT(coarse.limit(), full.limit());
  EXPECT_LE(coarse.limit(), HoleErrorBudget::kThinPassLimit);
}

}  // namespace
}  // namespace pwmesh
