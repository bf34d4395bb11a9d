#include <gtest/gtest.h>

#include "motioncue/service/service.hpp"

namespace motioncue::service {
namespace {

TEST(StepGuard, StepsFromSampleTimesNeverBackwardsAndAtMostFivePeriods) {
  StepGuard g(0.002);
  EXPECT_FALSE(g.started());
  EXPECT_EQ(g.dt(10.0), 0.002);  // the first sample: nominal
  EXPECT_TRUE(g.started());
  EXPECT_NEAR(*g.dt(10.002), 0.002, 1e-15);
  EXPECT_NEAR(*g.dt(10.006), 0.004, 1e-15);  // one sample lost: the true step
  EXPECT_FALSE(g.dt(10.006).has_value());    // a duplicate is skipped
  EXPECT_FALSE(g.dt(10.001).has_value());    // so is an old one
  EXPECT_EQ(g.out_of_order(), 2u);
  EXPECT_NEAR(*g.dt(12.0), 0.010, 1e-15);  // a pause: at most five periods
  EXPECT_EQ(g.clamped(), 1u);
  EXPECT_NEAR(*g.dt(12.002), 0.002, 1e-12);  // and on from the new time
}

TEST(StepGuard, RefusesAStepFarShorterThanThePeriod) {
  StepGuard g(0.002);
  g.dt(1.0);
  EXPECT_FALSE(g.dt(1.0 + 1e-9).has_value());  // 1 ns: the derivatives would be absurd
  EXPECT_FALSE(g.dt(1.0004).has_value());      // a fifth of a period
  EXPECT_EQ(g.too_soon(), 2u);
  EXPECT_EQ(g.out_of_order(), 0u);
  EXPECT_NEAR(*g.dt(1.0006), 0.0006, 1e-15);  // over a quarter of a period is a step
  EXPECT_NEAR(*g.dt(1.0026), 0.002, 1e-12);   // measured from the last step taken
}

}  // namespace
}  // namespace motioncue::service
