// The FlightGear bridge's core: frames at FlightGear's rate, with jitter, gaps and pauses, into a
// smooth loop-rate stream; the states and the epoch.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "motioncue/flightgear/bridge.hpp"

namespace motioncue::flightgear {
namespace {

constexpr double kDt = 0.002;  // the loop's 500 Hz

// FlightGear as the bridge sees it: a frame every 1/rate s of sim time (sim time = wall time
// here), arriving `latency` plus up to `jitter` later; `f_x(t)` the surge specific force.
struct Sim {
  double rate = 60, latency = 0.002, jitter = 0.004;
  std::function<double(double)> f_x = [](double) { return 0.0; };
  std::function<bool(double)> sending = [](double) { return true; };
  std::function<void(FgSample&)> flags = [](FgSample&) {};
  unsigned seed = 1;
};

struct Tick {
  double now;
  BridgeOutput out;
};

// Runs the core for `seconds` at 500 Hz; frames are handed over at the first tick at or after
// their arrival.
std::vector<Tick> run(BridgeCore& core, const Sim& sim, double seconds, double start = 0) {
  std::mt19937 rng(sim.seed);
  std::uniform_real_distribution<double> jitter(0, sim.jitter);
  struct Frame {
    double arrival;
    FgSample s;
  };
  std::vector<Frame> frames;
  for (double t = start; t < start + seconds; t += 1 / sim.rate) {
    if (!sim.sending(t)) continue;
    FgSample s;
    s.t = t;
    s.f = Vec3(sim.f_x(t), 0, -kGravity);
    sim.flags(s);
    frames.push_back({t + sim.latency + jitter(rng), s});
  }
  std::vector<Tick> ticks;
  std::size_t next = 0;
  for (double now = start; now < start + seconds; now += kDt) {
    while (next < frames.size() && frames[next].arrival <= now)
      core.arrive(frames[next].s, frames[next].arrival), ++next;
    ticks.push_back({now, core.step(now, kDt)});
  }
  return ticks;
}

double largest_jump(const std::vector<Tick>& ticks, std::size_t from = 1) {
  double worst = 0;
  for (std::size_t k = std::max<std::size_t>(from, 1); k < ticks.size(); ++k)
    worst = std::max(worst, (ticks[k].out.cues.f - ticks[k - 1].out.cues.f).norm());
  return worst;
}

TEST(Bridge, BeforeAnyFrameItPublishesRestAndItsTimeRuns) {
  BridgeCore core({}, 10);
  const auto& o1 = core.step(0, kDt);
  EXPECT_EQ(o1.source, Source::kWaiting);
  EXPECT_EQ(o1.cues.f, Vec3(0, 0, -kGravity));
  const double t1 = o1.cues.t;
  EXPECT_NEAR(core.step(kDt, kDt).cues.t - t1, kDt, 1e-15);
  EXPECT_EQ(core.step(2 * kDt, kDt).epoch, 10u);
}

// A ramp read by linear interpolation stays on the ramp, whatever the frames' jitter; the
// published time steps by exactly the loop's dt, and stays within the jitter of sim time.
TEST(Bridge, ARampStaysLinear) {
  BridgeCore core({}, 1);
  Sim sim;
  sim.f_x = [](double t) { return 0.5 * t; };
  const auto ticks = run(core, sim, 6);
  std::size_t live = 0;
  for (std::size_t k = 2500; k < ticks.size(); ++k) {  // after the fade in from rest
    const BridgeOutput& o = ticks[k].out;
    ASSERT_EQ(o.source, Source::kLive) << ticks[k].now;
    ASSERT_FALSE(o.resting);
    EXPECT_NEAR(o.cues.f[0], 0.5 * o.sim_time, 1e-9) << ticks[k].now;
    EXPECT_NEAR(o.cues.t - ticks[k - 1].out.cues.t, kDt, 1e-12);
    EXPECT_NEAR(o.cues.t, o.sim_time, 0.01);
    ++live;
  }
  EXPECT_GT(live, 500u);
}

// The added latency is the stated figure: the samples are read delay_s behind the least-delayed
// frame's arrival, so delay_s plus the least transport latency behind FlightGear's sim time (for
// a delay longer than a frame interval plus the jitter: 16.7 + 6 ms here).
TEST(Bridge, TheAddedLatencyIsTheStatedDelay) {
  for (double delay : {0.03, 0.05, 0.1}) {
    BridgeOptions opt;
    opt.delay_s = delay;
    BridgeCore core(opt, 1);
    Sim sim;
    sim.latency = 0.003;
    sim.jitter = 0.006;
    const auto ticks = run(core, sim, 5);
    for (std::size_t k = 2000; k < ticks.size(); ++k)
      ASSERT_NEAR(ticks[k].now - ticks[k].out.sim_time, delay + 0.003, 0.0005)
          << "delay " << delay << " at " << ticks[k].now;
  }
}

// A step in the frames comes out as a ramp over one frame interval: no sample-to-sample jump
// larger than the step times 1.25 dt / (frame interval), at 60 Hz and at FlightGear's 6-13 Hz.
TEST(Bridge, AStepComesOutSmoothWithinItsBound) {
  for (double rate : {60.0, 10.0}) {
    BridgeOptions opt;
    opt.delay_s = 1.5 / rate;  // at least one frame interval plus the jitter
    BridgeCore core(opt, 1);
    Sim sim;
    sim.rate = rate;
    sim.f_x = [](double t) { return t >= 3.0 ? 2.0 : 0.0; };
    const auto ticks = run(core, sim, 6);
    const double bound = 2.0 * 1.25 * kDt * rate;
    EXPECT_LE(largest_jump(ticks, 2000), bound + 1e-9) << rate << " Hz";
    EXPECT_NEAR(ticks.back().out.cues.f[0], 2.0, 1e-12);
  }
}

// Extrapolation: no delay; a ramp stays on its line within the horizon.
TEST(Bridge, ExtrapolationFollowsTheLineWithinItsHorizon) {
  BridgeOptions opt;
  opt.method = Resampling::kExtrapolate;
  BridgeCore core(opt, 1);
  Sim sim;
  sim.jitter = 0;
  sim.latency = 0.001;
  sim.f_x = [](double t) { return 0.5 * t; };
  const auto ticks = run(core, sim, 5);
  for (std::size_t k = 2000; k < ticks.size(); ++k) {
    EXPECT_NEAR(ticks[k].out.cues.f[0], 0.5 * ticks[k].out.sim_time, 1e-9);
    EXPECT_NEAR(ticks[k].now - ticks[k].out.sim_time, 0.001, 0.0005);
  }
}

// A gap up to hold_s is held; a longer one stalls the source: the cues fade to rest, without a
// step, and the published time runs on; when frames come back the cues fade in.
TEST(Bridge, AStallFadesToRestAndTheReturnFadesIn) {
  BridgeCore core({}, 1);
  Sim sim;
  sim.f_x = [](double t) { return 1.0 + 0.2 * std::sin(t); };
  sim.sending = [](double t) { return t < 3.0 || (t > 3.3 && t < 5.0) || t > 9.0; };
  const auto ticks = run(core, sim, 13);
  auto at = [&](double t) { return ticks[static_cast<std::size_t>(t / kDt)].out; };
  EXPECT_EQ(at(3.2).source, Source::kHeld);  // a 0.3 s gap: held
  EXPECT_FALSE(at(3.2).resting);
  EXPECT_EQ(at(6.0).source, Source::kStalled);
  EXPECT_EQ(at(7.0).cues.f, Vec3(0, 0, -kGravity)) << "at rest a second after the stall";
  EXPECT_EQ(at(12.5).source, Source::kLive);
  EXPECT_FALSE(at(12.5).resting) << "faded in again";
  EXPECT_EQ(core.counts().stalls, 1u);
  for (std::size_t k = 1; k < ticks.size(); ++k)
    if (ticks[k].out.epoch == ticks[k - 1].out.epoch) {
      ASSERT_GT(ticks[k].out.cues.t, ticks[k - 1].out.cues.t) << "time never stands or goes back";
    }
  EXPECT_EQ(ticks.back().out.epoch, 2u) << "one epoch from the first frame on";
  EXPECT_LE(largest_jump(ticks, 2000), 0.01) << "nothing steps, going to rest or coming back";
}

// FlightGear paused, replaying or crashed: the cues fade to rest; paused, sim time stands still,
// yet the published time runs on.
TEST(Bridge, PauseReplayAndCrashFadeTheCuesToRest) {
  for (int which = 0; which < 3; ++which) {
    BridgeCore core({}, 1);
    Sim sim;
    sim.f_x = [](double) { return 1.5; };
    sim.flags = [which](FgSample& s) {
      const bool on = s.t > 4 && s.t < 7;
      (which == 0 ? s.paused : which == 1 ? s.replay : s.crashed) = on;
    };
    const auto ticks = run(core, sim, 10);
    const BridgeOutput& held = ticks[static_cast<std::size_t>(6.5 / kDt)].out;
    EXPECT_EQ(held.source, which == 0   ? Source::kPaused
                           : which == 1 ? Source::kReplay
                                        : Source::kCrashed);
    EXPECT_EQ(held.cues.f, Vec3(0, 0, -kGravity));
    EXPECT_NEAR(ticks[static_cast<std::size_t>(9.5 / kDt)].out.cues.f[0], 1.5, 1e-12);
    EXPECT_LE(largest_jump(ticks, 2000), 0.01);
  }
}

// Sim time going back (a reset) or jumping forward starts a new epoch, whose published time is
// FlightGear's sim time again; within an epoch the time never goes back.
TEST(Bridge, AResetStartsANewEpoch) {
  BridgeCore core({}, 5);
  Sim sim;
  run(core, sim, 4, 100);
  const auto first = core.step(104.002, kDt);
  EXPECT_EQ(first.epoch, 6u) << "the first frame starts an epoch after the waiting one";
  const auto after = run(core, sim, 4, 104.01);  // sim time running on: the same epoch
  EXPECT_EQ(after.back().out.epoch, 6u);
  BridgeCore reset({}, 5);
  run(reset, sim, 4, 100);
  const auto ticks = [&] {
    // Sim time restarts at 0 while the clock runs on (FlightGear's reset).
    std::vector<Tick> out;
    for (double now = 104; now < 108; now += kDt) {
      FgSample s;
      s.t = now - 104;
      reset.arrive(s, now);
      out.push_back({now, reset.step(now, kDt)});
    }
    return out;
  }();
  EXPECT_EQ(ticks.back().out.epoch, 7u);
  EXPECT_EQ(reset.counts().epochs, 1u);
  EXPECT_LT(ticks.back().out.cues.t, 4.0) << "the new epoch's time is the new sim time";
  EXPECT_NEAR(ticks.back().out.cues.t, ticks.back().out.sim_time, 0.1);
}

// A reset mid-flight (sim time back to 0, the aircraft elsewhere: other cues) blends the cues
// from the old epoch's into the new one's: no step on the wire.
TEST(Bridge, AResetBlendsTheCuesInsteadOfSteppingThem) {
  BridgeCore core({}, 1);
  std::vector<Tick> ticks;
  for (double now = 0; now < 10; now += kDt) {
    if (std::fmod(now, 1.0 / 60) < kDt) {
      FgSample s;
      const bool after = now >= 5;
      s.t = after ? now - 5 : now + 100;  // the reset at 5 s
      s.f = Vec3(after ? -2.0 : 3.0, 0, -kGravity);
      core.arrive(s, now);
    }
    ticks.push_back({now, core.step(now, kDt)});
  }
  EXPECT_EQ(core.counts().epochs, 1u);
  EXPECT_NEAR(ticks[static_cast<std::size_t>(4.5 / kDt)].out.cues.f[0], 3.0, 1e-12);
  EXPECT_NEAR(ticks.back().out.cues.f[0], -2.0, 1e-12);
  // A smoothstep over the fade: its steepest tick is 1.5 dt / fade of the 5 m/s^2 between.
  EXPECT_LE(largest_jump(ticks, 2000), 5.0 * 1.5 * kDt / 1.0 + 1e-9);
}

// Whatever arrives (random bytes, non-finite values, time going back and forth), what comes out
// is finite and its time runs on.
TEST(Bridge, BadInputNeverReachesTheOutput) {
  BridgeCore core({}, 1);
  std::mt19937 rng(3);
  std::vector<std::uint8_t> junk(2000);
  double last_t = -1;
  std::uint64_t last_epoch = 0;
  for (int k = 0; k < 20000; ++k) {
    const double now = k * kDt;
    const int kind = static_cast<int>(rng() % 4);
    if (kind == 0) {
      for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
      core.arrive(junk.data(), rng() % junk.size(), now);
    } else if (kind == 1) {
      Packet p;
      p.sim_time_s = std::uniform_real_distribution<double>(-1e6, 1e6)(rng);
      p.accel_fps2 = Vec3::Random() * 1e3;
      const auto d = encode(p);
      core.arrive(d.data(), d.size(), now);
    } else if (kind == 2) {
      Packet p;
      p.sim_time_s = now;
      p.rate_rps[1] = std::nan("");
      const auto d = encode(p);
      core.arrive(d.data(), d.size(), now);
    }
    const BridgeOutput& o = core.step(now, kDt);
    ASSERT_TRUE(o.cues.f.allFinite() && o.cues.w.allFinite() && std::isfinite(o.cues.t));
    if (o.epoch == last_epoch) {
      ASSERT_GT(o.cues.t, last_t);
    }
    last_t = o.cues.t;
    last_epoch = o.epoch;
  }
  EXPECT_GT(core.counts().refused[static_cast<std::size_t>(Refusal::kLength)], 0u);
  EXPECT_GT(core.counts().refused[static_cast<std::size_t>(Refusal::kNonFinite)], 0u);
  EXPECT_GT(core.counts().epochs, 0u);
}

// Weight on any wheel is on the ground; the moment it comes is a touchdown, for its window.
TEST(Bridge, WeightOnWheelsGivesOnGroundAndTheTouchdown) {
  BridgeCore core({}, 1);
  Sim sim;
  sim.flags = [](FgSample& s) { s.on_ground = s.t >= 3.0; };
  const auto ticks = run(core, sim, 5);
  auto at = [&](double t) { return ticks[static_cast<std::size_t>(t / kDt)].out.cues; };
  EXPECT_FALSE(at(2.9).on_ground);
  EXPECT_TRUE(at(3.2).on_ground);
  EXPECT_TRUE(at(3.2).touchdown);
  EXPECT_FALSE(at(4.0).touchdown);
  EXPECT_TRUE(at(4.0).on_ground);
}

}  // namespace
}  // namespace motioncue::flightgear
