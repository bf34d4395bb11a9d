// The FlightGear bridge's cost: decoding a datagram, and one loop tick of the resampling (with a
// frame arriving every 8th tick, as at 60 Hz into 500).
#include <benchmark/benchmark.h>

#include <cmath>

#include "motioncue/flightgear/bridge.hpp"

using namespace motioncue;

static void BM_FlightGearDecode(benchmark::State& state) {
  flightgear::Packet p;
  p.sim_time_s = 12.5;
  p.accel_fps2 = Vec3(1, -2, -31);
  const auto d = flightgear::encode(p);
  flightgear::Packet out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(flightgear::decode(d.data(), d.size(), out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FlightGearDecode);

static void BM_FlightGearResampleTick(benchmark::State& state) {
  flightgear::BridgeCore core({}, 1);
  double now = 0;
  long k = 0;
  for (auto _ : state) {
    if (k++ % 8 == 0) {
      flightgear::FgSample s;
      s.t = now;
      s.f = Vec3(std::sin(now), 0, -kGravity);
      core.arrive(s, now + 0.003);
    }
    benchmark::DoNotOptimize(core.step(now + 0.003, 0.002));
    now += 0.002;
  }
}
BENCHMARK(BM_FlightGearResampleTick);
