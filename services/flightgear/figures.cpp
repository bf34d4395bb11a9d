// motioncue-fg-figures: the resampling's figures, for the README. For each method (interpolate
// at a fixed delay, extrapolate within a horizon) and each frame rate (60 Hz, FlightGear drawn
// in software at 10 Hz, and the timing of a real fgfs recording), frames with jitter go through
// the bridge's core and the washout (AW4G, the pilot's head of the default base), and it prints:
//  - the added latency: from the arrival of the first frame that carries a step of the surge
//    specific force to the bridge's output crossing half of it;
//  - the smoothness: the largest tick-to-tick change of the specific force at the pilot's head
//    (the washout's f_p) over a flight of a sine and the step, and of the bridge's output itself.
//
//   motioncue-fg-figures [RECORDING.fgrec]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/flightgear/bridge.hpp"
#include "motioncue/stages/washout_stage.hpp"

using namespace motioncue;

namespace {

constexpr double kDt = 0.002;
constexpr double kStepAt = 6.0, kStep = 1.0;  // s of sim time, m/s^2

struct Frame {
  double arrival;  // s
  double sim;      // s
};

// Frames every 1/rate s of sim time, arriving 2 ms plus up to 4 ms of jitter later.
std::vector<Frame> synthetic(double rate, double seconds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(0, 0.004);
  std::vector<Frame> out;
  for (double t = 0; t < seconds; t += 1 / rate) out.push_back({t + 0.002 + jitter(rng), t});
  return out;
}

// A recording's arrival times, its sim times put on the same clock (the flight's own values are
// replaced by the test signal, so that the step's time is known).
std::vector<Frame> recorded(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
  std::vector<Frame> out;
  double t0 = -1, sim0 = 0;
  for (std::size_t i = 0; i + 10 <= b.size();) {
    std::uint64_t ns = 0;
    for (int k = 0; k < 8; ++k) ns = (ns << 8) | b[i + k];
    const std::size_t n = (std::size_t{b[i + 8]} << 8) | b[i + 9];
    flightgear::Packet p;
    if (i + 10 + n <= b.size() &&
        flightgear::decode(b.data() + i + 10, n, p) == flightgear::Refusal::kNone &&
        p.sim_time_s > 0) {
      const double at = static_cast<double>(ns) / 1e9;
      if (t0 < 0) t0 = at, sim0 = p.sim_time_s;
      out.push_back({at - t0 + 0.002, p.sim_time_s - sim0});
    }
    i += 10 + n;
  }
  return out;
}

double signal(double t) {
  return 0.8 * std::sin(2 * kPi * 0.5 * t) + (t >= kStepAt ? kStep : 0);
}

struct Figures {
  double latency_ms = -1, head_jump = 0, bridge_jump = 0;
  double held_percent = 0;
};

Figures measure(const std::vector<Frame>& frames, const flightgear::BridgeOptions& opt,
                const washout::WashoutParams& params, const Vec3& head) {
  flightgear::BridgeCore core(opt, 1);
  stages::WashoutStage washout(params, head, kDt);
  Figures f;
  double step_arrival = -1, prev_bridge = 0;
  Vec3 prev_head = Vec3::Zero();
  bool have_prev = false;
  std::size_t next = 0, held = 0, ticks = 0;
  const double end = frames.back().arrival;
  for (double now = 0; now < end; now += kDt) {
    for (; next < frames.size() && frames[next].arrival <= now; ++next) {
      flightgear::FgSample s;
      s.t = frames[next].sim;
      s.f = Vec3(signal(s.t), 0, -kGravity);
      if (step_arrival < 0 && s.t >= kStepAt) step_arrival = frames[next].arrival;
      core.arrive(s, frames[next].arrival);
    }
    const flightgear::BridgeOutput& o = core.step(now, kDt);
    washout.step(o.cues.t, o.epoch, {o.cues.f, o.cues.w});  // as the deployed chain: every tick
    const Vec3 fp = washout.output().f_p;
    const bool flying = !o.resting && now > 3.0;  // past the fade in and the washout's start
    if (flying) {
      ++ticks;
      held += o.source == flightgear::Source::kHeld;
    }
    if (flying && have_prev) {
      if ((fp - prev_head).norm() > f.head_jump && std::getenv("FG_DEBUG"))
        std::fprintf(stderr, "jump %.3f at %.3f (t %.4f) fp %.3f %.3f %.3f\n",
                     (fp - prev_head).norm(), now, o.cues.t, fp[0], fp[1], fp[2]);
      f.head_jump = std::max(f.head_jump, (fp - prev_head).norm());
      f.bridge_jump = std::max(f.bridge_jump, std::abs(o.cues.f[0] - prev_bridge));
    }
    prev_head = fp;
    prev_bridge = o.cues.f[0];
    have_prev = flying;
    if (f.latency_ms < 0 && step_arrival >= 0 && o.sim_time >= kStepAt) {
      const double half = signal(o.sim_time) - kStep / 2;  // the sine at that time, plus half
      if (o.cues.f[0] >= half) f.latency_ms = (now - step_arrival) * 1e3;
    }
  }
  f.held_percent = ticks ? 100.0 * static_cast<double>(held) / static_cast<double>(ticks) : 0;
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = MOTIONCUE_CONFIG_DIR;
  auto set = config::load_param_set(dir + "/washout/AW4G.yaml");
  // With the paper's tilt-rate limit alone, its letting go steps the tilt rate and puts spikes
  // of 50 m/s^2 at the head whatever the input's rate (ALGORITHM.md): the figures take AW4G with
  // the project's tilt acceleration limit (10 deg/s^2), so that what they show is the resampling.
  for (auto p : {washout::Pair::kSurgePitch, washout::Pair::kSwayRoll})
    set.params[p].tilt_accel_limit = 10 * kDegToRad;
  const auto geometry = config::load_geometry(dir + "/platform/default.yaml");
  struct Source {
    std::string name;
    std::vector<Frame> frames;
  };
  std::vector<Source> sources{{"500 Hz, no jitter (the reference)", {}},
                              {"60 Hz", synthetic(60, 20)},
                              {"10 Hz", synthetic(10, 20)}};
  for (double t = 0; t < 20; t += kDt) sources[0].frames.push_back({t, t});
  if (argc > 1) sources.push_back({"recorded", recorded(argv[1])});
  struct Method {
    std::string name;
    flightgear::BridgeOptions opt;
  };
  std::vector<Method> methods;
  for (double d : {0.05, 0.1, 0.2}) {
    flightgear::BridgeOptions o;
    o.delay_s = d;
    methods.push_back(
        {"interpolate, delay " + std::to_string(static_cast<int>(d * 1000)) + " ms", o});
  }
  for (double h : {0.05, 0.1}) {
    flightgear::BridgeOptions o;
    o.method = flightgear::Resampling::kExtrapolate;
    o.horizon_s = h;
    methods.push_back(
        {"extrapolate, horizon " + std::to_string(static_cast<int>(h * 1000)) + " ms", o});
  }
  std::printf(
      "| frames | method | added latency (ms) | largest jump at the head (m/s^2 a tick) | "
      "largest jump out of the bridge | held (%% of ticks) |\n|---|---|---|---|---|---|\n");
  for (const auto& src : sources)
    for (const auto& m : methods) {
      const Figures f = measure(src.frames, m.opt, set.params, geometry.pilot_head);
      std::printf("| %s | %s | %.1f | %.4f | %.4f | %.1f |\n", src.name.c_str(), m.name.c_str(),
                  f.latency_ms, f.head_jump, f.bridge_jump, f.held_percent);
    }
  return 0;
}
