// The offline runner with CSV in and out, and its parts: parsing and formatting.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "csv_table.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/runner.hpp"
#include "motioncue/offline/track.hpp"

using namespace motioncue;

namespace {

// A 100,001-row track (200 s at 500 Hz) written once to a file named after this process.
struct TrackFile {
  std::string path = "/tmp/motioncue_bench_" + std::to_string(::getpid()) + "_in.csv";
  offline::Track track = offline::make_scenario("uncoordinated-roll", 5000);
  TrackFile() {
    offline::CsvWriter w(path);
    w.header({"t", "fx", "fy", "fz", "p", "q", "r"});
    for (const auto& s : track.samples) {
      w.value(s.t);
      for (int i = 0; i < 3; ++i) w.value(s.f[i]);
      for (int i = 0; i < 3; ++i) w.value(s.w[i]);
      w.end_row();
    }
    w.close();
  }
  ~TrackFile() { std::remove(path.c_str()); }
};

const TrackFile& track_file() {
  static const TrackFile f;
  return f;
}

// The whole offline runner, CSV in and out: read and parse, wash out (AW4G), format, write.
void offline_runner(benchmark::State& state) {
  const TrackFile& in = track_file();
  const std::string out = "/tmp/motioncue_bench_" + std::to_string(::getpid()) + "_out.csv";
  const auto params =
      config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/AW4G.yaml").params;
  for (auto _ : state) {
    const auto t = offline::read_track_csv(in.path);
    benchmark::DoNotOptimize(offline::run_offline(t, params, out));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * in.track.samples.size()));
  std::remove(out.c_str());
}

// Its parts. Reading and parsing the input alone (7 numbers a row).
void offline_parse(benchmark::State& state) {
  const TrackFile& in = track_file();
  for (auto _ : state) benchmark::DoNotOptimize(offline::read_track_csv(in.path));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * in.track.samples.size()));
}

// Formatting and writing the output alone: the runner's 31 numbers a row, of AW4G on the track.
void offline_format(benchmark::State& state) {
  const TrackFile& in = track_file();
  const std::string out = "/tmp/motioncue_bench_" + std::to_string(::getpid()) + "_fmt.csv";
  const auto params =
      config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/AW4G.yaml").params;
  offline::run_offline(in.track, params, out);
  const test::Table table = test::read_table(out);
  const std::size_t columns = table.header.size();
  std::vector<const std::vector<double>*> cols;
  for (const std::string& c : table.header) cols.push_back(&table[c]);
  std::vector<double> rows;  // row after row
  for (std::size_t k = 0; k < table.rows; ++k)
    for (const auto* c : cols) rows.push_back((*c)[k]);
  for (auto _ : state) {
    offline::CsvWriter w(out);
    w.header(offline::output_columns(false));
    for (std::size_t k = 0; k < rows.size(); k += columns) {
      for (std::size_t i = 0; i < columns; ++i) w.value(rows[k + i]);
      w.end_row();
    }
    w.close();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * in.track.samples.size()));
  std::remove(out.c_str());
}

}  // namespace

BENCHMARK(offline_runner)->Unit(benchmark::kMillisecond);
BENCHMARK(offline_parse)->Unit(benchmark::kMillisecond);
BENCHMARK(offline_format)->Unit(benchmark::kMillisecond);
