// The lifting update step's arithmetic (loader/include/pwmesh/codec/lifting.h)
// and what it is for: coarse levels closer to the surface than without it.
#include <gtest/gtest.h>

#include "pwmesh/codec/lifting.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/encoder.h"
#include "pwmesh/surface_distance.h"
#include "test_meshes.h"

namespace pwmesh {
namespace {

TEST(Lifting, MoveRoundsHalvesUp) {
  EXPECT_EQ(codec::liftingMove(4, 0), 0);
  EXPECT_EQ(codec::liftingMove(4, 2), 1);    // 8/16 = 0.5 rounds up
  EXPECT_EQ(codec::liftingMove(4, -2), 0);   // -0.5 rounds up too
  EXPECT_EQ(codec::liftingMove(4, -3), -1);  // -0.75
  EXPECT_EQ(codec::liftingMove(4, 100), 25);
  EXPECT_EQ(codec::liftingMove(8, -7), -3);  // -3.5 -> -3
  EXPECT_EQ(codec::liftingMove(1, int64_t(1) << 40), int64_t(1) << 36);
}

TEST(Lifting, BoundsAreTheGridExceptBeforeTheLastLevel) {
  codec::QuantGrid grid;
  grid.bits = 10;
  const codec::PositionBounds plain = codec::positionBounds(grid.maxValue(), false, false);
  EXPECT_EQ(plain.low, 0);
  EXPECT_EQ(plain.high, 1023);
  const codec::PositionBounds last = codec::positionBounds(grid.maxValue(), true, true);
  EXPECT_EQ(last.low, 0);
  EXPECT_EQ(last.high, 1023);
  const codec::PositionBounds lifted = codec::positionBounds(grid.maxValue(), true, false);
  EXPECT_EQ(lifted.low, -1024);
  EXPECT_EQ(lifted.high, 2047);
}

// RMS distance of every level to the original sphere, as in pwmesh compare.
std::vector<double> levelErrors(const test::TestMesh& mesh, const EncodedStream& s) {
  std::vector<double> out;
  codec::StreamDecoder d;
  for (uint32_t level = 0; level < s.levels.size(); ++level) {
    const uint64_t offset = level == 0 ? 0 : d.levelOffset(level);
    const Status st = level == 0 ? d.decodeBase(s.bytes.data(), s.bytes.size())
                                 : d.decodeNext(s.bytes.data() + offset, s.bytes.size() - offset);
    if (!st) return {};
    const std::vector<float> positions = d.positionsAsFloat();
    TriangleMeshView a{mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount()};
    TriangleMeshView b{positions.data(), d.mesh().vertexCount(), d.mesh().triangles.data(), d.mesh().triangleCount()};
    SurfaceDistanceOptions o;
    o.areaSamples = 20000;
    Result<SurfaceDistance> e = surfaceDistance(a, b, o);
    if (!e) return {};
    out.push_back(e->rms);
  }
  return out;
}

// Lifting changes only which positions the coarse levels hold: the same levels
// (same counts), every one of them at least as close, the middle ones closer.
TEST(Lifting, CoarseLevelsOfASphereComeCloser) {
  const test::TestMesh sphere = test::makeSphere(48, 64);
  EncodeOptions plainOptions, liftedOptions;
  plainOptions.subdivisionAware = liftedOptions.subdivisionAware = false;
  liftedOptions.lifting = true;
  auto plain = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), plainOptions);
  auto lifted = encodeMesh(sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), liftedOptions);
  ASSERT_TRUE(plain.isOk() && lifted.isOk());
  ASSERT_TRUE(lifted->lifted);
  ASSERT_EQ(plain->levels.size(), lifted->levels.size());
  const std::vector<double> a = levelErrors(sphere, *plain), b = levelErrors(sphere, *lifted);
  ASSERT_EQ(a.size(), plain->levels.size());
  ASSERT_EQ(b.size(), a.size());
  double ratioSum = 0;
  int middle = 0;
  for (size_t k = 0; k + 1 < a.size(); ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    EXPECT_EQ(plain->levels[k].vertices, lifted->levels[k].vertices);
    EXPECT_LE(b[k], a[k] * 1.05) << "a lifted level is clearly farther from the surface";
    if (k >= 2 && k + 2 < a.size()) {
      ratioSum += b[k] / a[k];
      ++middle;
    }
  }
  ASSERT_GT(middle, 0);
  EXPECT_LT(ratioSum / middle, 0.95) << "lifting no longer brings the middle levels closer";
  EXPECT_DOUBLE_EQ(a.back(), b.back()) << "the last level is the same mesh";
}

}  // namespace
}  // namespace pwmesh
