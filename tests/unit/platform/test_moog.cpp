// The MOOG 6DOF2000E protocol: the command and the response byte for byte against datagrams
// laid out by hand from the public description (big-endian words; 32 and 40 bytes), the fault
// bits by name, and a fuzz of the response decoder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "motioncue/platform/moog6dof2000e.hpp"

namespace motioncue::platform::moog {
namespace {

std::vector<std::uint8_t> words(std::initializer_list<std::uint32_t> ws) {
  std::vector<std::uint8_t> out;
  for (std::uint32_t w : ws)
    for (int i = 3; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(w >> (8 * i)));
  return out;
}
std::uint32_t bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

TEST(Moog, TheCommandIsTheWordSixBigEndianFloatsAndASpare) {
  CommandPacket c;
  c.word = Command::kNewPosition;
  c.value = {0.1f, -0.05f, -0.2286f, 0.01f, 0.0f, -0.3f};
  const auto d = encode(c);
  const auto want = words(
      {130, bits(0.1f), bits(-0.05f), bits(-0.2286f), bits(0.01f), bits(0.0f), bits(-0.3f), 0});
  ASSERT_EQ(d.size(), kCommandBytes);
  EXPECT_TRUE(std::equal(d.begin(), d.end(), want.begin()));
  EXPECT_EQ(d[3], 130) << "the command word, big-endian";
  c.word = Command::kEngage;
  EXPECT_EQ(encode(c)[3], 180);
  for (auto [w, n] : {std::pair{Command::kDisable, 220},
                      {Command::kPark, 210},
                      {Command::kStart, 175},
                      {Command::kLengthMode, 172},
                      {Command::kDofMode, 170},
                      {Command::kReset, 160},
                      {Command::kInhibit, 150},
                      {Command::kMdaMode, 140}})
    EXPECT_EQ(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(n));
}

TEST(Moog, TheResponseIsDecodedFromItsLayout) {
  // Faults ENVELOPE and WATCHDOG, I/O base-at-home, ENGAGED in DOF mode, then six feedbacks.
  const auto d = words({0x0082, 0x01, 0x23, bits(0.01f), bits(0.02f), bits(-0.2286f), bits(0.03f),
                        bits(-0.04f), bits(0.05f), 0});
  ASSERT_EQ(d.size(), kResponseBytes);
  const auto r = decode(d.data(), d.size());
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->faults, kFaultEnvelope | kFaultWatchdog);
  EXPECT_EQ(fault_names(r->faults), "WATCHDOG, ENVELOPE");
  EXPECT_EQ(r->discrete_io, 1u);
  EXPECT_EQ(r->state, State::kEngaged);
  EXPECT_STREQ(state_name(r->state), "ENGAGED");
  EXPECT_EQ(r->mode, CommandMode::kDof);
  EXPECT_FALSE(r->length_feedback);
  EXPECT_EQ(r->feedback[2], -0.2286f);
  EXPECT_EQ(r->feedback[5], 0.05f);
  const auto back = encode(*r);
  EXPECT_TRUE(std::equal(back.begin(), back.end(), d.begin()));
  EXPECT_EQ(fault_names(0), "");
  EXPECT_EQ(fault_names(0xffff).find("ESTOP, SNUBBER, ACT_RUNAWAY"), 0u);
}

TEST(Moog, AResponseOfAnotherSizeAnUnknownStateOrANonFiniteValueIsRefused) {
  auto d = words({0, 0, 0x03, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(decode(d.data(), d.size()).has_value());
  EXPECT_FALSE(decode(d.data(), d.size() - 1).has_value());
  EXPECT_FALSE(decode(nullptr, 0).has_value());
  for (std::uint32_t bad_state : {0x4u, 0x5u, 0x6u, 0xDu, 0xFu}) {
    auto e = words({0, 0, bad_state, 0, 0, 0, 0, 0, 0, 0});
    EXPECT_FALSE(decode(e.data(), e.size()).has_value()) << bad_state;
  }
  auto n = words({0, 0, 0x03, bits(std::numeric_limits<float>::quiet_NaN()), 0, 0, 0, 0, 0, 0});
  EXPECT_FALSE(decode(n.data(), n.size()).has_value());
}

TEST(Moog, FuzzedResponsesNeverCrashTheDecoder) {
  std::mt19937 rng(9);
  std::vector<std::uint8_t> d(2000);
  std::size_t decoded = 0;
  for (int k = 0; k < 20000; ++k) {
    const std::size_t n = k % 2 ? kResponseBytes : rng() % d.size();
    for (std::size_t i = 0; i < n; ++i) d[i] = static_cast<std::uint8_t>(rng());
    if (const auto r = decode(d.data(), n)) {
      ++decoded;
      for (float f : r->feedback) ASSERT_TRUE(std::isfinite(f));
      ASSERT_STRNE(state_name(r->state), "UNKNOWN");
    }
  }
  EXPECT_GT(decoded, 0u);
}

}  // namespace
}  // namespace motioncue::platform::moog

namespace motioncue::platform::moog {
namespace {

// The host's side of the protocol, driving the emulator at 60 Hz for `seconds`: `word` each frame
// with the values `at(t)`.
struct Host {
  Emulator base;
  double t = 0;
  Response last;
  explicit Host(Emulator::Options o) : base(o) {}
  void run(double seconds, Command word, std::array<float, 6> (*at)(double) = nullptr) {
    for (const double end = t + seconds; t < end; t += 1.0 / kRateHz) {
      CommandPacket c;
      c.word = word;
      c.value = at ? at(t) : Envelope{}.neutral;
      const auto d = encode(c);
      base.receive(d.data(), d.size(), t);
      last = base.step(t);
    }
  }
  void silent(double seconds) {
    for (const double end = t + seconds; t < end; t += 1.0 / kRateHz) last = base.step(t);
  }
};

Emulator::Options quick() {
  Emulator::Options o;
  o.engage_s = 2;
  o.park_s = 1;
  return o;
}

TEST(MoogEmulator, EngagesAfterItsEngageTimeFollowsAndParks) {
  Host h(quick());
  h.run(0.5, Command::kDofMode);
  EXPECT_EQ(h.last.state, State::kIdle);
  EXPECT_NEAR(h.last.feedback[2], 0.0f, 1e-6) << "settled: heave is positive down, 0 at the bottom";
  h.run(1.0, Command::kStart);
  EXPECT_EQ(h.last.state, State::kStandby) << "still rising";
  EXPECT_LT(h.last.feedback[2], 0.0f);
  EXPECT_GT(h.last.feedback[2], -0.2286f);
  h.run(1.2, Command::kStart);
  EXPECT_EQ(h.last.state, State::kEngaged);
  EXPECT_NEAR(h.last.feedback[2], -0.2286f, 0.01);
  h.run(2, Command::kNewPosition, [](double t) {
    auto v = Envelope{}.neutral;
    v[3] = static_cast<float>(0.1 * std::sin(t));  // surge
    return v;
  });
  EXPECT_EQ(h.last.state, State::kEngaged) << fault_names(h.last.faults);
  EXPECT_NEAR(h.last.feedback[3], 0.1 * std::sin(h.t), 0.01) << "it follows";
  h.run(1.5, Command::kPark);
  EXPECT_EQ(h.last.state, State::kIdle);
  EXPECT_EQ(h.last.faults, 0u);
}

TEST(MoogEmulator, TheWatchdogTheEnvelopeAndTheRangeFaultIt) {
  {
    Host h(quick());
    h.run(3, Command::kStart);
    ASSERT_EQ(h.last.state, State::kEngaged);
    h.silent(0.2);  // the host stops sending
    EXPECT_EQ(h.last.state, State::kFault2);
    EXPECT_EQ(fault_names(h.last.faults), "WATCHDOG");
  }
  {
    Host h(quick());
    h.run(3, Command::kStart);
    h.run(0.1, Command::kNewPosition, [](double) {
      auto v = Envelope{}.neutral;
      v[2] = 0.01f;  // below its bottom (heave positive down)
      return v;
    });
    EXPECT_EQ(fault_names(h.last.faults), "ENVELOPE");
  }
  {
    Host h(quick());
    h.run(3, Command::kStart);
    h.run(0.1, Command::kNewPosition);
    h.run(0.05, Command::kNewPosition, [](double) {
      auto v = Envelope{}.neutral;
      v[5] = 0.2f;  // a jump of 0.2 m in one frame
      return v;
    });
    EXPECT_EQ(fault_names(h.last.faults), "CMD_RANGE");
    // Reset clears it once parked.
    h.run(1.5, Command::kPark);
    h.run(0.1, Command::kReset);
    EXPECT_EQ(h.last.state, State::kIdle);
    EXPECT_EQ(h.last.faults, 0u);
  }
}

TEST(MoogEmulator, AMalformedFrameAndAnInjectedFaultLatch) {
  Host h(quick());
  h.run(3, Command::kStart);
  const std::uint8_t junk[7] = {1, 2, 3, 4, 5, 6, 7};
  h.base.receive(junk, sizeof junk, h.t);
  EXPECT_EQ(h.base.state(), State::kFault2);
  EXPECT_EQ(fault_names(h.base.faults()), "INVALID_FRAME");
  EXPECT_EQ(h.base.invalid_frames(), 1u);
  Host g(quick());
  g.run(3, Command::kStart);
  g.base.inject(kFaultEstop);
  g.run(0.1, Command::kNewPosition);
  EXPECT_EQ(g.last.state, State::kFault2);
  EXPECT_EQ(fault_names(g.last.faults), "ESTOP");
}

}  // namespace
}  // namespace motioncue::platform::moog
