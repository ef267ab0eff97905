// How a refinement reads a new vertex's precision shift (level_geometry.h,
// ringShiftContext; refinement_state.h, ringShiftModels; spec A.7.1 and
// A.7.6): every implementation must pick the same model and start it alike.
#include <gtest/gtest.h>

#include <vector>

#include "pwmesh/codec/refinement.h"

namespace pwmesh::codec {
namespace {

// A split whose sides have m0 and m1 triangles, over polygons P0 and P1 of the
// given vertices, each vertex with the given shift.
struct RingCase {
  MeshState mesh;
  SplitRecord split{};
  SplitSides sides{};
  std::vector<uint32_t> p0, p1;

  RingCase(const std::vector<uint8_t>& shifts, std::vector<uint32_t> side0, std::vector<uint32_t> side1)
      : p0(std::move(side0)), p1(std::move(side1)) {
    mesh.adaptive = true;
    mesh.precisionShift = shifts;
    split.sideCount[0] = static_cast<uint8_t>(p0.size() - 2);
    split.sideCount[1] = static_cast<uint8_t>(p1.empty() ? 0 : p1.size() - 2);
    sides.P[0] = p0.data();
    sides.P[1] = p1.data();
  }
  int context() const { return detail::ringShiftContext(mesh, sides, split); }
};

TEST(ShiftContext, FourTimesTheRingsMeanShiftRoundedHalfUp) {
  // Vertex 0 is b, 1 is a; both sides' polygons count them, as the spec says.
  // The apexes have shift 1, a and b 0: sum 2 over six entries, 4 x 1/3 -> 1.
  EXPECT_EQ(RingCase({0, 0, 1, 1}, {0, 2, 1}, {1, 3, 0}).context(), 1);
  // All 2: exactly 8.
  EXPECT_EQ(RingCase({2, 2, 2, 2}, {0, 2, 1}, {1, 3, 0}).context(), 8);
  // Sum 3 over 8 entries: 4 x 0.375 = 1.5, which rounds up to 2.
  EXPECT_EQ(RingCase({0, 0, 1, 1, 1, 0}, {0, 2, 4, 1}, {1, 3, 5, 0}).context(), 2);
}

TEST(ShiftContext, ABoundaryEdgeHasOneSide) {
  // m1 = 0: only P0 counts, a and b once each. Shifts 3, 3 and 0: 4 x 2 = 8.
  EXPECT_EQ(RingCase({3, 3, 0}, {0, 2, 1}, {}).context(), 8);
}

TEST(ShiftContext, CappedAtTheLastModel) {
  EXPECT_EQ(RingCase({16, 16, 16, 16}, {0, 2, 1}, {1, 3, 0}).context(), kRingShiftContexts - 1);
  EXPECT_EQ(RingCase({7, 7, 7, 7}, {0, 2, 1}, {1, 3, 0}).context(), 28);
}

TEST(ShiftContext, ModelsStartFromTheirContextsGuess) {
  const std::vector<FrequencyModel> models = ringShiftModels();
  ASSERT_EQ(models.size(), size_t(kRingShiftContexts));
  const int symbols = kMaxQuantBits - kMinAdaptiveBits + 1;
  for (int c = 0; c < kRingShiftContexts; ++c) {
    SCOPED_TRACE(c);
    const FrequencyModel& m = models[size_t(c)];
    ASSERT_EQ(m.size(), symbols);
    const int guess = (c + 2) / 4;
    uint32_t total = 0;
    for (int s = 0; s < symbols; ++s) {
      const uint32_t expected = s == guess ? 1 + 4 * 24 : (s == guess - 1 || s == guess + 1) ? 1 + 24 : 1;
      EXPECT_EQ(m.frequency(s), expected) << "symbol " << s;
      total += m.frequency(s);
    }
    EXPECT_EQ(m.total(), total);
  }
  // Context 0 guesses shift 0, which has no lower neighbour.
  EXPECT_EQ(models[0].total(), uint32_t(symbols) + 5 * 24);
  // Context 5 (mean 1.25) and 6 (mean 1.5) guess 1 and 2.
  EXPECT_EQ(models[5].frequency(1), 1u + 4 * 24);
  EXPECT_EQ(models[6].frequency(2), 1u + 4 * 24);
}

}  // namespace
}  // namespace pwmesh::codec
