#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "config_files.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/platform/actuator_limiter.hpp"

namespace motioncue::platform {
namespace {

Geometry default_geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

TEST(SoftLimit, IsTheIdentityInsideTheSoftZoneAndC1AtItsEdge) {
  const double E = 0.16, m = 0.2, es = (1 - m) * E;
  for (double e : {-0.12, -0.05, 0.0, 0.07, 0.128}) EXPECT_EQ(soft_limit(e, E, m), e);
  // Value and slope continuous at e_s: one-sided difference quotients agree with slope 1.
  const double h = 1e-7;
  const double left = (soft_limit(es, E, m) - soft_limit(es - h, E, m)) / h;
  const double right = (soft_limit(es + h, E, m) - soft_limit(es, E, m)) / h;
  EXPECT_NEAR(left, 1.0, 1e-6);
  EXPECT_NEAR(right, 1.0, 1e-6);
  // Derivative continuous everywhere: no jump between neighbouring difference quotients.
  double prev = (soft_limit(-0.5 + 1e-8, E, m) - soft_limit(-0.5, E, m)) / 1e-8;
  for (double e = -0.5; e < 0.5; e += 1e-5) {
    const double d = (soft_limit(e + 1e-8, E, m) - soft_limit(e, E, m)) / 1e-8;
    EXPECT_NEAR(d, prev, 2e-3) << e;
    prev = d;
    EXPECT_LE(std::abs(soft_limit(e, E, m)), E);
  }
  EXPECT_LE(soft_limit(1e6, E, m), E);
  EXPECT_GT(soft_limit(0.2, E, m), soft_limit(0.15, E, m));  // monotonic beyond the zone
}

TEST(ActuatorLimiter, AMillionRandomInputsStayInsideStrokeSpeedAndAcceleration) {
  const Geometry g = default_geometry();
  ActuatorLimiter lim(g);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  const double dt = 0.002;
  Lengths prev_x = lim.command().length, prev_v{};
  Lengths raw = g.neutral;
  long flagged = 0, bad_inputs = 0;
  for (int k = 0; k < 1'000'000; ++k) {
    // Mixed: smooth wandering, jumps far outside the stroke, and non-finite values.
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      const double r = u(rng);
      if (r < 0.001)
        raw[i] = std::nan("");
      else if (r < 0.0015)
        raw[i] = INFINITY;
      else if (r < 0.004)
        raw[i] = g.neutral[i] + (u(rng) - 0.5) * 1.5;
      else if (!std::isfinite(raw[i]))
        raw[i] = g.neutral[i];
      else
        raw[i] += (u(rng) - 0.5) * 0.004;
    }
    const ActuatorCommand& c = lim.step(raw, dt);
    bool bad = false;
    for (double r : raw) bad = bad || !std::isfinite(r);
    bad_inputs += bad;
    flagged += c.fault;
    ASSERT_EQ(c.fault, bad) << "step " << k;  // flagged exactly while an input is bad
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      const double x = c.length[i];
      ASSERT_TRUE(std::isfinite(x));
      ASSERT_GE(x, g.min_length);
      ASSERT_LE(x, g.max_length);
      const double v = (x - prev_x[i]) / dt;
      ASSERT_LE(std::abs(v), g.max_velocity * (1 + 1e-9)) << "step " << k;
      ASSERT_LE(std::abs(v - prev_v[i]) / dt, g.max_acceleration * (1 + 1e-6) + 1e-6)
          << "step " << k;
      prev_x[i] = x;
      prev_v[i] = v;
    }
  }
  EXPECT_GT(flagged, 1000);  // the non-finite inputs were seen
  EXPECT_EQ(flagged, bad_inputs);
  EXPECT_EQ(lim.hard_clips(), 0u);  // and the braking kept the hard clip idle
}

TEST(ActuatorLimiter, SmoothInputsInsideTheSoftZonePassExactly) {
  const Geometry g = default_geometry();
  ActuatorLimiter lim(g);
  for (int k = 0; k < 2000; ++k) {
    Lengths raw;
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      // Starts at rest (sin^2): within the speed and acceleration limits throughout.
      const double s = std::sin(0.002 * k * (1.0 + 0.1 * static_cast<double>(i)));
      raw[i] = g.neutral[i] + 0.1 * s * s;
    }
    const ActuatorCommand& c = lim.step(raw, 0.002);
    EXPECT_EQ(c.length, raw);
    EXPECT_EQ(c.limited(), 0);
  }
}

TEST(ActuatorLimiter, NonFiniteInputHoldsTheLastValidTargetAndFaults) {
  const Geometry g = default_geometry();
  ActuatorLimiter lim(g);
  Lengths raw = g.neutral;
  raw[2] += 0.01;  // a jump: the command is on its way there when the input goes bad
  lim.step(raw, 0.002);
  Lengths bad = raw;
  bad[2] = std::nan("");
  EXPECT_TRUE(lim.step(bad, 0.002).fault);
  for (int k = 0; k < 500; ++k) {
    const ActuatorCommand& c = lim.step(bad, 0.002);
    ASSERT_TRUE(std::isfinite(c.length[2]));
  }
  EXPECT_EQ(lim.command().length[2], raw[2]);  // arrived, smoothly, at the last valid target
  EXPECT_TRUE(lim.command().fault);            // flagged while the input is bad
  // The first valid input clears it: the fault bit says "this command holds a bad input off",
  // so a single bad pose cannot keep the base from ever engaging again.
  EXPECT_FALSE(lim.step(raw, 0.002).fault);
  EXPECT_TRUE(lim.step(bad, 0.002).fault);
  lim.reset();
  EXPECT_FALSE(lim.command().fault);
}

TEST(ActuatorLimiter, AJumpIsRateLimitedWithoutOvershoot) {
  const Geometry g = default_geometry();
  ActuatorLimiter lim(g);
  Lengths raw = g.neutral;
  for (double& l : raw) l += 0.1;  // inside the soft zone: target is exactly +0.1
  double peak = 0;
  int k = 0;
  for (; k < 2000 && lim.command().length[0] != raw[0]; ++k) {
    lim.step(raw, 0.002);
    peak = std::max(peak, lim.command().length[0]);
    if (k == 0) {
      EXPECT_EQ(lim.command().rate_mask, 0x3F);
    }
  }
  EXPECT_EQ(lim.command().length[0], raw[0]);
  EXPECT_LE(peak, raw[0]);
  EXPECT_GT(k, 100);  // 0.1 m at <= 0.5 m/s: at least 0.2 s
}

}  // namespace
}  // namespace motioncue::platform
