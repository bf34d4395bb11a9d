#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/platform/actuator_limiter.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/moog_driver.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/platform/template_driver.hpp"
#include "motioncue/washout/washout_filter.hpp"

using namespace motioncue;
using namespace motioncue::platform;

namespace {

const Geometry& geometry() {
  static const Geometry g =
      config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
  return g;
}

std::vector<Pose> trajectory(std::size_t n, double amplitude = 1) {
  std::vector<Pose> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 0.002;
    v[k].S = amplitude *
             Vec3(0.15 * std::sin(0.7 * t), 0.12 * std::sin(1.1 * t), 0.1 * std::sin(0.5 * t));
    v[k].beta = amplitude *
                Vec3(0.2 * std::sin(0.9 * t), 0.15 * std::sin(0.6 * t), 0.2 * std::sin(0.3 * t));
  }
  return v;
}

// Inverse kinematics of a pose and the soft, rate and hard limiting of its six lengths.
void inverse_kinematics_with_limiting(benchmark::State& state) {
  const auto poses = trajectory(4096);
  ActuatorLimiter lim(geometry());
  std::size_t k = 0;
  for (auto _ : state) {
    const Lengths raw = inverse_kinematics(geometry(), poses[k++ & 4095]);
    benchmark::DoNotOptimize(lim.step(raw, 0.002));
  }
}

// The limiting alone, of the lengths of the trajectory at an amplitude in percent: at 100 most
// steps have a length in the soft zone (the counter soft: the share of such steps), at 50 few.
void limiting(benchmark::State& state) {
  std::vector<Lengths> lengths;
  for (const Pose& p : trajectory(4096, static_cast<double>(state.range(0)) / 100))
    lengths.push_back(inverse_kinematics(geometry(), p));
  ActuatorLimiter lim(geometry());
  std::size_t k = 0;
  double soft = 0;
  for (auto _ : state) {
    const ActuatorCommand& c = lim.step(lengths[k++ & 4095], 0.002);
    soft += c.soft_mask != 0;
    benchmark::DoNotOptimize(c);
  }
  state.counters["soft"] = soft / static_cast<double>(state.iterations());
}

// Forward kinematics along a trajectory (from the previous pose, as at loop rate) and from
// neutral for poses spread over the workspace (the worst start).
void forward_kinematics(benchmark::State& state) {
  const bool from_neutral = state.range(0) != 0;
  const auto poses = trajectory(4096);
  std::vector<Lengths> lengths;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    Pose p = poses[k];
    if (from_neutral) p.S *= 1.5, p.beta *= 1.5;
    lengths.push_back(inverse_kinematics(geometry(), p));
  }
  ForwardKinematics fk(geometry());
  std::size_t k = 0;
  double passes = 0;
  for (auto _ : state) {
    if (from_neutral) fk.reset();
    const ForwardResult r = fk.solve(lengths[k++ & 4095]);
    passes += r.iterations;  // Newton updates: the last pass only checks the residual
    benchmark::DoNotOptimize(r);
  }
  state.counters["updates"] = passes / static_cast<double>(state.iterations());
}

// The cue path of one sample as the offline runner takes it: a washout step (AW4G), the
// inverse kinematics from the rotation that step formed, and the limiting of the six lengths.
void cue_path(benchmark::State& state) {
  const auto params =
      config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/AW4G.yaml").params;
  washout::WashoutFilter f(params, geometry().pilot_head);
  ActuatorLimiter lim(geometry());
  std::vector<washout::WashoutInput> in(4096);
  for (std::size_t k = 0; k < in.size(); ++k) {
    const double t = static_cast<double>(k) * 0.002;
    in[k].f_AA += Vec3(1.5 * std::sin(0.7 * t), 1.2 * std::sin(1.3 * t), std::sin(2.1 * t));
    in[k].w_AA = Vec3(0.15 * std::sin(0.9 * t), 0.1 * std::sin(1.7 * t), 0.05 * std::sin(0.4 * t));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    f.step(in[k++ & 4095], 0.002);
    benchmark::DoNotOptimize(
        lim.step(inverse_kinematics(geometry(), f.output().S, f.rotation()), 0.002));
  }
}

}  // namespace

BENCHMARK(inverse_kinematics_with_limiting);
BENCHMARK(limiting)->Arg(100)->Arg(50)->ArgNames({"amplitude"});
BENCHMARK(cue_path);
BENCHMARK(forward_kinematics)->Arg(0)->Arg(1)->ArgNames({"from_neutral"});

// One servo tick of an engaged base following a moving command, on each driver: the simulated
// base, the MOOG 6DOF2000E (a frame every 1/60 s to a link that answers ENGAGED at once) and the
// template driver (a 16-bit binary frame every 1/100 s to a sink that takes it).
namespace drivers {

struct EngagedLink final : DatagramLink {
  bool send(const std::uint8_t*, std::size_t) override {
    pending = true;
    return true;
  }
  long receive(std::uint8_t* buf, std::size_t cap) override {
    if (!pending || cap < moog::kResponseBytes) return -1;
    pending = false;
    moog::Response r;
    r.state = state;
    r.mode = moog::CommandMode::kDof;
    r.feedback = moog::Envelope{}.neutral;
    const auto b = moog::encode(r);
    std::copy(b.begin(), b.end(), buf);
    if (state == moog::State::kIdle && ++idle_answers > 3) state = moog::State::kStandby;
    if (state == moog::State::kStandby && ++standby_answers > 3) state = moog::State::kEngaged;
    return static_cast<long>(b.size());
  }
  bool pending = false;
  moog::State state = moog::State::kIdle;
  int idle_answers = 0, standby_answers = 0;
};

struct NullSink final : ByteSink {
  bool write(const std::uint8_t*, std::size_t) override { return true; }
};

void engaged_tick(benchmark::State& state, ActuatorDriver& driver) {
  const Geometry& g = geometry();
  MotionBase base(g, driver);
  base.engage();
  double t = 0;
  for (int k = 0; k < 20000 && base.status().mode != Mode::kEngaged; ++k) base.step(0.001);
  std::size_t k = 0;
  for (auto _ : state) {
    t += 0.001;
    if (k % 2 == 0) {  // a slow sway and roll, as the actuator block would send it
      Pose p;
      p.S.y() = 0.05 * std::sin(0.5 * t);
      p.beta.x() = 0.05 * std::sin(0.7 * t);
      base.command({inverse_kinematics(g, p), t, false, 1});
    }
    ++k;
    benchmark::DoNotOptimize(base.step(0.001));
  }
  if (base.status().mode != Mode::kEngaged)
    state.SkipWithError(("the base left ENGAGED: " + base.status().fault).c_str());
}

void servo_tick_simulated(benchmark::State& state) {
  SimulatedDriver d(geometry(), park_lengths(geometry()));
  engaged_tick(state, d);
}
void servo_tick_moog(benchmark::State& state) {
  EngagedLink link;
  MoogDriver d(geometry(), link);
  engaged_tick(state, d);
}
void servo_tick_template(benchmark::State& state) {
  NullSink sink;
  FieldFormat f;
  f.lo = geometry().min_length;
  f.hi = geometry().max_length;
  TemplateDriver d(geometry(), sink, FrameTemplate("", f),
                   FrameTemplate("<255><255><A1><A2><A3><A4><A5><A6>", f), FrameTemplate("", f),
                   {});
  engaged_tick(state, d);
}

}  // namespace drivers

BENCHMARK(drivers::servo_tick_simulated);
BENCHMARK(drivers::servo_tick_moog);
BENCHMARK(drivers::servo_tick_template);
