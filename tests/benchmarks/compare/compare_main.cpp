// Side by side in one process, interleaved: this build's washout step, inverse kinematics,
// limiting, forward kinematics and cue path against those of another revision (compare.sh
// builds that revision's sources into the namespaces washout_base and platform_base). On a
// shared machine whose speed drifts by half within seconds, only such ratios are figures.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "base/motioncue/platform/actuator_limiter.hpp"
#include "base/motioncue/platform/kinematics.hpp"
#include "base/motioncue/washout/washout_filter.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/platform/actuator_limiter.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/washout/washout_filter.hpp"

using namespace motioncue;

namespace {

constexpr std::size_t kN = 4096;
constexpr double kDt = 0.002;

// The inputs of tests/benchmarks/bench_washout.cpp.
std::vector<washout::WashoutInput> inputs() {
  std::vector<washout::WashoutInput> v(kN);
  for (std::size_t k = 0; k < kN; ++k) {
    const double t = static_cast<double>(k) * kDt;
    v[k].f_AA += Vec3(1.5 * std::sin(0.7 * t), 1.2 * std::sin(1.3 * t), std::sin(2.1 * t));
    v[k].w_AA = Vec3(0.15 * std::sin(0.9 * t), 0.1 * std::sin(1.7 * t), 0.05 * std::sin(0.4 * t));
  }
  return v;
}

std::vector<washout_base::WashoutInput> base_inputs() {
  const auto in = inputs();
  std::vector<washout_base::WashoutInput> v(kN);
  for (std::size_t k = 0; k < kN; ++k) v[k] = {in[k].f_AA, in[k].w_AA};
  return v;
}

washout::WashoutParams params(const char* set) {
  return config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/" + set + ".yaml")
      .params;
}

// The parameter structs are the same declaration in both revisions.
washout_base::WashoutParams base_params(const char* set) {
  static_assert(sizeof(washout::WashoutParams) == sizeof(washout_base::WashoutParams));
  const washout::WashoutParams p = params(set);
  washout_base::WashoutParams q;
  std::memcpy(static_cast<void*>(&q), &p, sizeof q);
  return q;
}

const platform::Geometry& geometry() {
  static const platform::Geometry g =
      config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
  return g;
}

// The trajectory of tests/benchmarks/bench_platform.cpp.
template <typename Pose>
std::vector<Pose> poses() {
  std::vector<Pose> v(kN);
  for (std::size_t k = 0; k < kN; ++k) {
    const double t = static_cast<double>(k) * kDt;
    v[k].S = Vec3(0.15 * std::sin(0.7 * t), 0.12 * std::sin(1.1 * t), 0.1 * std::sin(0.5 * t));
    v[k].beta = Vec3(0.2 * std::sin(0.9 * t), 0.15 * std::sin(0.6 * t), 0.2 * std::sin(0.3 * t));
  }
  return v;
}

template <typename Pose, typename IK>
std::vector<platform::Lengths> lengths(IK ik) {
  std::vector<platform::Lengths> l;
  for (const Pose& p : poses<Pose>()) l.push_back(ik(geometry(), p));
  return l;
}

// One benchmark body for either side: the side's types are template arguments.
template <typename Filter, typename Params, typename Inputs>
void run_step(benchmark::State& state, const Params& p, const Inputs& in) {
  Filter f(p, Vec3(0.2, 0, -0.9));
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.step(in[k++ & (kN - 1)], kDt));
    benchmark::DoNotOptimize(f.output().f_p);
  }
}
void step(benchmark::State& state, const char* set) {
  run_step<washout::WashoutFilter>(state, params(set), inputs());
}
void base_step(benchmark::State& state, const char* set) {
  run_step<washout_base::WashoutFilter>(state, base_params(set), base_inputs());
}

template <typename Limiter, typename Pose, typename IK>
void run_ik_limiting(benchmark::State& state, IK ik) {
  const auto p = poses<Pose>();
  Limiter lim(geometry());
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(lim.step(ik(geometry(), p[k++ & (kN - 1)]), kDt));
}
void ik_limiting(benchmark::State& state) {
  run_ik_limiting<platform::ActuatorLimiter, platform::Pose>(
      state, [](const auto& g, const auto& p) { return platform::inverse_kinematics(g, p); });
}
void base_ik_limiting(benchmark::State& state) {
  run_ik_limiting<platform_base::ActuatorLimiter, platform_base::Pose>(
      state, [](const auto& g, const auto& p) { return platform_base::inverse_kinematics(g, p); });
}

// The limiter and the forward kinematics on the same lengths for both sides.
template <typename Block>
void run_on_lengths(benchmark::State& state) {
  static const auto l =
      lengths<platform::Pose>([](const platform::Geometry& g, const platform::Pose& p) {
        return inverse_kinematics(g, p);
      });
  Block b(geometry());
  std::size_t k = 0;
  for (auto _ : state) {
    if constexpr (std::is_same_v<Block, platform::ActuatorLimiter> ||
                  std::is_same_v<Block, platform_base::ActuatorLimiter>)
      benchmark::DoNotOptimize(b.step(l[k++ & (kN - 1)], kDt));
    else
      benchmark::DoNotOptimize(b.solve(l[k++ & (kN - 1)]));
  }
}
void limiting(benchmark::State& state) {
  run_on_lengths<platform::ActuatorLimiter>(state);
}
void base_limiting(benchmark::State& state) {
  run_on_lengths<platform_base::ActuatorLimiter>(state);
}
void fk_warm(benchmark::State& state) {
  run_on_lengths<platform::ForwardKinematics>(state);
}
void base_fk_warm(benchmark::State& state) {
  run_on_lengths<platform_base::ForwardKinematics>(state);
}

// Washout (AW4G) + inverse kinematics + limiting of one sample, each revision as its offline
// runner chains them.
void cue_path(benchmark::State& state) {
  washout::WashoutFilter f(params("AW4G"), geometry().pilot_head);
  platform::ActuatorLimiter lim(geometry());
  const auto in = inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    f.step(in[k++ & (kN - 1)], kDt);
    benchmark::DoNotOptimize(
        lim.step(platform::inverse_kinematics(geometry(), f.output().S, f.rotation()), kDt));
  }
}
void base_cue_path(benchmark::State& state) {
  washout_base::WashoutFilter f(base_params("AW4G"), geometry().pilot_head);
  platform_base::ActuatorLimiter lim(geometry());
  const auto in = base_inputs();
  std::size_t k = 0;
  for (auto _ : state) {
    f.step(in[k++ & (kN - 1)], kDt);
    benchmark::DoNotOptimize(lim.step(
        platform_base::inverse_kinematics(geometry(), {f.output().S, f.output().beta}), kDt));
  }
}

}  // namespace

BENCHMARK_CAPTURE(step, CW, "CW");
BENCHMARK_CAPTURE(base_step, CW, "CW");
BENCHMARK_CAPTURE(step, AW4G, "AW4G");
BENCHMARK_CAPTURE(base_step, AW4G, "AW4G");
BENCHMARK_CAPTURE(step, AWPLGF, "AWPLGF");
BENCHMARK_CAPTURE(base_step, AWPLGF, "AWPLGF");
BENCHMARK(ik_limiting);
BENCHMARK(base_ik_limiting);
BENCHMARK(limiting);
BENCHMARK(base_limiting);
BENCHMARK(fk_warm);
BENCHMARK(base_fk_warm);
BENCHMARK(cue_path);
BENCHMARK(base_cue_path);
BENCHMARK_MAIN();
