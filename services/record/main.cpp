// motioncue-record: topics to CSV, one file per topic.
//
// Loop: wait (at most 50 ms) for samples, take and write everything available; stop on
// SIGINT/SIGTERM, after --duration, or --idle seconds after the chain's streams (aircraft
// motion, pose, actuator command) stopped.
#include <cstdio>

#include "motioncue/service/recorder.hpp"
#include "motioncue/service/service.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-record";

int run(cli::Args& args) {
  const double duration = args.get_double("--duration"), idle = args.get_double("--idle");
  bus::Participant part(service::participant_options(args, kName));
  service::Recorder rec(part, args.get("--out"));
  service::announce_ready(kName);
  const std::int64_t start = runtime::monotonic_ns();
  std::int64_t last = 0;
  while (!runtime::stop_requested()) {
    rec.wait(std::chrono::milliseconds(50));
    const std::int64_t now = runtime::monotonic_ns();
    if (rec.poll() > 0) last = now;
    if (duration > 0 && now - start > static_cast<std::int64_t>(duration * 1e9)) break;
    if (idle > 0 && last != 0 && now - last > static_cast<std::int64_t>(idle * 1e9)) break;
  }
  rec.poll();
  rec.close();
  const auto& c = rec.counts();
  std::printf(
      "%s: motion %llu, pose %llu, command %llu, state %llu, phase %llu, param status %llu\n",
      kName, c.motion, c.pose, c.command, c.state, c.phase, c.param_status);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "Records the suite's topics to CSV, one file per topic.",
      [](cli::Args& a) {
        a.option("--out", "DIR", "directory for the CSV files", "recording")
            .option("--duration", "S", "stop after S seconds (0: no limit)", "0")
            .option("--idle", "S", "stop S seconds after the chain's streams stopped (0: never)",
                    "0");
      },
      run);
}
