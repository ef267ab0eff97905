// The simplifier does not fold the surface: a removal whose re-triangulated
// hole has a triangle facing away from the removed vertex's star is not taken
// while another chord or a later pass can do better (converter/src/
// mesh_simplifier.cpp, holeError).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "mesh_simplifier.h"
#include "xorshift.h"

namespace pwmesh {
namespace {

// A flat n x n grid in the plane z = 0, 100 grid units apart, each vertex
// moved in the plane by up to `jitter` units: many rings are far from convex,
// so some zig-zag strips across them would turn over (the encoder before the
// check folded 5 to 17 triangles of each pass here).
struct FlatGrid {
  std::vector<int32_t> positions;
  std::vector<uint32_t> triangles;
};

FlatGrid jitteredGrid(int n, int jitter, uint64_t seed) {
  test::XorShift random{seed};
  FlatGrid g;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool edge = x == 0 || y == 0 || x == n - 1 || y == n - 1;
      const int dx = edge ? 0 : int(random.below(size_t(2 * jitter + 1))) - jitter;
      const int dy = edge ? 0 : int(random.below(size_t(2 * jitter + 1))) - jitter;
      g.positions.insert(g.positions.end(), {1000 + 100 * x + dx, 1000 + 100 * y + dy, 0});
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const uint32_t a = uint32_t(y * n + x), b = a + 1, c = a + uint32_t(n), d = c + 1;
      g.triangles.insert(g.triangles.end(), {a, b, d, a, d, c});  // counter-clockwise seen from +z
    }
  return g;
}

// Twice the signed area of triangle t seen from +z.
int64_t signedArea(const std::vector<int32_t>& p, const uint32_t* t) {
  const int64_t ax = p[3 * t[0]], ay = p[3 * t[0] + 1];
  return (int64_t(p[3 * t[1]]) - ax) * (int64_t(p[3 * t[2] + 1]) - ay) - (int64_t(p[3 * t[1] + 1]) - ay) * (int64_t(p[3 * t[2]]) - ax);
}

TEST(SimplifierFolds, CoarseLevelsOfAJitteredPlaneKeepFacingUp) {
  for (uint64_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE(seed);
    FlatGrid g = jitteredGrid(24, 30, seed);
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

}  // namespace
}  // namespace pwmesh
