#include <gtest/gtest.h>

#include <cmath>

#include "base_rig.hpp"

namespace motioncue::platform {
namespace {

using testing::kServoDt;
using testing::Rig;

Lengths commanded(const Geometry& g, double t) {
  Pose p;
  p.S = Vec3(0.1 * std::sin(1.3 * t), 0.08 * std::sin(0.9 * t), 0.05 * std::sin(2.0 * t));
  p.beta = Vec3(0.1 * std::sin(1.1 * t), 0.08 * std::sin(0.7 * t), 0.1 * std::sin(0.5 * t));
  return inverse_kinematics(g, p);
}

// Ticks with a command of the smooth motion above at every other tick (500 Hz).
void follow_for(Rig& r, double seconds, double t0 = 0.5) {
  const int n = static_cast<int>(seconds / kServoDt);
  for (int k = 0; k < n; ++k) {
    if (k % 2 == 0) r.base.command({commanded(r.g, t0 + r.t), r.t});
    r.tick();
  }
}

TEST(MotionBase, EngageFollowParkNeverSteps) {
  const Geometry g = testing::default_geometry();
  Rig r(g, park_lengths(g));
  EXPECT_EQ(r.base.status().mode, Mode::kParked);
  for (int k = 0; k < 100; ++k) r.tick();
  EXPECT_EQ(r.base.status().setpoint, park_lengths(g));

  ASSERT_TRUE(r.base.engage());
  EXPECT_EQ(r.base.status().mode, Mode::kEngaging);
  ASSERT_TRUE(r.run_until(Mode::kEngaged, 30000));
  // Engaging from rest is a profile within the gentle bounds, jerk included.
  EXPECT_LE(r.mon.peak_speed(), g.profile.max_velocity * (1 + 1e-9));
  EXPECT_LE(r.mon.peak_jerk(), g.profile.max_jerk * 1.02);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(r.base.status().setpoint[i], g.neutral[i], 1e-12);

  // Follows commands; a first command away from neutral is faded in, not stepped.
  follow_for(r, 4.0);
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged);
  const Pose achieved = r.base.achieved_pose();
  EXPECT_GT(achieved.S.norm(), 0.01);  // the servo tracks the commanded motion
  // The achieved pose is that of the measured lengths, and follows each tick.
  const Lengths back = inverse_kinematics(g, achieved);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(back[i], r.base.status().feedback.length[i], 1e-9);
  r.tick();
  const Lengths next = inverse_kinematics(g, r.base.achieved_pose());
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(next[i], r.base.status().feedback.length[i], 1e-9);

  ASSERT_TRUE(r.base.park());  // mid-motion: settle from the present speed and acceleration
  EXPECT_EQ(r.base.status().mode, Mode::kSettling);
  ASSERT_TRUE(r.run_until(Mode::kParked, 60000));
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(r.base.status().setpoint[i], park_lengths(g)[i], 1e-12);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

TEST(MotionBase, FollowsASmoothCommandClosely) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 3.0);  // past the fade-in
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    if (k % 2 == 0) r.base.command({commanded(g, 0.5 + r.t), r.t});
    r.tick();
    const Lengths want = commanded(g, 0.5 + r.t);
    for (std::size_t i = 0; i < kNumActuators; ++i)
      worst = std::max(worst, std::abs(r.base.status().setpoint[i] - want[i]));
  }
  EXPECT_LT(worst, 2e-4);  // m: within a fifth of a millimetre of the command, on its own time
  EXPECT_EQ(r.base.status().brake_overrides, 0u);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

TEST(MotionBase, LostCommandStreamFaultsAndSettlesSmoothly) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 3.0);
  // The stream stops: within the timeout the base faults and settles on its own.
  const int timeout_ticks = static_cast<int>(g.command_timeout / kServoDt);
  for (int k = 0; k < timeout_ticks - 3; ++k) r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged);  // not before the timeout
  for (int k = 0; k < 3; ++k) r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kFault);  // and within a tick of it
  EXPECT_EQ(r.base.status().fault, "actuator commands stopped");
  for (int k = 0; k < 60000; ++k) r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(r.base.status().setpoint[i], park_lengths(g)[i], 1e-12);
  std::string why;
  EXPECT_FALSE(r.base.engage(&why));
  EXPECT_TRUE(r.base.reset_fault());
  EXPECT_EQ(r.base.status().mode, Mode::kParked);
  EXPECT_TRUE(r.base.engage());
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

TEST(MotionBase, NonFiniteCommandFaultsAndSettles) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 2.0);
  Lengths bad = commanded(g, 1.0);
  bad[4] = std::nan("");
  r.base.command({bad, r.t});
  r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  EXPECT_EQ(r.base.status().fault, "non-finite actuator command");
  for (int k = 0; k < 60000; ++k) {
    r.base.command({bad, r.t});
    r.tick();
  }
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(r.base.status().setpoint[i], park_lengths(g)[i], 1e-12);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

TEST(MotionBase, ACommandFlaggedFaultyUpstreamFaultsAndSettles) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 2.0);
  // The lengths are fine (the actuator block held the bad pose off), the flag is not.
  r.base.command({commanded(g, 0.5 + r.t), r.t, true});
  r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  EXPECT_EQ(r.base.status().fault, "actuator command flagged faulty upstream");
  ASSERT_TRUE(r.run_until(Mode::kParked, 60000) || r.base.reset_fault());
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

TEST(MotionBase, ACommandOutsideTheStrokeFaults) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 2.0);
  Lengths out = commanded(g, 0.5 + r.t);
  out[1] = g.max_length + 0.01;
  r.base.command({out, r.t});
  r.tick();
  EXPECT_EQ(r.base.status().fault, "actuator command outside the stroke");
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
}

// A stream the actuator block cannot have sent (it limits each length's speed): a jump of
// 5 cm between two commands 2 ms apart (25 m/s) faults the base, counted, and it settles.
TEST(MotionBase, ACommandJumpingFasterThanTheBaseMovesFaults) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 2.0);
  EXPECT_EQ(r.base.status().jump_commands, 0u);  // a smooth stream is never one
  Lengths jump = commanded(g, 0.5 + r.t);
  jump[2] += 0.05;
  r.base.command({jump, r.t});
  r.tick();
  EXPECT_EQ(r.base.status().fault, "actuator command jumps faster than the base moves");
  EXPECT_EQ(r.base.status().jump_commands, 1u);
  EXPECT_TRUE(r.run_until(Mode::kFault, 10));
  for (int k = 0; k < 8000; ++k) r.tick();  // settles, every tick checked
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
  EXPECT_EQ(r.base.status().setpoint, park_lengths(g));
}

// Just above the speed limit but below the jump threshold: followed (the reference limits it).
TEST(MotionBase, ACommandAtTheSpeedLimitIsFollowed) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 2.0);
  Lengths l = commanded(g, 0.5 + r.t);
  for (int k = 0; k < 100; ++k) {  // 7.5 cm at 0.75 m/s
    if (k % 2 == 0) {
      l[0] += 1.5 * g.max_velocity * 2 * kServoDt;
      r.base.command({l, r.t});
    }
    r.tick();
  }
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged) << r.base.status().fault;
  EXPECT_EQ(r.base.status().jump_commands, 0u);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

// The default base with a long stroke (0.55 to 1.3 m): not every six lengths in it form a pose.
Geometry long_stroke() {
  Geometry g = testing::default_geometry();
  g.min_length = 0.55;
  g.max_length = 1.3;
  EXPECT_TRUE(validate(g).empty());
  return g;
}

// Six lengths inside the stroke need not form a pose. On a base of long stroke, one actuator at
// its longest and five at their shortest form none (forward kinematics finds none from the
// neutral pose nor from the last): refused with that reason, counted, and the base settles.
TEST(MotionBase, LengthsThatFormNoPoseFault) {
  const Geometry g = long_stroke();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  Lengths none;
  none.fill(g.min_length);
  none[0] = g.max_length;
  r.base.command({none, r.t});
  r.tick();
  EXPECT_EQ(r.base.status().fault, "actuator lengths form no pose");
  EXPECT_EQ(r.base.status().unformed_commands, 1u);
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  for (int k = 0; k < 8000; ++k) r.tick();
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
  EXPECT_EQ(r.base.status().setpoint, park_lengths(g));
}

// The same base follows lengths that do form a pose, far from the last one.
TEST(MotionBase, LengthsOfAFarPoseAreFollowed) {
  const Geometry g = long_stroke();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  Pose far;
  far.S = Vec3(0.2, -0.15, 0.1);
  far.beta = Vec3(0.3, -0.25, 0.4);
  const Lengths l = inverse_kinematics(g, far);
  for (int k = 0; k < 4000; ++k) {
    if (k % 2 == 0) r.base.command({l, r.t});
    r.tick();
  }
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged) << r.base.status().fault;
  EXPECT_EQ(r.base.status().unformed_commands, 0u);
}

TEST(MotionBase, StaleCommandsDoNotFeedTheWatchdog) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 2.0);
  // The same command again and again (its sample time never advances): the stream is dead.
  const BaseCommand same{commanded(g, 0.5 + r.t), r.t};
  r.base.command(same);
  for (int k = 0; k < 200 && r.base.status().mode == Mode::kEngaged; ++k) {
    r.base.command(same);
    r.tick();
  }
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  EXPECT_EQ(r.base.status().fault, "actuator commands stopped");
  EXPECT_GT(r.base.status().stale_commands, 40u);
}

// A restarted flight model (new epoch, sample time from 0 again) is followed at once; one
// command stamped far ahead (1e12 s, a foreign writer) costs three stale commands, not the
// stream: the base stays engaged, the limits hold every tick, and both restarts are counted.
TEST(MotionBase, ARestartedOrPoisonedCommandStreamIsFollowedAgain) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 2.0);
  // The flight restarted: epoch 7, its time from 0.
  for (int k = 0; k < 1000; ++k) {
    if (k % 2 == 0) r.base.command({commanded(g, 0.5 + r.t), k * kServoDt, false, 7});
    r.tick();
  }
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged) << r.base.status().fault;
  EXPECT_EQ(r.base.status().stream_restarts, 1u);
  EXPECT_EQ(r.base.status().stale_commands, 0u);
  // One command from the far future, then the stream as it was.
  r.base.command({commanded(g, 0.5 + r.t), 1e12, false, 7});
  r.tick();
  for (int k = 1000; k < 3000; ++k) {
    if (k % 2 == 0) r.base.command({commanded(g, 0.5 + r.t), k * kServoDt, false, 7});
    r.tick();
  }
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged) << r.base.status().fault;
  EXPECT_EQ(r.base.status().stream_restarts, 2u);
  EXPECT_EQ(r.base.status().stale_commands, 3u);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

TEST(MotionBase, EngagedWithoutAnyCommandFaultsAfterTheFirstCommandTimeout) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();  // --engage, and nothing ever comes
  const int wait = static_cast<int>(g.first_command_timeout / kServoDt);
  for (int k = 0; k < wait - 5; ++k) r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged);  // waits at neutral for the chain to start
  for (int k = 0; k < 10; ++k) r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  EXPECT_EQ(r.base.status().fault, "no actuator command since engaged");
}

TEST(MotionBase, ACommandFromAStreamThatStoppedDuringEngagingIsNeverFollowed) {
  const Geometry g = testing::default_geometry();
  Rig r(g, park_lengths(g));
  r.base.engage();
  Pose p;
  p.S = Vec3(0.05, 0, 0);
  const Lengths away = inverse_kinematics(g, p);
  r.base.command({away, 0.0});  // one command early in ENGAGING, then silence
  ASSERT_TRUE(r.run_until(Mode::kEngaged, 30000));
  // Its age ran on through ENGAGING: the base holds neutral instead of following it...
  for (int k = 0; k < 3000; ++k) r.tick();
  EXPECT_EQ(r.base.status().mode, Mode::kEngaged);
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_EQ(r.base.status().setpoint[i], g.neutral[i]);
  // ...follows once the stream is live again, faded in...
  for (int k = 0; k < 3000; ++k) {
    if (k % 2 == 0) r.base.command({away, r.t});
    r.tick();
  }
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(r.base.status().setpoint[i], away[i], 1e-6);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
  // ...and a stream that stops while following faults it.
  for (int k = 0; k < 100; ++k) r.tick();
  EXPECT_EQ(r.base.status().fault, "actuator commands stopped");
}

TEST(MotionBase, EmergencyStopDuringEngagingSettlesWithoutAStep) {
  const Geometry g = testing::default_geometry();
  Rig r(g, park_lengths(g));
  r.base.engage();
  for (int k = 0; k < 700; ++k) r.tick();  // mid-profile, moving up
  r.base.emergency_stop();
  EXPECT_EQ(r.base.status().mode, Mode::kSettling);
  ASSERT_TRUE(r.run_until(Mode::kParked, 60000));
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

// An emergency stop is latched: shown as such after the base parked, no engage until a reset,
// and no reset while it still settles. A park is not latched; nor is the local stop input's.
TEST(MotionBase, AnEmergencyStopIsLatchedUntilReset) {
  const Geometry g = testing::default_geometry();
  Rig r(g, g.neutral);
  r.engage_at_neutral();
  follow_for(r, 1.0);
  r.base.emergency_stop();
  EXPECT_TRUE(r.base.status().emergency);
  std::string why;
  EXPECT_FALSE(r.base.reset_fault(&why));
  EXPECT_EQ(why, "still settling");
  ASSERT_TRUE(r.run_until(Mode::kParked, 60000));
  EXPECT_TRUE(r.base.status().emergency);
  EXPECT_FALSE(r.base.engage(&why));
  EXPECT_EQ(why, "emergency stop latched: reset first");
  EXPECT_EQ(r.base.status().mode, Mode::kParked);
  EXPECT_TRUE(r.base.reset_fault());
  EXPECT_FALSE(r.base.status().emergency);
  EXPECT_TRUE(r.base.engage());
  ASSERT_TRUE(r.run_until(Mode::kEngaged, 60000));
  r.base.park();
  ASSERT_TRUE(r.run_until(Mode::kParked, 60000));
  EXPECT_FALSE(r.base.status().emergency);
  EXPECT_TRUE(r.base.engage());
  r.base.emergency_stop(/*latch=*/false);
  EXPECT_FALSE(r.base.status().emergency);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

}  // namespace
}  // namespace motioncue::platform
