// The simplifier's roughness cap (converter/src/mesh_simplifier.h): which
// candidates a pass may take out, by the surface error their removal leaves.
#include <gtest/gtest.h>

#include <vector>

#include "mesh_simplifier.h"

namespace pwmesh {
namespace {

TEST(RoughnessCap, IsEightMediansWhenThatIsAboveTheFloor) {
  // Median 0.1 (the middle of five, whatever their order).
  EXPECT_DOUBLE_EQ(roughnessCap({0.3, 0.1, 0.02, 5.0, 0.09}), kRoughnessMedians * 0.1);
  // An even count takes the upper middle value.
  EXPECT_DOUBLE_EQ(roughnessCap({0.2, 0.01, 0.04, 0.3}), kRoughnessMedians * 0.2);
}

TEST(RoughnessCap, NeverFallsBelowTheFloor) {
  // A flat region: most removals leave no error, so the median is 0, and only
  // the candidates above the floor (a crease cut across, a corner) must wait.
  const std::vector<double> flat = {0, 0, 0, 0, 0.01, 0.2, 0.9};
  EXPECT_DOUBLE_EQ(roughnessCap(flat), kRoughnessFloor);
  EXPECT_DOUBLE_EQ(roughnessCap({}), kRoughnessFloor);
}

TEST(RoughnessCap, KeepsAtLeastHalfOfTheCandidates) {
  // The cap is never below the median, so a pass always has candidates left.
  const std::vector<double> values = {9, 0.1, 12, 0.1, 0.2, 5, 0.1, 10, 0.1};  // cap 1.6: five stay
  const double cap = roughnessCap(values);
  int kept = 0;
  for (double v : values) kept += v <= cap ? 1 : 0;
  EXPECT_EQ(kept, 5);
}

}  // namespace
}  // namespace pwmesh
