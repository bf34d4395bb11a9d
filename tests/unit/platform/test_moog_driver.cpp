// The MOOG 6DOF2000E driver under MotionBase, against the emulator as its link (no network):
// the sequence under every response, faults mid-engage, a silent base, bad responses, the
// emergency stop, a base found engaged, the frame rate, and a randomised run of every request
// at every moment with the frames and the setpoints checked every tick.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>
#include <random>
#include <vector>

#include "base_rig.hpp"
#include "motioncue/platform/moog_driver.hpp"

namespace motioncue::platform {
namespace {

using testing::kServoDt;

Geometry moog_geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml");
}

moog::Emulator::Options quick_base() {
  moog::Emulator::Options o;
  o.engage_s = 2;
  o.park_s = 1;
  return o;
}

// The emulator on the other end of the link: each frame sent is taken at the rig's time and
// answered at once (the answer read on the next tick); the rig steps the emulator's clock every
// tick. `dead` drops both ways; `tamper` changes an answer on its way.
struct EmulatedBase final : DatagramLink {
  explicit EmulatedBase(const moog::Emulator::Options& o) : emu(o) {}
  bool send(const std::uint8_t* d, std::size_t n) override {
    if (dead) return true;
    const auto c = moog::decode_command(d, n);
    if (c) sent.push_back(*c);
    emu.receive(d, n, t);
    const auto r = moog::encode(emu.step(t));
    std::vector<std::uint8_t> v(r.begin(), r.end());
    if (tamper) tamper(v);
    if (!v.empty()) inbox.push_back(v);
    return true;
  }
  long receive(std::uint8_t* buf, std::size_t cap) override {
    if (inbox.empty()) return -1;
    const std::vector<std::uint8_t> v = inbox.front();
    inbox.pop_front();
    std::copy_n(v.begin(), std::min(cap, v.size()), buf);
    return static_cast<long>(v.size());
  }
  std::size_t count(moog::Command w, std::size_t from = 0) const {
    std::size_t n = 0;
    for (std::size_t i = from; i < sent.size(); ++i) n += sent[i].word == w;
    return n;
  }
  moog::Emulator emu;
  double t = 0;
  bool dead = false;
  std::function<void(std::vector<std::uint8_t>&)> tamper;
  std::deque<std::vector<std::uint8_t>> inbox;
  std::vector<moog::CommandPacket> sent;
};

struct MoogRig {
  explicit MoogRig(const moog::Emulator::Options& o = quick_base())
      : g(moog_geometry()), link(o), driver(g, link), base(g, driver) {}
  const BaseStatus& tick() {
    link.t += kServoDt;
    link.emu.step(link.t);  // the base's own clock (its watchdog) runs, whatever reaches it
    const BaseStatus& s = base.step(kServoDt);
    for (double x : s.setpoint)
      if (!(x >= g.min_length && x <= g.max_length)) ++bad_setpoints;
    return s;
  }
  bool run_until(Mode m, double seconds) {
    for (int k = 0; k < seconds / kServoDt && base.status().mode != m; ++k) tick();
    return base.status().mode == m;
  }
  void run(double seconds, const std::function<void(double)>& each = nullptr) {
    for (int k = 0; k < seconds / kServoDt; ++k) {
      if (each) each(link.t);
      tick();
    }
  }
  // A fresh actuator command every other tick, from a pose `at(t)`.
  void command_pose(const Pose& p) { base.command({inverse_kinematics(g, p), link.t, false, 1}); }
  Geometry g;
  EmulatedBase link;
  MoogDriver driver;
  MotionBase base;
  int bad_setpoints = 0;
};

Pose surge_sine(double t) {
  Pose p;
  p.S.x() = 0.1 * std::sin(2 * t);
  p.beta.x() = 0.1 * std::sin(1.3 * t);
  return p;
}

TEST(MoogDriver, EngagesOnTheBasesOwnSequenceFollowsAndParks) {
  MoogRig r(moog::Emulator::Options{});  // the base's engage of 11 s, as MCIS measured
  r.run(0.2);
  EXPECT_EQ(r.link.sent.front().word, moog::Command::kDofMode) << "comms first, in DOF mode";
  EXPECT_EQ(r.driver.phase(), MoogDriver::Phase::kParked);
  EXPECT_EQ(r.base.status().feedback.motion, DriverMotion::kParked);
  ASSERT_TRUE(r.base.engage());
  r.run(10.0);
  EXPECT_EQ(r.base.status().mode, Mode::kEngaging) << "waits while the base rises on its own";
  EXPECT_EQ(r.link.emu.state(), moog::State::kStandby);
  EXPECT_GT(r.link.count(moog::Command::kStart), 590u) << "START until it is engaged";
  EXPECT_EQ(r.link.count(moog::Command::kEngage), 0u);
  const std::size_t rose = r.link.sent.size();
  ASSERT_TRUE(r.run_until(Mode::kEngaged, 5));
  EXPECT_EQ(r.base.status().feedback.motion, DriverMotion::kFollows);
  // The first frames start where the base is.
  const auto first = std::find_if(
      r.link.sent.begin() + static_cast<long>(rose), r.link.sent.end(),
      [](const moog::CommandPacket& c) { return c.word == moog::Command::kNewPosition; });
  ASSERT_NE(first, r.link.sent.end());
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_NEAR(first->value[k], moog::Envelope{}.neutral[k], 0.005) << "DOF " << k;
  // Fly: the base follows the chain's pose, as DOF values.
  const std::size_t flying = r.link.sent.size();
  r.run(6, [&](double t) {
    if (std::lround(t / kServoDt) % 2 == 0) r.command_pose(surge_sine(t));
  });
  ASSERT_EQ(r.base.status().mode, Mode::kEngaged) << r.base.status().fault;
  const Pose want = surge_sine(r.link.t);
  EXPECT_NEAR(r.link.emu.position()[3], want.S.x(), 0.02) << "surge followed";
  EXPECT_NEAR(r.link.emu.position()[0], want.beta.x(), 0.02) << "roll followed";
  EXPECT_NEAR(r.link.emu.position()[2], -0.2286, 0.005) << "heave at the base's neutral";
  // Every frame while flying: NEW_POSITION, inside the envelope, no step between frames.
  double largest_step = 0;
  for (std::size_t i = flying + 1; i < r.link.sent.size(); ++i) {
    ASSERT_EQ(r.link.sent[i].word, moog::Command::kNewPosition);
    EXPECT_TRUE(moog::Envelope{}.inside(r.link.sent[i].value));
    for (std::size_t k = 0; k < 6; ++k)
      largest_step = std::max(
          largest_step,
          std::abs(static_cast<double>(r.link.sent[i].value[k] - r.link.sent[i - 1].value[k])));
  }
  EXPECT_LT(largest_step, 0.01) << "m or rad per frame: the base's range check is 0.05";
  ASSERT_TRUE(r.base.park());
  ASSERT_TRUE(r.run_until(Mode::kParked, 20)) << r.base.status().fault;
  EXPECT_GT(r.link.count(moog::Command::kPark), 0u);
  EXPECT_EQ(r.link.emu.state(), moog::State::kIdle) << "parked by the base itself";
  EXPECT_EQ(r.link.emu.faults(), 0u) << moog::fault_names(r.link.emu.faults());
  EXPECT_EQ(r.driver.counts().envelope_clamps, 0u);
  EXPECT_EQ(r.bad_setpoints, 0);
}

TEST(MoogDriver, SendsAtTheBasesRateOnTheServosTime) {
  MoogRig r;
  r.run(10);
  const auto frames = r.driver.counts().frames;
  EXPECT_GE(frames, 599u);
  EXPECT_LE(frames, 601u);
}

TEST(MoogDriver, AFaultMidEngageSettlesTheBaseAndAResetClearsIt) {
  MoogRig r;
  r.run(0.2);
  ASSERT_TRUE(r.base.engage());
  r.run(1.0);
  ASSERT_EQ(r.link.emu.state(), moog::State::kStandby);
  r.link.emu.inject(moog::kFaultEstop);
  r.run(0.1);
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  EXPECT_EQ(r.base.status().fault, "base fault: ESTOP (FAULT2)");
  std::string why;
  EXPECT_FALSE(r.base.engage(&why));
  EXPECT_GT(r.link.count(moog::Command::kPark), 0u) << "a base that faulted is parked";
  r.run(3);
  ASSERT_TRUE(r.base.reset_fault(&why)) << why;
  r.run(0.5);
  EXPECT_GT(r.link.count(moog::Command::kReset), 0u);
  EXPECT_EQ(r.link.emu.faults(), 0u) << "RESET clears the base's latched faults";
  EXPECT_TRUE(r.base.status().feedback.healthy) << r.base.status().feedback.fault;
  ASSERT_TRUE(r.base.engage(&why)) << why;
  EXPECT_TRUE(r.run_until(Mode::kEngaged, 5));
}

TEST(MoogDriver, ASilentBaseFaultsWithinTheBoundAndIsParkedWhenItAnswersAgain) {
  MoogRig r;
  r.run(0.2);
  ASSERT_TRUE(r.base.engage());
  ASSERT_TRUE(r.run_until(Mode::kEngaged, 5));
  r.link.dead = true;
  const double went = r.link.t;
  ASSERT_TRUE(r.run_until(Mode::kFault, 1));
  EXPECT_LE(r.link.t - went, 0.25 + 1.0 / 60 + 2 * kServoDt) << "within the silence bound";
  EXPECT_EQ(r.base.status().fault, "base silent: no valid response for 0.25 s");
  r.run(2);
  EXPECT_EQ(r.base.status().mode, Mode::kFault);
  std::string why;
  EXPECT_FALSE(r.base.reset_fault(&why)) << "not while the base may still be up";
  r.link.dead = false;  // it answers again: its watchdog faulted it meanwhile
  r.run(3);
  EXPECT_EQ(r.link.emu.state(), moog::State::kIdle);
  EXPECT_EQ(r.driver.phase(), MoogDriver::Phase::kParked);
  EXPECT_TRUE(r.base.reset_fault(&why)) << why;
  r.run(0.5);
  EXPECT_TRUE(r.base.status().feedback.healthy) << r.base.status().feedback.fault;
}

TEST(MoogDriver, ResponsesThatCannotBeTrustedAreRefusedCountedAndSettleTheBase) {
  MoogRig r;
  r.run(0.2);
  ASSERT_TRUE(r.base.engage());
  ASSERT_TRUE(r.run_until(Mode::kEngaged, 5));
  int kind = 0;
  r.link.tamper = [&kind](std::vector<std::uint8_t>& v) {
    switch (kind++ % 5) {
      case 0:
        v.resize(39);  // wrong size
        break;
      case 1:
        v.push_back(0);
        break;
      case 2:
        v[12] = 0x7f, v[13] = 0xc0;  // roll: a NaN
        break;
      case 3:
        v[11] = 0x01;  // IDLE, from ENGAGED: a jump the base does not make
        break;
      case 4:
        v[16] = 0x47;  // pitch: 1e5 rad
        break;
    }
  };
  ASSERT_TRUE(r.run_until(Mode::kFault, 1));
  EXPECT_EQ(r.base.status().fault, "base silent: no valid response for 0.25 s");
  const auto& c = r.driver.counts();
  EXPECT_GT(c.wrong_size, 0u);
  EXPECT_GT(c.undecodable, 0u);
  EXPECT_GT(c.state_jumps, 0u);
  EXPECT_GT(c.implausible, 0u);
  EXPECT_EQ(r.bad_setpoints, 0);
}

TEST(MoogDriver, TheEmergencyStopParksTheBaseAtOnce) {
  MoogRig r;
  r.run(0.2);
  ASSERT_TRUE(r.base.engage());
  ASSERT_TRUE(r.run_until(Mode::kEngaged, 5));
  r.run(1, [&](double t) { r.command_pose(surge_sine(t)); });
  const std::size_t at = r.link.sent.size();
  r.base.emergency_stop();
  r.run(0.02);
  EXPECT_EQ(r.link.sent.back().word, moog::Command::kPark) << "PARK on the next frame";
  EXPECT_EQ(r.link.count(moog::Command::kNewPosition, at), 0u);
  ASSERT_TRUE(r.run_until(Mode::kParked, 10));
  EXPECT_EQ(r.link.emu.state(), moog::State::kIdle);
  EXPECT_TRUE(r.base.status().emergency) << "latched";
}

TEST(MoogDriver, ABaseFoundEngagedIsParkedBeforeAnything) {
  moog::Emulator::Options o = quick_base();
  EmulatedBase up(o);
  moog::CommandPacket start;
  start.word = moog::Command::kStart;
  for (up.t = 0; up.t < 3; up.t += 1.0 / 60) {
    const auto d = moog::encode(start);
    up.send(d.data(), d.size());
  }
  ASSERT_EQ(up.emu.state(), moog::State::kEngaged);
  const Geometry g = moog_geometry();
  MoogDriver driver(g, up);
  MotionBase base(g, driver);
  for (int k = 0; k < 100; ++k) up.t += kServoDt, base.step(kServoDt);
  EXPECT_EQ(driver.phase(), MoogDriver::Phase::kParking);
  std::string why;
  EXPECT_FALSE(base.engage(&why));
  EXPECT_EQ(why, "the base is still moving on its own");
  for (int k = 0; k < 3000; ++k) up.t += kServoDt, base.step(kServoDt);
  EXPECT_EQ(up.emu.state(), moog::State::kIdle);
  EXPECT_TRUE(base.engage(&why)) << why;
}

TEST(MoogDriver, DofValuesAndPosesAreOneAnothersInverse) {
  const Geometry g = moog_geometry();
  EmulatedBase link(quick_base());
  MoogDriver d(g, link);
  Pose p;
  p.S = Vec3(0.1, -0.05, 0.03);
  p.beta = Vec3(0.2, -0.1, 0.3);
  const auto v = d.dof_of(p);
  EXPECT_FLOAT_EQ(v[0], 0.2f);             // roll
  EXPECT_FLOAT_EQ(v[1], -0.1f);            // pitch
  EXPECT_FLOAT_EQ(v[2], 0.03f - 0.2286f);  // heave, positive down, about neutral
  EXPECT_FLOAT_EQ(v[3], 0.1f);             // surge
  EXPECT_FLOAT_EQ(v[4], 0.3f);             // yaw
  EXPECT_FLOAT_EQ(v[5], -0.05f);           // lateral
  const Pose back = d.pose_of(v);
  EXPECT_NEAR((back.S - p.S).norm(), 0, 1e-6);
  EXPECT_NEAR((back.beta - p.beta).norm(), 0, 1e-6);
}

// Every request at random moments, the base faulting, falling silent, answering garbage and
// coming back: every tick the setpoint is finite and inside the stroke, every frame finite, and
// every NEW_POSITION inside the envelope; ENGAGED only while the base follows; the base draws
// CMD_RANGE or ENVELOPE never.
TEST(MoogDriverProperty, EveryRequestAtEveryMomentKeepsTheFramesInsideTheEnvelope) {
  std::mt19937 rng(20261221);
  long ticks_in[5] = {};  // by mode: every mode is visited, ENGAGED for long
  for (int run = 0; run < 16; ++run) {
    moog::Emulator::Options o = quick_base();
    o.engage_s = 4;  // longer than MotionBase's own profile to neutral (2.5 s)
    MoogRig r(o);
    // Each tick: an engage or a reset now and then (every 0.5 s on average), and one of the
    // rest (park, emergency stop, a fault the base finds, silence, garbage) every 1.4 s.
    std::uniform_int_distribution<int> what(0, 9999);
    bool garbage = false;
    r.link.tamper = [&](std::vector<std::uint8_t>& v) {
      if (garbage) v[11] = static_cast<std::uint8_t>(rng());
    };
    int engaged_not_following = 0, range_faults = 0;
    DriverMotion before = r.base.status().feedback.motion;
    for (int k = 0; k < 60000; ++k) {
      const int w = what(rng);
      if (w < 10) {
        r.base.engage();
      } else if (w < 20) {
        r.base.reset_fault();
      } else if (w < 22) {
        r.base.park();
      } else if (w < 23) {
        r.base.emergency_stop(rng() % 2 == 0);
      } else if (w < 24) {
        r.link.emu.inject(moog::kFaultAmplifier);
      } else if (w < 26) {
        r.link.dead = !r.link.dead;
      } else if (w < 27) {
        garbage = !garbage;
      } else if (w < 60 && (r.link.dead || garbage)) {
        r.link.dead = garbage = false;  // neither lasts long
      }
      if (k % 2 == 0) r.command_pose(surge_sine(r.link.t));
      const BaseStatus& s = r.tick();
      // ENGAGED in a tick that began with a base not following (one tick to see it is allowed).
      if (s.mode == Mode::kEngaged && before != DriverMotion::kFollows) ++engaged_not_following;
      before = s.feedback.motion;
      ++ticks_in[static_cast<int>(s.mode)];
      if (r.link.emu.faults() & (moog::kFaultCmdRange | moog::kFaultEnvelope)) ++range_faults;
    }
    EXPECT_EQ(r.bad_setpoints, 0) << "run " << run;
    EXPECT_EQ(engaged_not_following, 0) << "run " << run;
    for (const auto& f : r.link.sent) {
      for (float v : f.value) ASSERT_TRUE(std::isfinite(v));
      if (f.word == moog::Command::kNewPosition) {
        ASSERT_TRUE(moog::Envelope{}.inside(f.value)) << "run " << run;
      }
    }
    EXPECT_EQ(range_faults, 0) << "run " << run << ": ticks with CMD_RANGE or ENVELOPE latched";
  }
}

}  // namespace
}  // namespace motioncue::platform
