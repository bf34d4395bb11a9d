#include <gtest/gtest.h>

#include <cmath>

#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/motion_base.hpp"

namespace motioncue::platform {
namespace {

constexpr double kDt = 0.001;  // 1 kHz servo loop

Geometry default_geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

// Runs the base tick by tick and checks that the setpoint written to the driver never steps:
// its speed and acceleration stay within the base's limits, and within the profile's limits
// (jerk included) while a profile runs.
class Recorder {
 public:
  Recorder(const Geometry& g, MotionBase& b) : g_(g), b_(b) { x_ = b.status().setpoint; }
  void tick(const std::function<void(int)>& before = {}) {
    ASSERT_NO_FATAL_FAILURE(checked_tick(before));
  }
  void checked_tick(const std::function<void(int)>& before) {
    if (before) before(n_);
    const Mode mode_before = b_.status().mode;
    const BaseStatus& s = b_.step(kDt);
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      const double v = (s.setpoint[i] - x_[i]) / kDt;
      const double a = (v - v_[i]) / kDt;
      const double j = (a - a_[i]) / kDt;
      ASSERT_TRUE(std::isfinite(s.setpoint[i]));
      ASSERT_LE(std::abs(v), g_.max_velocity * (1 + 1e-9))
          << "tick " << n_ << " actuator " << i << " setpoint " << s.setpoint[i] << " previous "
          << x_[i];
      ASSERT_LE(std::abs(a), g_.max_acceleration * (1 + 1e-6)) << "tick " << n_;
      // Outside ENGAGED the reference is either braking (brake jerk) or on a rest-to-rest
      // profile (profile jerk): never more than the brake jerk.
      const bool profile = mode_before != Mode::kEngaged && s.mode != Mode::kEngaged;
      if (profile && n_ > 2) {
        ASSERT_LE(std::abs(j), g_.profile.brake_jerk * (1 + 1e-6) + 1e-3)
            << "jerk " << j << " at tick " << n_ << " in " << mode_name(s.mode);
        if (s.mode == Mode::kEngaging)
          max_engaging_jerk_ = std::max(max_engaging_jerk_, std::abs(j));
      }
      max_v_ = std::max(max_v_, std::abs(v));
      // The servo never steps either.
      ASSERT_LE(std::abs(s.feedback.velocity[i]), g_.servo.max_velocity * (1 + 1e-12));
      x_[i] = s.setpoint[i];
      v_[i] = v;
      a_[i] = a;
    }
    ++n_;
  }
  void run_until(Mode m, int max_ticks) {
    for (int k = 0; k < max_ticks && b_.status().mode != m; ++k) tick();
    ASSERT_EQ(b_.status().mode, m) << "still " << mode_name(b_.status().mode);
  }
  double max_speed() const { return max_v_; }
  double max_engaging_jerk() const { return max_engaging_jerk_; }

 private:
  const Geometry& g_;
  MotionBase& b_;
  Lengths x_{}, v_{}, a_{};
  int n_ = 0;
  double max_v_ = 0;
  double max_engaging_jerk_ = 0;
};

Lengths commanded(const Geometry& g, double t) {
  Pose p;
  p.S = Vec3(0.1 * std::sin(1.3 * t), 0.08 * std::sin(0.9 * t), 0.05 * std::sin(2.0 * t));
  p.beta = Vec3(0.1 * std::sin(1.1 * t), 0.08 * std::sin(0.7 * t), 0.1 * std::sin(0.5 * t));
  return inverse_kinematics(g, p);
}

TEST(MotionBase, EngageFollowParkNeverSteps) {
  const Geometry g = default_geometry();
  SimulatedDriver drv(g, park_lengths(g));
  MotionBase base(g, drv);
  Recorder rec(g, base);
  EXPECT_EQ(base.status().mode, Mode::kParked);
  for (int k = 0; k < 100; ++k) rec.tick();
  EXPECT_EQ(base.status().setpoint, park_lengths(g));

  ASSERT_TRUE(base.engage());
  EXPECT_EQ(base.status().mode, Mode::kEngaging);
  rec.run_until(Mode::kEngaged, 30000);
  // Engaging from rest is a profile within the gentle bounds, jerk included.
  EXPECT_LE(rec.max_speed(), g.profile.max_velocity * (1 + 1e-9));
  EXPECT_LE(rec.max_engaging_jerk(), g.profile.max_jerk * 1.02);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(base.status().setpoint[i], g.neutral[i], 1e-12);

  // Follows commands; a first command away from neutral is ramped, not stepped.
  for (int k = 0; k < 4000; ++k) rec.tick([&](int) { base.command(commanded(g, 0.5 + k * kDt)); });
  EXPECT_EQ(base.status().mode, Mode::kEngaged);
  const Pose achieved = base.achieved_pose();
  EXPECT_GT(achieved.S.norm(), 0.01);  // the servo tracks the commanded motion
  // The achieved pose is that of the measured lengths, and follows each tick.
  const Lengths back = inverse_kinematics(g, achieved);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(back[i], base.status().feedback.length[i], 1e-9);
  rec.tick([&](int) { base.command(commanded(g, 0.5 + 4000 * kDt)); });
  const Lengths next = inverse_kinematics(g, base.achieved_pose());
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(next[i], base.status().feedback.length[i], 1e-9);

  ASSERT_TRUE(base.park());  // mid-motion: settle from the present speed and acceleration
  EXPECT_EQ(base.status().mode, Mode::kSettling);
  rec.run_until(Mode::kParked, 60000);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(base.status().setpoint[i], park_lengths(g)[i], 1e-12);
}

TEST(MotionBase, LostCommandStreamFaultsAndSettlesSmoothly) {
  const Geometry g = default_geometry();
  SimulatedDriver drv(g, g.neutral);
  MotionBase base(g, drv);
  Recorder rec(g, base);
  ASSERT_TRUE(base.engage());
  rec.run_until(Mode::kEngaged, 30000);
  for (int k = 0; k < 3000; ++k) rec.tick([&](int) { base.command(commanded(g, k * kDt)); });
  // The stream stops: within the timeout the base faults and settles on its own.
  const int timeout_ticks = static_cast<int>(g.command_timeout / kDt);
  for (int k = 0; k < timeout_ticks - 2; ++k) rec.tick();
  EXPECT_EQ(base.status().mode, Mode::kEngaged);  // not before the timeout
  for (int k = 0; k < 3; ++k) rec.tick();
  EXPECT_EQ(base.status().mode, Mode::kFault);  // and within a tick of it
  EXPECT_EQ(base.status().fault, "actuator commands stopped");
  for (int k = 0; k < 60000; ++k) rec.tick();
  EXPECT_EQ(base.status().mode, Mode::kFault);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(base.status().setpoint[i], park_lengths(g)[i], 1e-12);
  std::string why;
  EXPECT_FALSE(base.engage(&why));
  EXPECT_TRUE(base.reset_fault());
  EXPECT_EQ(base.status().mode, Mode::kParked);
  EXPECT_TRUE(base.engage());
}

TEST(MotionBase, NonFiniteCommandFaultsAndSettles) {
  const Geometry g = default_geometry();
  SimulatedDriver drv(g, g.neutral);
  MotionBase base(g, drv);
  Recorder rec(g, base);
  base.engage();
  rec.run_until(Mode::kEngaged, 30000);
  for (int k = 0; k < 1000; ++k) rec.tick([&](int) { base.command(commanded(g, k * kDt)); });
  Lengths bad = commanded(g, 1.0);
  bad[4] = std::nan("");
  rec.tick([&](int) { base.command(bad); });
  EXPECT_EQ(base.status().mode, Mode::kFault);
  EXPECT_EQ(base.status().fault, "non-finite actuator command");
  for (int k = 0; k < 60000; ++k) rec.tick([&](int) { base.command(bad); });
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(base.status().setpoint[i], park_lengths(g)[i], 1e-12);
}

TEST(MotionBase, EmergencyStopDuringEngagingSettlesWithoutAStep) {
  const Geometry g = default_geometry();
  SimulatedDriver drv(g, park_lengths(g));
  MotionBase base(g, drv);
  Recorder rec(g, base);
  base.engage();
  for (int k = 0; k < 700; ++k) rec.tick();  // mid-profile, moving up
  base.emergency_stop();
  EXPECT_EQ(base.status().mode, Mode::kSettling);
  rec.run_until(Mode::kParked, 60000);
}

}  // namespace
}  // namespace motioncue::platform
