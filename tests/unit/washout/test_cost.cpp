#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "motioncue/washout/cost.hpp"

namespace motioncue::washout {
namespace {

TEST(Cost, ContinuousOrdersAreEToTheNOverTwoToTheNMinusOne) {
  for (double e : {-1.7, -0.3, 0.0, 0.4, 2.5}) {
    EXPECT_DOUBLE_EQ(cost_value(CostOrder::kTwo, e), std::pow(e, 2) / 2);
    EXPECT_DOUBLE_EQ(cost_value(CostOrder::kFour, e), std::pow(e, 4) / 8);
    EXPECT_NEAR(cost_value(CostOrder::kSix, e), std::pow(e, 6) / 32, 1e-12);
  }
}

TEST(Cost, SlopeIsTheDerivative) {
  const double h = 1e-6;
  for (CostOrder o : {CostOrder::kTwo, CostOrder::kFour, CostOrder::kSix}) {
    for (double e : {-1.3, -0.2, 0.7, 1.9}) {
      const double fd = (cost_value(o, e + h) - cost_value(o, e - h)) / (2 * h);
      EXPECT_NEAR(cost_slope(o, e), fd, 1e-6 * (1 + std::abs(fd)));
    }
  }
}

TEST(Cost, PiecewiseLinearInterpolatesTheQuarticAtItsHundredKnots) {
  const auto& pl = PiecewiseLinearCost::instance();
  for (int j = 0; j <= PiecewiseLinearCost::kSegments; ++j) {
    const double e = PiecewiseLinearCost::kLo + j * PiecewiseLinearCost::kWidth;
    EXPECT_NEAR(pl.value(e), std::pow(e, 4) / 8, 1e-12) << "knot " << j;
  }
  // Between knots it is linear: the midpoint is the mean of the ends.
  const double a = 0.52, b = a + PiecewiseLinearCost::kWidth;
  EXPECT_NEAR(pl.value((a + b) / 2), (pl.value(a) + pl.value(b)) / 2, 1e-12);
  // It lies above the quartic between knots (a chord of a convex curve).
  EXPECT_GT(pl.value(1.01), std::pow(1.01, 4) / 8);
}

// The segment lookup multiplies by the reciprocal of the width and falls back to the division
// near a knot: it must give floor((e - lo) / width) everywhere, at and beside every knot too.
TEST(Cost, PiecewiseLinearSegmentIsTheFloorOfTheQuotient) {
  using PL = PiecewiseLinearCost;
  const auto reference = [](double e) {
    if (!(e >= PL::kLo)) return 0;
    if (!(e < PL::kHi)) return PL::kSegments - 1;
    return std::min(static_cast<int>(std::floor((e - PL::kLo) / PL::kWidth)), PL::kSegments - 1);
  };
  for (int j = 0; j <= PL::kSegments; ++j) {
    const double knot = PL::kLo + j * PL::kWidth;
    double e = knot;
    for (int n = 0; n < 8; ++n) e = std::nextafter(e, -10.0);
    for (int n = 0; n < 16; ++n, e = std::nextafter(e, 10.0))
      EXPECT_EQ(PL::segment(e), reference(e)) << std::hexfloat << e;
  }
  EXPECT_EQ(PL::segment(0.0), reference(0.0));
  EXPECT_EQ(PL::segment(-0.0), reference(-0.0));
  for (int n = 0; n <= 400000; ++n) {
    const double e = -2.1 + 4.2 * n / 400000;
    ASSERT_EQ(PL::segment(e), reference(e)) << std::hexfloat << e;
  }
}

TEST(Cost, PiecewiseLinearKeepsItsEndSlopesOutside) {
  const auto& pl = PiecewiseLinearCost::instance();
  const double s_end = pl.slope(1.999);
  EXPECT_EQ(pl.slope(2.5), s_end);
  EXPECT_EQ(pl.slope(100.0), s_end);
  EXPECT_NEAR(pl.value(3.0), pl.value(2.0) + s_end * 1.0, 1e-12);
  EXPECT_EQ(pl.slope(-7.0), pl.slope(-1.999));
  EXPECT_LT(pl.slope(-7.0), 0.0);
  // The slope is a step function: the origin of the ringing the paper reports.
  EXPECT_NE(pl.slope(0.50), pl.slope(0.55));
}

// A huge or infinite error must not reach the float-to-int conversion of the segment lookup
// (undefined behaviour for values an int cannot hold): it takes the end segment's slope.
TEST(PiecewiseLinear, HugeAndInfiniteErrorsTakeTheEndSlopes) {
  const double hi = cost_slope(CostOrder::kPiecewiseLinear, 1.99);
  const double lo = cost_slope(CostOrder::kPiecewiseLinear, -1.99);
  for (double e : {2.5, 1e10, 1e300, HUGE_VAL})
    EXPECT_EQ(cost_slope(CostOrder::kPiecewiseLinear, e), hi) << e;
  for (double e : {-2.5, -1e10, -1e300, -HUGE_VAL})
    EXPECT_EQ(cost_slope(CostOrder::kPiecewiseLinear, e), lo) << e;
  EXPECT_TRUE(std::isfinite(cost_value(CostOrder::kPiecewiseLinear, 1e300)));
}

}  // namespace
}  // namespace motioncue::washout
