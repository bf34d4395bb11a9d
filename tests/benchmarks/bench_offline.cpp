// The whole offline runner, CSV in and out: parse, wash out, write, per step.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>

#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/runner.hpp"
#include "motioncue/offline/track.hpp"

using namespace motioncue;

namespace {

void offline_runner(benchmark::State& state) {
  const std::string dir = "/tmp/motioncue_bench_" + std::to_string(::getpid());
  const std::string in = dir + "_in.csv", out = dir + "_out.csv";
  const auto track = offline::make_scenario("uncoordinated-roll", 5000);  // 100,001 rows
  {
    offline::CsvWriter w(in);
    w.header({"t", "fx", "fy", "fz", "p", "q", "r"});
    for (const auto& s : track.samples) {
      w.value(s.t);
      for (int i = 0; i < 3; ++i) w.value(s.f[i]);
      for (int i = 0; i < 3; ++i) w.value(s.w[i]);
      w.end_row();
    }
    w.close();
  }
  const auto params =
      config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/AW4G.yaml").params;
  for (auto _ : state) {
    const auto t = offline::read_track_csv(in);
    benchmark::DoNotOptimize(offline::run_offline(t, params, out));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * track.samples.size()));
  std::remove(in.c_str());
  std::remove(out.c_str());
}

}  // namespace

BENCHMARK(offline_runner)->Unit(benchmark::kMillisecond);
