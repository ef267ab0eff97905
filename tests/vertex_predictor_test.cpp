// The refinement predictor (vertex_predictor.h): its plain form must be the
// midpoint-centroid blend, its one-ring walk must find every neighbour or
// give up, and its curvature term must pull a prediction towards a curved
// surface, not away from it.
#include <gtest/gtest.h>

#include <cmath>

#include "pwmesh/codec/format.h"
#include "pwmesh/codec/vertex_predictor.h"
#include "test_meshes.h"
#include "xorshift.h"

namespace pwmesh::codec {
namespace {

// A mesh on a grid of `bits` bits, with twins, from a test mesh scaled into the unit cube.
MeshState gridMesh(const test::TestMesh& t, int bits) {
  MeshState m;
  const double scale = double((1u << bits) - 1) / 2.0;
  for (float c : t.positions) m.positions.push_back(static_cast<int32_t>(std::lround((double(c) + 1.0) * scale)));
  m.triangles = t.indices;
  buildTwins(m);
  return m;
}

TEST(VertexPredictor, WithoutCurvatureItIsTheMidpointCentroidBlendRoundedHalfUp) {
  test::XorShift rng{0x9E3779B97F4A7C15ull};
  for (int trial = 0; trial < 20000; ++trial) {
    PredictionInputs in;
    in.ring = 2 + static_cast<int64_t>(rng.below(2 * kMaxSideVertices + 1));
    for (int k = 0; k < 3; ++k) {
      const int64_t a = static_cast<int64_t>(rng.below(1u << 20)), b = static_cast<int64_t>(rng.below(1u << 20));
      in.ends[k] = a + b;
      in.sum[k] = in.ends[k];
      for (int64_t j = 2; j < in.ring; ++j) in.sum[k] += static_cast<int64_t>(rng.below(1u << 20));
    }
    const int t = static_cast<int>(rng.below(kPredictorWeights));
    for (int k = 0; k < 3; ++k) {
      // midpoint + t/8 (centroid - midpoint) = ((8 - t) ends ring + 2 t sum) / (16 ring)
      const int64_t expected = ((8 - t) * in.ends[k] * in.ring + 2 * t * in.sum[k] + 8 * in.ring) / (16 * in.ring);
      ASSERT_EQ(predictAxis(in, k, t, 0, (1 << 20) - 1), expected) << "trial " << trial << " axis " << k;
    }
  }
}

TEST(VertexPredictor, OneRingWalkFindsEveryNeighbourOrGivesUpAtABoundary) {
  const MeshState sphere = gridMesh(test::makeSphere(8, 12), 12);
  // Vertex 0 is the north pole: its 12 neighbours are the first latitude ring.
  uint32_t h = 0;
  while (sphere.from(h) != 0) ++h;
  int64_t sum[3], count = 0;
  ASSERT_TRUE(oneRingSum(sphere, h, sum, count));
  EXPECT_EQ(count, 12);
  int64_t expected[3] = {0, 0, 0};
  for (uint32_t v = 1; v <= 12; ++v)
    for (int k = 0; k < 3; ++k) expected[k] += sphere.positions[3 * v + k];
  for (int k = 0; k < 3; ++k) EXPECT_EQ(sum[k], expected[k]);

  const MeshState grid = gridMesh(test::makeGrid(4), 12);
  // Vertex 0 is a corner of the open grid.
  uint32_t corner = 0;
  while (grid.from(corner) != 0) ++corner;
  EXPECT_FALSE(oneRingSum(grid, corner, sum, count));
}

TEST(VertexPredictor, CurvatureTermMovesMidpointsOfASphereOutwards) {
  const MeshState sphere = gridMesh(test::makeSphere(24, 32), 16);
  const double centre = double((1u << 16) - 1) / 2.0, radius = centre;
  auto offSphere = [&](const int32_t p[3]) {
    const double dx = p[0] - centre, dy = p[1] - centre, dz = p[2] - centre;
    return std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - radius);
  };
  double plainError = 0, curvedError = 0;
  int edges = 0;
  for (uint32_t h = 0; h < sphere.triangles.size(); ++h) {
    const int32_t twin = sphere.twins[h];
    if (twin < 0 || static_cast<uint32_t>(twin) < h) continue;
    // The ring of a vertex on this edge: the edge's ends and the two apexes.
    const uint32_t P0[3] = {sphere.to(h), sphere.from(prevHalfEdge(h)), sphere.from(h)};
    const uint32_t P1[3] = {sphere.from(h), sphere.from(prevHalfEdge(static_cast<uint32_t>(twin))), sphere.to(h)};
    PredictionInputs plain, curved;
    gatherPredictionInputs(sphere, h, P0, 1, P1, 1, false, plain);
    gatherPredictionInputs(sphere, h, P0, 1, P1, 1, true, curved);
    ASSERT_NE(curved.ringProduct, 1) << "a closed sphere's one-rings always close";
    int32_t p[3], q[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = predictAxis(plain, k, 0, 0, (1 << 16) - 1);
      q[k] = predictAxis(curved, k, 0, 4, (1 << 16) - 1);
    }
    plainError += offSphere(p);
    curvedError += offSphere(q);
    ++edges;
  }
  ASSERT_GT(edges, 1000);
  // The midpoint of a chord lies inside the sphere by about r θ²/8; the mean
  // umbrella Laplacian of its ends points outwards, about r θ²/2 long, so a
  // quarter of it (u = 4) brings the prediction near the surface (measured:
  // 101 grid units off on average without it, 37 with it).
  EXPECT_LT(curvedError, 0.5 * plainError) << "plain " << plainError / edges << ", curved " << curvedError / edges;
}

}  // namespace
}  // namespace pwmesh::codec
