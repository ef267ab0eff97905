// BD-rate and the compare report: Draco is the baseline here.
#include <gtest/gtest.h>

#include <cmath>

#include "pwmesh/bd_rate.h"
#include "pwmesh/draco_baseline.h"
#include "pwmesh/encoder.h"
#include "pwmesh/rate_distortion.h"
#include "test_meshes.h"

namespace pwmesh {
namespace {

std::vector<RatePoint> curve(double scale) {
  std::vector<RatePoint> c;
  for (int i = 0; i < 6; ++i) c.push_back({scale * (2.0 + 2.0 * i), std::pow(10.0, -2.0 - 0.4 * i)});
  return c;
}

TEST(BdRate, IdenticalCurvesGiveZero) {
  auto r = bdRatePercent(curve(1), curve(1));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 0.0, 1e-9);
}

TEST(BdRate, HalfTheRateGivesMinusFifty) {
  auto r = bdRatePercent(curve(1), curve(0.5));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, -50.0, 1e-6);
  auto back = bdRatePercent(curve(0.5), curve(1));
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(*back, 100.0, 1e-6);
}

TEST(BdRate, DisjointRangesGiveNothing) {
  std::vector<RatePoint> a = {{1, 1e-2}, {2, 1e-3}}, b = {{1, 1e-6}, {2, 1e-7}};
  EXPECT_FALSE(bdRatePercent(a, b).has_value());
}

TEST(BdRate, RateAtDistortionInterpolates) {
  std::vector<RatePoint> c = {{2, 1e-2}, {8, 1e-4}};
  auto r = rateAtDistortion(c, 1e-3);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 4.0, 1e-9);  // halfway in log-log
  EXPECT_FALSE(rateAtDistortion(c, 1e-5).has_value());
}

TEST(BdRate, DistortionAtRateInterpolatesAndCountsPointsBelow) {
  const std::vector<RatePoint> chain = {{2, 1e-2}, {8, 1e-4}};
  auto d = distortionAtRate(chain, 4);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 1e-3, 1e-12);  // halfway in log-log
  EXPECT_FALSE(distortionAtRate(chain, 1).has_value());
  EXPECT_FALSE(distortionAtRate(chain, 9).has_value());
  // 1 is outside the chain's rates; at 4 the chain has 1e-3, at 8 it has 1e-4.
  const CurveBelow c = pointsBelow(chain, {{1, 1e-9}, {4, 5e-4}, {8, 2e-4}});
  EXPECT_EQ(c.compared, 2);
  EXPECT_EQ(c.below, 1);
  // The curve ends at 2e-4; at 8 the chain has 1e-4, less than that.
  EXPECT_EQ(c.referenceBelowLast, 1);
  // Ending at 5e-5, under the whole chain: nowhere is the chain below it.
  EXPECT_EQ(pointsBelow(chain, {{4, 5e-4}, {8, 5e-5}}).referenceBelowLast, 0);
}

TEST(Compare, ReportAgainstDracoOnATorus) {
  test::TestMesh t = test::makeTorus(48, 24);
  BareMesh mesh{t.positions, t.indices};
  CompareOptions options;
  options.distanceSamples = 5000;
  options.speedRuns = 1;
  auto r = compareMesh(mesh, options);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  ASSERT_FALSE(r->ours.empty());
  // Lossless at Q: the last uniform level is the quantized original, so its
  // error is the quantization error alone, the same as Draco's at the same qp.
  // Both are sampled estimates over triangles listed in different orders, so
  // they agree to the sampling noise (1%), not exactly; that the points are
  // the same is checked exactly in draco_baseline_test.
  const RdPoint* dracoAtQ = nullptr;
  for (const RdPoint& p : r->dracoCl10)
    if (p.qp == 12) dracoAtQ = &p;
  ASSERT_NE(dracoAtQ, nullptr);
  EXPECT_NEAR(r->ours.back().rmsDiag, dracoAtQ->rmsDiag, 1e-2 * dracoAtQ->rmsDiag);
  // Errors fall level by level (coarse to fine) overall.
  EXPECT_GT(r->ours.front().rmsDiag, r->ours.back().rmsDiag);
  ASSERT_TRUE(r->bdRateVsDraco.has_value());
  EXPECT_TRUE(std::isfinite(*r->bdRateVsDraco));
  EXPECT_FALSE(r->lodChain.empty());
  EXPECT_GT(r->levelsBelowLodChain.compared, 0);
  EXPECT_LE(r->levelsBelowLodChain.below, r->levelsBelowLodChain.compared);
  EXPECT_GT(r->adaptiveLevelsBelowLodChain.compared, 0);  // adaptive is on by default
  EXPECT_LE(r->adaptiveLevelsBelowLodChain.below, r->adaptiveLevelsBelowLodChain.compared);
  EXPECT_GT(r->speed.oursDecodeMs, 0.0);
  const std::string svg = compareReportSvg(*r, "torus");
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(compareReportJson(*r, "torus").find("\"bdRateVsDraco\""), std::string::npos);
  EXPECT_NE(compareReportJson(*r, "torus").find("\"levelsBelowLodChain\""), std::string::npos);
  EXPECT_NE(compareReportJson(*r, "torus").find("\"chainBelowFinal\""), std::string::npos);
  EXPECT_NE(compareReportJson(*r, "torus").find("\"adaptiveLevelsBelowLodChain\""), std::string::npos);
  // The lifted curve: the same levels, the same last level (lossless), a finite BD-rate.
  ASSERT_EQ(r->oursLifted.size(), r->ours.size());
  for (size_t k = 0; k < r->ours.size(); ++k) EXPECT_EQ(r->oursLifted[k].vertices, r->ours[k].vertices);
  EXPECT_NEAR(r->oursLifted.back().rmsDiag, r->ours.back().rmsDiag, 1e-9);
  ASSERT_TRUE(r->bdRateLiftedVsDraco.has_value());
  EXPECT_TRUE(std::isfinite(*r->bdRateLiftedVsDraco));
  EXPECT_GT(r->liftedBpvIncrease, -0.5);
  EXPECT_NE(compareReportJson(*r, "torus").find("\"oursLifted\""), std::string::npos);
}

// The adaptive curve is the stream that encode makes with the same threshold
// and nearest-neighbour search, so --adaptive-neighbours level measures that search.
TEST(Compare, AdaptiveCurveUsesTheChosenNeighbourSearch) {
  test::TestMesh t = test::makeTorus(48, 24);
  BareMesh mesh{t.positions, t.indices};
  EncodeOptions adaptive;
  adaptive.adaptive = true;
  auto finalMesh = encodeMesh(t.positions.data(), mesh.vertexCount(), t.indices.data(), mesh.triangleCount(), adaptive);
  adaptive.neighbours = EncodeOptions::Neighbours::OwnLevel;
  auto ownLevel = encodeMesh(t.positions.data(), mesh.vertexCount(), t.indices.data(), mesh.triangleCount(), adaptive);
  ASSERT_TRUE(finalMesh.isOk() && ownLevel.isOk());
  ASSERT_NE(finalMesh->bytes.size(), ownLevel->bytes.size());  // else the test could not tell them apart

  CompareOptions options;
  options.distanceSamples = 2000;
  options.speedRuns = 1;
  options.lifting = false;
  options.lodChain = false;
  options.neighbours = EncodeOptions::Neighbours::OwnLevel;
  auto r = compareMesh(mesh, options);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  ASSERT_EQ(r->oursAdaptive.size(), ownLevel->levels.size());
  EXPECT_EQ(r->oursAdaptive.back().bytes, ownLevel->bytes.size());
}

}  // namespace
}  // namespace pwmesh
