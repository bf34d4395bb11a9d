// The platform's servo core: one actuator-command stream at a time, the answer ledger (a command
// sent again is answered again, not carried out again), unknown kinds refused, the local stop
// first; and a randomised run that tries every motion command and the stop at every tick with
// the base's limits checked every tick.
#include "motioncue/stages/platform_servo.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "motioncue/config/geometry_yaml.hpp"

namespace motioncue::stages {
namespace {

using platform::Mode;
constexpr double kDt = 0.001;

platform::Geometry geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

WriterGuid writer(std::uint8_t n) {
  WriterGuid w{};
  w[0] = n;
  w[15] = 1;
  return w;
}

TEST(CommandArbiter, FollowsOneWriterWhileItIsLiveAndItsSequenceOnly) {
  CommandArbiter a(50'000'000);  // 50 ms
  using V = CommandArbiter::Verdict;
  EXPECT_EQ(a.offer(writer(1), 1, 1'000'000), V::kTaken);
  EXPECT_EQ(a.offer(writer(2), 1, 2'000'000), V::kForeign) << "a second writer while it is live";
  EXPECT_EQ(a.offer(writer(1), 2, 3'000'000), V::kTaken);
  EXPECT_EQ(a.offer(writer(1), 2, 4'000'000), V::kOutOfSequence) << "a repeat";
  EXPECT_EQ(a.offer(writer(1), 1, 5'000'000), V::kOutOfSequence) << "gone back";
  EXPECT_EQ(a.offer(writer(1), 6, 6'000'000), V::kTaken);
  EXPECT_EQ(a.lost(), 3u) << "3, 4 and 5 were lost";
  EXPECT_EQ(a.offer(writer(2), 1, 56'000'001), V::kTaken) << "the live writer fell silent";
  EXPECT_EQ(a.offer(writer(1), 7, 57'000'000), V::kForeign);
  EXPECT_EQ(a.foreign(), 2u);
  EXPECT_EQ(a.out_of_sequence(), 2u);
}

class Servo : public ::testing::Test {
 protected:
  Servo() : g_(geometry()), driver_(g_, platform::park_lengths(g_)), servo_(g_, driver_) {}
  // Ticks until the base is in `mode` (at most `limit` ticks), feeding neutral commands.
  bool run_until(Mode mode, int limit = 20000) {
    for (int k = 0; k < limit; ++k) {
      tick(false);
      if (servo_.base().status().mode == mode) return true;
    }
    return false;
  }
  void tick(bool pressed) {
    servo_.begin_tick();
    servo_.local_stop(pressed);
    t_ += kDt;
    servo_.command({g_.neutral, t_, false, 1});
    servo_.step(kDt);
  }
  MotionAnswer send(std::uint8_t w, std::uint64_t id, int kind) {
    return servo_.motion({writer(w), id, kind});
  }
  // A command in a tick of its own (the ledger's age is in ticks).
  MotionAnswer send_next(std::uint8_t w, std::uint64_t id, int kind) {
    servo_.begin_tick();
    return send(w, id, kind);
  }
  platform::Geometry g_;
  platform::SimulatedDriver driver_;
  PlatformServo servo_;
  double t_ = 0;
};

constexpr int kEngage = static_cast<int>(MotionKind::kEngage);
constexpr int kPark = static_cast<int>(MotionKind::kPark);
constexpr int kStop = static_cast<int>(MotionKind::kEmergencyStop);
constexpr int kReset = static_cast<int>(MotionKind::kResetFault);

TEST_F(Servo, ACommandSentAgainIsAnsweredAgainNotCarriedOutAgain) {
  const MotionAnswer first = send(1, 10, kEngage);
  EXPECT_TRUE(first.ok);
  EXPECT_FALSE(first.repeat);
  ASSERT_TRUE(run_until(Mode::kEngaged));
  const MotionAnswer again = send(1, 10, kEngage);
  EXPECT_TRUE(again.repeat);
  EXPECT_TRUE(again.ok) << "the answer given before";
  EXPECT_EQ(servo_.base().status().mode, Mode::kEngaged) << "not engaged again";
  const MotionAnswer other = send(1, 11, kEngage);  // a new command: carried out, refused
  EXPECT_FALSE(other.repeat);
  EXPECT_FALSE(other.ok);
  EXPECT_STREQ(other.reason.data(), "cannot engage from ENGAGED");
  EXPECT_EQ(servo_.repeats(), 1u);
}

TEST_F(Servo, AFloodFromOneWriterTakesOneSlotOfTheLedger) {
  EXPECT_TRUE(send_next(1, 5, kStop).ok);
  for (std::uint64_t id = 100; id < 400; ++id) send_next(2, id, kPark);  // a flood, one writer
  for (std::uint8_t w = 3; w < 3 + PlatformServo::kLedger - 2; ++w) send_next(w, 1, kPark);
  EXPECT_TRUE(send_next(1, 5, kStop).repeat) << "writer 1's answer was pushed out";
  // A 17th writer takes the slot used longest ago: writer 2's (the flood's last is older than
  // writer 1's repeat just now).
  for (std::uint8_t w = 3; w < 3 + PlatformServo::kLedger - 2; ++w) send_next(w, 1, kPark);
  send_next(40, 1, kPark);
  EXPECT_FALSE(send_next(2, 399, kPark).repeat) << "writer 2's answer should have gone";
}

TEST_F(Servo, AnUnknownKindIsRefusedAndChangesNothing) {
  ASSERT_TRUE(send(1, 1, kEngage).ok);
  ASSERT_TRUE(run_until(Mode::kEngaged));
  const MotionAnswer a = send(1, 2, 7);
  EXPECT_FALSE(a.ok);
  EXPECT_STREQ(a.reason.data(), "unknown motion command kind 7");
  tick(false);
  EXPECT_EQ(servo_.base().status().mode, Mode::kEngaged);
  EXPECT_FALSE(send(1, 3, -1).ok);
}

TEST_F(Servo, TheLocalStopStopsTheBaseAndRefusesEveryEngageUntilReleased) {
  ASSERT_TRUE(send(1, 1, kEngage).ok);
  ASSERT_TRUE(run_until(Mode::kEngaged));
  servo_.begin_tick();
  EXPECT_TRUE(servo_.local_stop(true)) << "it stopped a moving base: a state is due";
  servo_.step(kDt);
  EXPECT_EQ(servo_.base().status().mode, Mode::kSettling);
  EXPECT_TRUE(servo_.mode_changed());
  EXPECT_EQ(servo_.mode_before(), Mode::kEngaged);
  EXPECT_FALSE(servo_.base().status().emergency) << "not latched: its release is its reset";
  for (int k = 0; k < 20000 && servo_.base().status().mode != Mode::kParked; ++k) tick(true);
  ASSERT_EQ(servo_.base().status().mode, Mode::kParked);
  const MotionAnswer refused = send(1, 2, kEngage);
  EXPECT_FALSE(refused.ok);
  EXPECT_STREQ(refused.reason.data(), "the local stop input is active");
  servo_.begin_tick();
  EXPECT_TRUE(servo_.local_stop(false)) << "released: a change to say";
  EXPECT_TRUE(send(1, 3, kEngage).ok);
}

// Every tick, any motion command (or none), the stop pressed or released, an actuator command
// anywhere in (and beyond) the stroke or not at all: the setpoint stays finite and inside the
// stroke, the base never moves while the stop is pressed, and no engage is obeyed while pressed.
TEST_F(Servo, RandomCommandsAndStopsAtEveryTickNeverLeaveTheStrokeOrMoveWhileStopped) {
  std::mt19937 rng(20261220);
  std::uniform_int_distribution<int> kind(-1, 5), coin(0, 99);
  std::uniform_real_distribution<double> len(g_.min_length - 0.05, g_.max_length + 0.05);
  bool pressed = false;
  for (int k = 0; k < 200000; ++k) {
    servo_.begin_tick();
    if (coin(rng) < 1) pressed = !pressed;
    servo_.local_stop(pressed);
    if (coin(rng) < 3) {
      const int kd = kind(rng);
      const MotionAnswer a = send(static_cast<std::uint8_t>(coin(rng) % 4), rng(), kd);
      if (pressed && kd == kEngage) {
        ASSERT_FALSE(a.ok) << "engaged while the stop was pressed";
      }
    }
    t_ += kDt;
    if (coin(rng) < 60) {
      platform::Lengths l = g_.neutral;
      if (coin(rng) < 5) l[static_cast<std::size_t>(coin(rng) % 6)] = len(rng);
      servo_.command({l, t_, coin(rng) < 1, 1});
    }
    const platform::BaseStatus& s = servo_.step(kDt);
    if (pressed) {
      ASSERT_NE(s.mode, Mode::kEngaging) << "tick " << k;
      ASSERT_NE(s.mode, Mode::kEngaged) << "tick " << k;
    }
    for (double x : s.setpoint) {
      ASSERT_TRUE(std::isfinite(x)) << "tick " << k;
      ASSERT_GE(x, g_.min_length - 1e-12) << "tick " << k;
      ASSERT_LE(x, g_.max_length + 1e-12) << "tick " << k;
    }
  }
}

}  // namespace
}  // namespace motioncue::stages
