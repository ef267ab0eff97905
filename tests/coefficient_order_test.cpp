// The order in which a new vertex's coefficients are coded and the sign
// contexts they use (refinement.h, spec A.7.6): the decoder and every other
// implementation must agree on them exactly.
#include <gtest/gtest.h>

#include <array>

#include "pwmesh/codec/refinement.h"

namespace pwmesh::codec {
namespace {

std::array<int, 3> orderOf(int64_t x, int64_t y, int64_t z) {
  const int64_t normal[3] = {x, y, z};
  __int128 sq[3];
  int order[3];
  detail::axesByNormal(normal, sq, order);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(sq[k] == static_cast<__int128>(normal[k]) * normal[k]);
  return {order[0], order[1], order[2]};
}

TEST(CoefficientOrder, AxesFollowTheNormalsSquaredComponents) {
  EXPECT_EQ(orderOf(1, -5, 3), (std::array<int, 3>{1, 2, 0}));
  EXPECT_EQ(orderOf(0, 0, -7), (std::array<int, 3>{2, 0, 1}));
  EXPECT_EQ(orderOf(int64_t(1) << 40, -(int64_t(1) << 41), 3), (std::array<int, 3>{1, 0, 2}));
}

TEST(CoefficientOrder, EqualSharesKeepTheAxisOrder) {
  EXPECT_EQ(orderOf(2, -2, 2), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(orderOf(0, 3, -3), (std::array<int, 3>{1, 2, 0}));
  EXPECT_EQ(orderOf(4, 1, -4), (std::array<int, 3>{0, 2, 1}));
  EXPECT_EQ(orderOf(0, 0, 0), (std::array<int, 3>{0, 1, 2}));
}

TEST(CoefficientOrder, FirstAxisHintsFromTheNormal) {
  const int64_t normal[3] = {-9, 2, 1};
  const int order[3] = {0, 1, 2};
  const int32_t d[3] = {0, 0, 0};
  EXPECT_EQ(detail::coefficientSignContext(normal, order, d, 0, 2), 0);  // the normal points down x
  const int64_t up[3] = {9, 2, 1};
  EXPECT_EQ(detail::coefficientSignContext(up, order, d, 0, 2), 2);
  EXPECT_EQ(detail::coefficientSignContext(up, order, d, 0, 0), kNoSignHint);  // no share, no hint
  // While the first coefficient is 0 the later axes fall back to the normal's hint.
  EXPECT_EQ(detail::coefficientSignContext(up, order, d, 1, 1), 2);
  EXPECT_EQ(detail::coefficientSignContext(up, order, d, 2, 0), kNoSignHint);
}

TEST(CoefficientOrder, LaterSignsArePredictedFromTheFirst) {
  const int64_t normal[3] = {9, -2, 1};  // coded x, y, z
  const int order[3] = {0, 1, 2};
  // The first detail is positive along a positive normal component: it points
  // the normal's way, so y is expected negative and z positive.
  int32_t d[3] = {5, 0, 0};
  EXPECT_EQ(detail::coefficientSignContext(normal, order, d, 1, 0), 3 + 0);  // group 0, predicted negative
  EXPECT_EQ(detail::coefficientSignContext(normal, order, d, 1, 1), 3 + 2);  // group 1
  // The second came out as predicted (negative), then not.
  d[1] = -1;
  EXPECT_EQ(detail::coefficientSignContext(normal, order, d, 2, 0), 3 + 2 * 2 + 1);
  d[1] = 1;
  EXPECT_EQ(detail::coefficientSignContext(normal, order, d, 2, 0), 3 + 2 * 4 + 1);
  // A first detail against the normal flips every prediction.
  d[0] = -5;
  d[1] = 0;
  EXPECT_EQ(detail::coefficientSignContext(normal, order, d, 1, 0), 3 + 1);
  EXPECT_EQ(detail::coefficientSignContext(normal, order, d, 2, 0), 3 + 0);
}

TEST(CoefficientOrder, EverySignContextHasAModel) {
  bool seen[kSignContexts] = {};
  for (int64_t x : {-3, 0, 2})
    for (int64_t y : {-1, 0, 4})
      for (int64_t z : {-5, 0, 1}) {
        const int64_t normal[3] = {x, y, z};
        __int128 sq[3];
        int order[3];
        detail::axesByNormal(normal, sq, order);
        for (int32_t d0 : {-2, 0, 3})
          for (int32_t d1 : {-1, 0, 1})
            for (int rank = 0; rank < 3; ++rank)
              for (int share = 0; share < 3; ++share) {
                int32_t d[3] = {0, 0, 0};
                d[order[0]] = d0;
                d[order[1]] = d1;
                const int c = detail::coefficientSignContext(normal, order, d, rank, share);
                ASSERT_GE(c, 0);
                ASSERT_LT(c, kSignContexts);
                seen[c] = true;
              }
      }
  for (int c = 0; c < kSignContexts; ++c) EXPECT_TRUE(seen[c]) << "sign context " << c << " is never used";
}


// Spec A.7.6, roundDiv: halves go up, towards +infinity, whatever the signs.
TEST(PlaneCorrection, RoundedDivisionTakesHalvesUp) {
  EXPECT_EQ(detail::roundedDivision(5, 2), 3);    // 2.5
  EXPECT_EQ(detail::roundedDivision(-5, 2), -2);  // -2.5
  EXPECT_EQ(detail::roundedDivision(5, -2), -2);  // -2.5
  EXPECT_EQ(detail::roundedDivision(-5, -2), 3);  // 2.5
  EXPECT_EQ(detail::roundedDivision(7, 3), 2);    // 2.33
  EXPECT_EQ(detail::roundedDivision(-7, 3), -2);  // -2.33
  EXPECT_EQ(detail::roundedDivision(-8, 3), -3);  // -2.67
  EXPECT_EQ(detail::roundedDivision(0, -5), 0);
}

int64_t correctionFor(int64_t x, int64_t y, int64_t z, int64_t second, int64_t third, int w) {
  const int64_t normal[3] = {x, y, z};
  __int128 sq[3];
  int order[3];
  detail::axesByNormal(normal, sq, order);
  return detail::planeCorrection(normal, order, second, third, w);
}

// A detail in the plane normal to (2, -3, 6) is (3, 0, -1): the axes go z, y,
// x, and the full correction of z from y = 0 and x = 3 is exactly -1.
TEST(PlaneCorrection, ADetailInTheTangentPlaneIsPredictedExactly) {
  EXPECT_EQ(correctionFor(2, -3, 6, 0, 3, 4), -1);
  // The same direction at the size of a real normal (over 20 bits, so cut).
  EXPECT_EQ(correctionFor(2 * (int64_t(1) << 38), -3 * (int64_t(1) << 38), 6 * (int64_t(1) << 38), 0, 3, 4), -1);
  // And with the orientation flipped: the plane is the same.
  EXPECT_EQ(correctionFor(-2, 3, -6, 0, 3, 4), -1);
  // Tilted 45 degrees about y: order x, z, y; the plane x + z = 0 gives x = -z.
  EXPECT_EQ(correctionFor(1, 0, 1, 3, 5, 4), -3);
  EXPECT_EQ(correctionFor(1, 0, 1, 3, 5, 2), -1);  // -1.5, halves up
  EXPECT_EQ(correctionFor(1, 0, 1, 3, 5, 1), -1);  // -0.75
}

TEST(PlaneCorrection, NothingWithoutAWeightOrANormal) {
  EXPECT_EQ(correctionFor(2, -3, 6, 100, -70, 0), 0);
  EXPECT_EQ(correctionFor(0, 0, 0, 100, -70, 4), 0);
  EXPECT_EQ(correctionFor(0, 0, 5, 100, -70, 4), 0);  // a plane along the axes needs none
}

// A hostile stream can give the largest coefficients with the largest normal
// the positions allow, both terms of the same sign: the correction stays
// within int64 (UBSan checks) and about the sum of the other two coefficients
// (the cut normal's components differ by one unit in 2^20).
TEST(PlaneCorrection, StaysBoundedOnTheLargestValues) {
  const int64_t big = (int64_t(1) << 42) - 1, coefficient = (int64_t(1) << 24) - 1;
  for (int64_t sx : {-1, 1})
    for (int64_t sy : {-1, 1}) {
      const int64_t c = correctionFor(big, sx * big, sy * big, sx * coefficient, sy * coefficient, 4);
      EXPECT_LE(c, -2 * coefficient + 64);
      EXPECT_GE(c, -2 * coefficient - 64);
    }
}

}  // namespace
}  // namespace pwmesh::codec
