// The achieved cues at the pilot's head from a pose history (platform::head_cues and its causal
// estimator), against motions whose cues are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motioncue/platform/head_cues.hpp"

using namespace motioncue;
using platform::HeadCueEstimator;
using platform::HeadCues;
using platform::Pose;

namespace {

const Vec3 kHead(0.3, -0.2, -0.9);  // m: off every axis

Pose surge(double t, double a, double omega) {
  Pose p;
  p.S.x() = a * std::sin(omega * t);
  return p;
}

}  // namespace

// The three-point second difference of sin(omega t) is the sine times -2 (1 - cos(omega h)) / h^2:
// its transfer function, exactly (the estimate's gain falls below omega^2 as omega h grows).
TEST(HeadCues, SurgeSinusoidFollowsTheSecondDifferencesTransferFunction) {
  const double a = 0.05, h = 1.0 / 250;
  for (double omega : {1.0, 10.0, 60.0}) {
    const double gain = 2 * (1 - std::cos(omega * h)) / (h * h);
    for (double t : {0.1, 0.37, 1.2}) {
      const HeadCues c = platform::head_cues(surge(t - h, a, omega), surge(t, a, omega),
                                             surge(t + h, a, omega), h, h, kHead);
      EXPECT_NEAR(c.f.x(), -a * gain * std::sin(omega * t), 1e-9) << omega;
      EXPECT_NEAR(c.f.y(), 0, 1e-9);
      EXPECT_NEAR(c.f.z(), -kGravity, 1e-9);  // level: gravity alone, z down
      EXPECT_NEAR(c.w.norm(), 0, 1e-12);
    }
    if (omega * h < 0.05) {  // and close to the true -a omega^2 sin at the servo's rates
      EXPECT_NEAR(gain, omega * omega, 1e-3 * omega * omega);
    }
  }
}

// Held tilted and still: the specific force is gravity turned into the platform's axes
// (pitch theta: f_x = g sin(theta); roll phi: f_y = -g sin(phi)), at any head offset.
TEST(HeadCues, AStillTiltGivesGravityInPlatformAxes) {
  Pose p;
  p.beta = Vec3(0.1, 0.2, 0.7);
  const HeadCues c = platform::head_cues(p, p, p, 0.004, 0.002, kHead);
  const double phi = 0.1, theta = 0.2;
  EXPECT_NEAR(c.f.x(), kGravity * std::sin(theta), 1e-9);
  EXPECT_NEAR(c.f.y(), -kGravity * std::cos(theta) * std::sin(phi), 1e-9);
  EXPECT_NEAR(c.f.z(), -kGravity * std::cos(theta) * std::cos(phi), 1e-9);
  EXPECT_NEAR(c.w.norm(), 0, 1e-12);
}

// Yawing at a steady rate r about the SRP: the body rate is (0, 0, r), and the head, off the
// axis, feels the centripetal acceleration -r^2 times its horizontal offset.
TEST(HeadCues, ASteadyYawGivesItsRateAndTheHeadsCentripetalForce) {
  const double r = 0.8, h = 1e-3;
  const auto at = [&](double t) {
    Pose p;
    p.beta.z() = r * t;
    return p;
  };
  const double t = 0.6;
  const HeadCues c = platform::head_cues(at(t - h), at(t), at(t + h), h, h, kHead);
  EXPECT_NEAR(c.w.z(), r, 1e-9);
  EXPECT_NEAR(c.w.head<2>().norm(), 0, 1e-12);
  EXPECT_NEAR(c.f.x(), -r * r * kHead.x(), 1e-6);
  EXPECT_NEAR(c.f.y(), -r * r * kHead.y(), 1e-6);
  EXPECT_NEAR(c.f.z(), -kGravity, 1e-9);
}

// Unequal steps (a state published early on a mode change): exact for a quadratic motion.
TEST(HeadCues, UnequalStepsAreExactForAConstantAcceleration) {
  const auto at = [](double t) {
    Pose p;
    p.S = Vec3(0.3, -0.5, 0.2) * t * t;  // a = (0.6, -1.0, 0.4)
    return p;
  };
  const HeadCues c = platform::head_cues(at(1.0), at(1.003), at(1.0041), 0.003, 0.0011, kHead);
  EXPECT_NEAR(c.f.x(), 0.6, 1e-6);
  EXPECT_NEAR(c.f.y(), -1.0, 1e-6);
  EXPECT_NEAR(c.f.z(), 0.4 - kGravity, 1e-6);
}

// The causal estimator: ready from the third pose, each estimate at the middle one; times that do
// not advance skipped; take() gives the mean since the last; a non-finite pose starts it afresh.
TEST(HeadCueEstimator, EstimatesFromTheThirdPoseAndAveragesOverATake) {
  const double a = 0.05, omega = 5, h = 1.0 / 250;
  HeadCueEstimator e(kHead);
  HeadCues mean;
  std::uint32_t n = 7;
  EXPECT_FALSE(e.take(&mean, &n));
  EXPECT_EQ(n, 0u);
  EXPECT_FALSE(e.push(0, surge(0, a, omega)));
  EXPECT_FALSE(e.push(0, surge(0, a, omega)));  // no time passed: skipped
  EXPECT_FALSE(e.push(h, surge(h, a, omega)));
  double sum = 0;
  for (int k = 2; k <= 9; ++k) {
    EXPECT_TRUE(e.push(k * h, surge(k * h, a, omega)));
    const HeadCues one =
        platform::head_cues(surge((k - 2) * h, a, omega), surge((k - 1) * h, a, omega),
                            surge(k * h, a, omega), h, h, kHead);
    EXPECT_NEAR(e.latest().f.x(), one.f.x(), 1e-12);
    sum += one.f.x();
  }
  ASSERT_TRUE(e.take(&mean, &n));
  EXPECT_EQ(n, 8u);
  EXPECT_NEAR(mean.f.x(), sum / 8, 1e-12);
  EXPECT_FALSE(e.take(&mean, &n));  // nothing new: the latest, and false
  EXPECT_NEAR(mean.f.x(), e.latest().f.x(), 1e-12);

  Pose bad;
  bad.S.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(e.push(11 * h, bad));
  EXPECT_TRUE(e.latest().f.allFinite());
  EXPECT_FALSE(e.push(12 * h, surge(12 * h, a, omega)));  // afresh: two poses to go
  EXPECT_FALSE(e.push(13 * h, surge(13 * h, a, omega)));
  EXPECT_TRUE(e.push(14 * h, surge(14 * h, a, omega)));
}
