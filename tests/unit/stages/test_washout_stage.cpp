// The washout stage (StepGuard, eq. (5) limiter, filter, fault hold) against its blocks composed
// by hand, and its rules: a non-finite sample holds the output and flags the fault for
// kFaultHold of sample time; a sample not after the previous one steps nothing; a new target
// ramps at each parameter's rate limit.
#include "motioncue/stages/washout_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/param_schema.hpp"

namespace motioncue::stages {
namespace {

constexpr double kDt = 0.002;

washout::WashoutParams set(const std::string& name) {
  return config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/" + name + ".yaml",
                                kDt)
      .params;
}

washout::WashoutInput sample(double t) {
  washout::WashoutInput in;
  in.f_AA = Vec3(1.5 * std::sin(2.0 * t), 0.8 * std::sin(3.1 * t), -9.80665 + 0.5 * std::cos(t));
  in.w_AA = Vec3(0.1 * std::sin(1.3 * t), 0.05 * std::cos(2.2 * t), 0.04 * std::sin(0.7 * t));
  return in;
}

TEST(WashoutStage, ComputesWhatItsFilterComputesStepByStep) {
  const washout::WashoutParams p = set("AW4G");
  const Vec3 head(0.1, 0.0, -0.9);
  WashoutStage stage(p, head, kDt);
  washout::WashoutFilter filter(p, head);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kDt;
    ASSERT_EQ(stage.step(t, 7, sample(t)), WashoutStage::Step::kStepped);
    // The first sample steps the nominal dt, the others the sample times' difference.
    ASSERT_TRUE(filter.step(sample(t), k == 0 ? kDt : t - (k - 1) * kDt));
    ASSERT_EQ(stage.output().S, filter.output().S) << "step " << k;
    ASSERT_EQ(stage.output().beta, filter.output().beta) << "step " << k;
  }
  EXPECT_FALSE(stage.fault());
}

TEST(WashoutStage, ANonFiniteSampleHoldsTheOutputAndFlagsTheFaultForTheHold) {
  WashoutStage stage(set("CW"), Vec3::Zero(), kDt);
  for (int k = 0; k < 100; ++k) stage.step(k * kDt, 1, sample(k * kDt));
  const Vec3 held = stage.output().S;
  washout::WashoutInput bad = sample(0.2);
  bad.f_AA[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(stage.step(0.2, 1, bad), WashoutStage::Step::kRefused);
  EXPECT_EQ(stage.output().S, held);
  EXPECT_TRUE(stage.fault());
  EXPECT_EQ(stage.rejected_steps(), 1u);
  // Flagged while the sample time is within the hold of the refused sample, and not after.
  for (int k = 1; k <= 60; ++k) {
    const double t = 0.2 + k * kDt;
    stage.step(t, 1, sample(t));
    EXPECT_EQ(stage.fault(), t < 0.2 + WashoutStage::kFaultHold) << t;
  }
  EXPECT_TRUE(stage.output().S.allFinite());
}

TEST(WashoutStage, ASampleNotAfterThePreviousStepsNothing) {
  WashoutStage stage(set("CW"), Vec3::Zero(), kDt);
  for (int k = 0; k < 50; ++k) stage.step(k * kDt, 1, sample(k * kDt));
  const Vec3 before = stage.output().S;
  EXPECT_EQ(stage.step(49 * kDt, 1, sample(1.0)), WashoutStage::Step::kNotAfter);
  EXPECT_EQ(stage.step(10 * kDt, 1, sample(1.0)), WashoutStage::Step::kNotAfter);
  EXPECT_EQ(stage.output().S, before);
  EXPECT_DOUBLE_EQ(stage.time(), 49 * kDt);
}

TEST(WashoutStage, ANewTargetRampsAtEachParametersRateLimit) {
  const washout::WashoutParams from = set("AW4G"), to = set("CW");
  WashoutStage stage(from, Vec3::Zero(), kDt);
  stage.step(0, 1, sample(0));
  EXPECT_FALSE(stage.take_moved());
  stage.set_target(to);
  EXPECT_TRUE(stage.take_moved());
  EXPECT_FALSE(stage.take_moved()) << "asked, and cleared";
  const auto& schema = washout::ParamSchema::instance();
  washout::WashoutParams prev = stage.effective();
  int k = 1;
  for (; stage.limiting() && k < 500000; ++k) {
    stage.step(k * kDt, 1, sample(k * kDt));
    for (const auto& s : schema.specs()) {
      const double moved = std::abs(s.get(stage.effective()) - s.get(prev));
      ASSERT_LE(moved, s.rate_limit * s.to_si * kDt * (1 + 1e-9) + 1e-15) << s.name;
    }
    prev = stage.effective();
  }
  ASSERT_FALSE(stage.limiting()) << "never reached the target";
  EXPECT_GT(k, 2) << "a ramp, not a jump";
  for (const auto& s : schema.specs()) EXPECT_EQ(s.get(stage.effective()), s.get(to)) << s.name;
}

}  // namespace
}  // namespace motioncue::stages
