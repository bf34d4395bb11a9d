#include <gtest/gtest.h>

#include <cmath>

#include "motioncue/stages/step_guard.hpp"

namespace motioncue::stages {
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

// A writer restarted with a new epoch is followed at once, its time from 0 again; within one
// epoch, time gone back for good (or one sample far ahead) is followed after three samples in
// order; duplicates and a single old sample never restart; a non-finite time is skipped.
TEST(StepGuard, FollowsARestartedOrPoisonedStream) {
  StepGuard g(0.002);
  g.dt(20.0, 1);
  EXPECT_NEAR(*g.dt(20.002, 1), 0.002, 1e-12);
  EXPECT_EQ(g.dt(0.0, 2), 0.002);  // new epoch: on at once
  EXPECT_NEAR(*g.dt(0.002, 2), 0.002, 1e-15);
  EXPECT_EQ(g.restarts(), 1u);

  EXPECT_NEAR(*g.dt(1e12, 2), 0.010, 1e-15);  // far ahead: one clamped step
  EXPECT_FALSE(g.dt(0.004, 2).has_value());
  EXPECT_FALSE(g.dt(0.006, 2).has_value());
  EXPECT_EQ(g.dt(0.008, 2), 0.002);  // the third in order: followed
  EXPECT_NEAR(*g.dt(0.010, 2), 0.002, 1e-15);
  EXPECT_EQ(g.restarts(), 2u);

  for (int k = 0; k < 10; ++k) EXPECT_FALSE(g.dt(0.010, 2).has_value());  // duplicates
  EXPECT_FALSE(g.dt(0.001, 2).has_value());
  EXPECT_NEAR(*g.dt(0.012, 2), 0.002, 1e-15);
  EXPECT_FALSE(g.dt(std::nan(""), 2).has_value());
  EXPECT_FALSE(g.dt(INFINITY, 2).has_value());
  EXPECT_EQ(g.non_finite(), 2u);
  EXPECT_NEAR(*g.dt(0.014, 2), 0.002, 1e-15);
  EXPECT_EQ(g.restarts(), 2u);
}

}  // namespace
}  // namespace motioncue::stages
