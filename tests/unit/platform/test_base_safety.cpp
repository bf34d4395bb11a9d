// Property tests of the motion base's safety: whatever it is commanded and whenever it is
// stopped, every actuator comes to rest inside the stroke within the speed, acceleration and
// jerk limits, and nothing non-finite or out of the stroke is ever written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "base_rig.hpp"
#include "motioncue/platform/actuator_limiter.hpp"

namespace motioncue::platform {
namespace {

using testing::kCmdDt;
using testing::kServoDt;
using testing::Rig;

enum class Stop { kEmergency, kPark, kNonFinite, kLostStream, kFlagged };
constexpr Stop kStops[] = {Stop::kEmergency, Stop::kPark, Stop::kNonFinite, Stop::kLostStream,
                           Stop::kFlagged};
const char* stop_name(Stop s) {
  switch (s) {
    case Stop::kEmergency:
      return "emergency stop";
    case Stop::kPark:
      return "park";
    case Stop::kNonFinite:
      return "non-finite command";
    case Stop::kLostStream:
      return "lost stream";
    case Stop::kFlagged:
      return "command flagged faulty";
  }
  return "?";
}

// The chain below the washout: raw lengths -> the actuator block's limiter at 500 Hz -> the base
// at 1 kHz -> the simulated servos. A stop either is a motion command or is what the stream does.
class Chain {
 public:
  explicit Chain(const Geometry& g, const Lengths& start = {}) : rig(g, start), lim(g) {}
  // One servo tick; on command ticks the limiter steps raw and the base takes its output.
  void tick(const Lengths& raw) {
    if (ticks_ % 2 == 0 && sending) {
      const ActuatorCommand& c = lim.step(raw, kCmdDt);
      rig.base.command({bad ? nan_lengths() : c.length, rig.t, flagged || c.fault});
    }
    rig.tick();
    ++ticks_;
  }
  void stop(Stop s) {
    switch (s) {
      case Stop::kEmergency:
        rig.base.emergency_stop();
        break;
      case Stop::kPark:
        rig.base.park();
        break;
      case Stop::kNonFinite:
        bad = true;
        break;
      case Stop::kLostStream:
        sending = false;
        break;
      case Stop::kFlagged:
        flagged = true;
        break;
    }
  }
  bool moving_mode() const {
    const Mode m = rig.base.status().mode;
    return m == Mode::kEngaged || m == Mode::kEngaging;
  }
  static Lengths nan_lengths() {
    Lengths l;
    l.fill(std::nan(""));
    return l;
  }
  Rig rig;
  ActuatorLimiter lim;
  bool sending = true, bad = false, flagged = false;

 private:
  long ticks_ = 0;
};

Lengths uniform(const Geometry& g, double offset) {
  Lengths l = g.neutral;
  for (double& x : l) x += offset;
  return l;
}

// Issue 9's worst case: every raw length runs out past the stroke at 0.8 m/s, and the base is
// stopped, by each kind of stop, at every 2 ms of the run-out. Each stop is judged until the
// base has braked to rest: no end touched (setpoint or measured), every limit kept every tick.
TEST(BaseSafety, StopsDuringARunOutPastTheStrokeNeverTouchAnEnd) {
  const Geometry g = testing::default_geometry();
  int judged = 0, touched = 0;
  double min_clear = 1e9, min_measured_clear = 1e9, peak_v = 0, peak_a = 0, peak_j = 0;
  std::string first;
  for (const double dir : {+1.0, -1.0}) {
    for (const Stop stop : kStops) {
      for (int stop_tick = 0; stop_tick <= 400; stop_tick += 2) {
        Chain c(g, g.neutral);
        c.rig.engage_at_neutral();
        for (int k = 0; k < 1200; ++k) c.tick(g.neutral);  // past the fade-in
        double run = 0;                                    // m: how far the raw length ran
        for (int k = 0; k < stop_tick; ++k) {
          run += 0.8 * kServoDt;
          c.tick(uniform(g, dir * run));
        }
        c.stop(stop);
        c.rig.mon.reset_peaks();
        for (int k = 0; k < 2000 && (c.moving_mode() || !c.rig.mon.at_rest()); ++k) {
          run += 0.8 * kServoDt;
          c.tick(uniform(g, dir * run));
        }
        ++judged;
        EXPECT_FALSE(c.moving_mode()) << stop_name(stop) << " did not stop the base";
        if (c.rig.mon.violations() > 0) {
          ++touched;
          if (first.empty())
            first = std::string(stop_name(stop)) + " at " + std::to_string(stop_tick) +
                    " ms: " + c.rig.mon.first_violation();
        }
        min_clear = std::min(min_clear, c.rig.mon.clearance());
        min_measured_clear = std::min(min_measured_clear, c.rig.mon.measured_clearance());
        peak_v = std::max(peak_v, c.rig.mon.peak_speed());
        peak_a = std::max(peak_a, c.rig.mon.peak_acceleration());
        peak_j = std::max(peak_j, c.rig.mon.peak_jerk());
      }
    }
  }
  std::printf(
      "run-out sweep: %d stops judged, %d touched an end or broke a limit; least clearance "
      "%.1f um (setpoint), %.1f um (measured); after the stops peak speed %.3f m/s, "
      "acceleration %.2f m/s^2, jerk %.1f m/s^3\n",
      judged, touched, 1e6 * min_clear, 1e6 * min_measured_clear, peak_v, peak_a, peak_j);
  EXPECT_EQ(touched, 0) << first;
  EXPECT_GT(min_clear, 0.0);
  EXPECT_LE(peak_v, g.max_velocity * (1 + 1e-9));
  EXPECT_LE(peak_a, g.max_acceleration * (1 + 1e-6));
}

// Random violent commands (jumps anywhere in and beyond the stroke, fast ramps), soft-limited
// by the actuator block, and random mode changes and stream faults at random ticks. Every tick
// is checked; every run ends with a stop that must bring the base to park.
TEST(BaseSafety, RandomCommandsAndModeChangesAtAnyTickKeepEveryLimit) {
  Geometry g = testing::default_geometry();
  // Reach violent states quickly, and settle to park within a second (the fade and the gentle
  // profiles are tested elsewhere): each run ends parked.
  g.profile.engage_fade = 0.05;
  g.profile.max_velocity = 0.4;
  g.profile.max_acceleration = 4;
  g.profile.max_jerk = 80;
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> u(0, 1);
  const double span = g.max_length - g.min_length;
  int runs = 0, failed = 0, stops = 0;
  std::uint64_t refused = 0;  // what the actuator block sent is never refused as a jump or no pose
  std::string first;
  for (; runs < 1500; ++runs) {
    Chain c(g, g.neutral);
    c.rig.engage_at_neutral();
    Lengths raw = g.neutral, vel{};
    const int ticks = 200 + static_cast<int>(u(rng) * 1500);
    for (int k = 0; k < ticks; ++k) {
      for (std::size_t i = 0; i < kNumActuators; ++i) {
        if (u(rng) < 0.004) raw[i] = g.min_length - 0.1 + u(rng) * (span + 0.2);  // a jump
        if (u(rng) < 0.01) vel[i] = (u(rng) - 0.5) * 4.0;                         // a ramp
        raw[i] += vel[i] * kServoDt;
      }
      if (u(rng) < 0.003) {  // a mode change or a stream fault at this tick
        switch (static_cast<int>(u(rng) * 8)) {
          case 0:
            c.rig.base.engage();
            break;
          case 1:
            c.rig.base.reset_fault();
            break;
          case 2:
            c.sending = !c.sending;
            break;
          case 3:
            c.bad = !c.bad;
            break;
          case 4:
            c.flagged = !c.flagged;
            break;
          default:
            c.stop(kStops[static_cast<int>(u(rng) * 2)]);
            ++stops;
        }
      }
      c.tick(raw);
    }
    // (A lost stream before the base follows leaves it holding neutral, waiting: so the last
    // stop is a motion command; lost streams while following are swept above.)
    c.stop(static_cast<int>(u(rng) * 2) == 0 ? Stop::kEmergency : Stop::kPark);
    auto parked = [&] {
      return !c.moving_mode() && c.rig.base.status().setpoint == park_lengths(g);
    };
    for (int k = 0; k < 5000 && !parked(); ++k) c.tick(raw);
    refused += c.rig.base.status().jump_commands + c.rig.base.status().unformed_commands;
    if (c.rig.mon.violations() > 0 || !parked()) {
      if (failed < 8) std::printf("  %d: %s\n", runs, c.rig.mon.first_violation().c_str());
      if (failed++ == 0)
        first = "run " + std::to_string(runs) + ": " +
                (c.rig.mon.violations() > 0
                     ? c.rig.mon.first_violation()
                     : std::string("not parked, ") + mode_name(c.rig.base.status().mode));
    }
  }
  std::printf("random runs: %d runs, %d mode changes and stops inside them, %d failed\n", runs,
              stops, failed);
  EXPECT_EQ(failed, 0) << first;
  EXPECT_EQ(refused, 0u);
}

// A command waiting 5 cm off neutral when the base reaches ENGAGED is faded in: the setpoint's
// acceleration and jerk stay at those of the fade, not of a catch-up.
TEST(BaseSafety, EnteringEngagedFadesAWaitingCommandIn) {
  const Geometry g = testing::default_geometry();
  Rig r(g, park_lengths(g));
  Pose p;
  p.S = Vec3(0, 0, -0.05);  // 5 cm up: every actuator about 4 cm longer
  const Lengths waiting = inverse_kinematics(g, p);
  double d = 0;
  for (std::size_t i = 0; i < kNumActuators; ++i)
    d = std::max(d, std::abs(waiting[i] - g.neutral[i]));
  r.base.engage();
  for (int k = 0; k < 30000 && r.base.status().mode != Mode::kEngaged; ++k) {
    if (k % 2 == 0) r.base.command({waiting, r.t});
    r.tick();
  }
  ASSERT_EQ(r.base.status().mode, Mode::kEngaged);
  r.mon.reset_peaks();
  for (int k = 0; k < 3000; ++k) {
    if (k % 2 == 0) r.base.command({waiting, r.t});
    r.tick();
  }
  const double T = g.profile.engage_fade;
  // The quintic fade: peak acceleration 5.77 d / T^2, jerk 60 d / T^3.
  EXPECT_LE(r.mon.peak_acceleration(), 1.2 * 5.7735 * d / (T * T));
  EXPECT_LE(r.mon.peak_jerk(), 1.2 * 60 * d / (T * T * T));
  for (std::size_t i = 0; i < kNumActuators; ++i)
    EXPECT_NEAR(r.base.status().setpoint[i], waiting[i], 1e-6);
  EXPECT_EQ(r.mon.violations(), 0) << r.mon.first_violation();
}

// A smooth pose at 500 Hz into the 1 kHz servo: the setpoint's acceleration stays within a small
// factor of the command's (the old tracker chattered at +-a_max on the command staircase).
TEST(BaseSafety, ASmoothCommandAt500HzDoesNotMakeTheServoReferenceChatter) {
  const Geometry g = testing::default_geometry();
  for (const bool jitter : {false, true}) {
    Chain c(g, g.neutral);
    c.rig.engage_at_neutral();
    std::mt19937 rng(7);
    Lengths prev{}, prev2{};
    double cmd_peak_a = 0;
    long n = 0;
    auto raw_at = [&](double t) {
      Pose p;
      p.S = Vec3(0.08 * std::sin(2.1 * t), 0.06 * std::sin(1.7 * t), 0.04 * std::sin(3.0 * t));
      p.beta = Vec3(0.08 * std::sin(1.3 * t), 0.06 * std::sin(2.3 * t), 0.05 * std::sin(0.9 * t));
      return inverse_kinematics(g, p);
    };
    for (int k = 0; k < 6000; ++k) {
      // With jitter a command now and then is taken a tick late (as the service's loop does).
      const bool late = jitter && k % 2 == 0 && rng() % 5 == 0;
      if (k % 2 == 0 && !late) {
        const Lengths l = c.lim.step(raw_at(c.rig.t), kCmdDt).length;
        c.rig.base.command({l, c.rig.t});
        if (n >= 2 && k > 2000)
          for (std::size_t i = 0; i < kNumActuators; ++i)
            cmd_peak_a =
                std::max(cmd_peak_a, std::abs(l[i] - 2 * prev[i] + prev2[i]) / (kCmdDt * kCmdDt));
        prev2 = prev;
        prev = l;
        ++n;
      } else if (late) {
        c.rig.tick();  // the command comes one tick later, stamped with its own time
        const Lengths l = c.lim.step(raw_at(c.rig.t - kServoDt), kCmdDt).length;
        c.rig.base.command({l, c.rig.t - kServoDt});
        prev2 = prev;
        prev = l;
        ++n;
        ++k;
      }
      if (k == 2000) c.rig.mon.reset_peaks();  // judged after the fade-in
      c.rig.tick();
    }
    EXPECT_GT(cmd_peak_a, 0.3) << "the test motion is not demanding enough";
    EXPECT_LE(c.rig.mon.peak_acceleration(), 1.15 * cmd_peak_a + 0.05)
        << (jitter ? "with" : "without") << " jitter; the command's peak " << cmd_peak_a;
    EXPECT_EQ(c.rig.mon.violations(), 0) << c.rig.mon.first_violation();
    std::printf(
        "500 Hz into 1 kHz %s jitter: command peak acceleration %.2f m/s^2, setpoint %.2f\n",
        jitter ? "with" : "without", cmd_peak_a, c.rig.mon.peak_acceleration());
  }
}

// Whatever dt it is given (NaN, infinite, zero, negative, absurdly small or large), the base
// never writes a non-finite or out-of-stroke setpoint, counts the refused steps, and a refused
// step while moving faults the base, which then settles on valid steps.
TEST(BaseSafety, AnyDtNeverWritesANonFiniteOrOutOfStrokeSetpoint) {
  const Geometry g = testing::default_geometry();
  const double bad_dts[] = {std::nan(""), INFINITY, -INFINITY, 0.0,   -0.001,
                            1e-9,         1e-5,     1.0,       1e300, -1e300};
  std::mt19937 rng(3);
  for (const double bad : bad_dts) {
    SimulatedDriver drv(g, g.neutral);
    MotionBase base(g, drv);
    base.engage();
    double t = 0;
    for (int k = 0; k < 3000; ++k) {
      Pose p;
      p.S = Vec3(0.1 * std::sin(3 * t), 0, 0);
      if (k % 2 == 0) base.command({inverse_kinematics(g, p), t});
      const bool refuse = k > 1500 && rng() % 50 == 0;
      const BaseStatus& s = base.step(refuse ? bad : kServoDt);
      t += kServoDt;
      for (std::size_t i = 0; i < kNumActuators; ++i) {
        ASSERT_TRUE(std::isfinite(s.setpoint[i])) << "dt " << bad;
        ASSERT_GE(s.setpoint[i], g.min_length);
        ASSERT_LE(s.setpoint[i], g.max_length);
        ASSERT_TRUE(std::isfinite(s.feedback.length[i])) << "dt " << bad;
      }
    }
    EXPECT_GT(base.status().invalid_steps, 0u) << "dt " << bad;
    EXPECT_EQ(base.status().mode, Mode::kFault) << "dt " << bad;
    // A step longer than the watchdog is the servo loop itself held up (a stall).
    EXPECT_EQ(base.status().fault,
              bad > g.command_timeout ? "servo loop stalled" : "invalid servo step");
    EXPECT_EQ(base.status().clamps, 0u);
  }
}

// The cheap bound says "clearly viable" only where the brake itself stays inside: checked on
// random states over the whole range of speed and acceleration, and most of the stroke.
TEST(BaseSafety, TheCheapBrakeBoundIsConservative) {
  const Geometry g = testing::default_geometry();
  ReferenceLimits lim{g.max_velocity, g.max_acceleration, g.profile.brake_jerk, g.min_length,
                      g.max_length};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int clear = 0;
  for (int n = 0; n < 200000; ++n) {
    RefState s{0.5 * (lim.lo + lim.hi) + u(rng) * 0.5 * (lim.hi - lim.lo),
               u(rng) * lim.max_velocity, u(rng) * lim.max_acceleration};
    if (!brake_clearly_viable(s, lim, kServoDt)) continue;
    ++clear;
    double x = s.x, v = s.v, a = s.a;
    bool rest = false;
    for (int k = 0; k < 100000 && !rest; ++k) {
      rest = brake_step(x, v, a, lim.max_acceleration, lim.jerk, kServoDt);
      ASSERT_GE(x, lim.lo) << n;
      ASSERT_LE(x, lim.hi) << n;
      ASSERT_LE(std::abs(v), lim.max_velocity) << n;
    }
    ASSERT_TRUE(rest);
  }
  EXPECT_GT(clear, 50000);  // and it answers most states, so the brake rarely has to be run
}

}  // namespace
}  // namespace motioncue::platform
