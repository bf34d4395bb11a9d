#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/washout_filter.hpp"

using namespace motioncue;
using namespace motioncue::washout;

namespace {

std::vector<WashoutInput> inputs(std::size_t n) {
  std::vector<WashoutInput> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 0.002;
    v[k].f_AA += Vec3(1.5 * std::sin(0.7 * t), 1.2 * std::sin(1.3 * t), std::sin(2.1 * t));
    v[k].w_AA = Vec3(0.15 * std::sin(0.9 * t), 0.1 * std::sin(1.7 * t), 0.05 * std::sin(0.4 * t));
  }
  return v;
}

void washout_step(benchmark::State& state, const char* set) {
  const auto params =
      config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/" + set + ".yaml")
          .params;
  WashoutFilter f(params, Vec3(0.2, 0, -0.9));
  const auto in = inputs(4096);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.step(in[k++ & 4095], 0.002));
    benchmark::DoNotOptimize(f.output().f_p);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

}  // namespace

BENCHMARK_CAPTURE(washout_step, AW4G, "AW4G");
BENCHMARK_CAPTURE(washout_step, CW, "CW");
BENCHMARK_CAPTURE(washout_step, AWPLGF, "AWPLGF");
