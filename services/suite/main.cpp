// motioncue-suite: the whole suite on this computer, for a run or a demonstration.
//
// Starts the supervisor, the platform (engaged), the actuators and the washout as separate
// processes, records every topic itself, then starts the flight model on the scenario. While
// it flies: a progress line every second. When the scenario ends: park the base, wait for it
// to settle, stop every process (SIGTERM, then SIGKILL), and print a summary.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <thread>

#include "ControlPubSubTypes.h"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/service/child_process.hpp"
#include "motioncue/service/recorder.hpp"
#include "motioncue/service/service.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-suite";

std::string last_line_with(const std::string& text, const std::string& needle) {
  const auto pos = text.rfind(needle);
  if (pos == std::string::npos) return "";
  const auto end = text.find('\n', pos);
  const auto start = text.rfind('\n', pos);
  return text.substr(start == std::string::npos ? 0 : start + 1,
                     end - (start == std::string::npos ? 0 : start + 1));
}

int run(cli::Args& args) {
  const std::string bin = args.has("--bin-dir") ? args.get("--bin-dir") : service::own_dir();
  const std::string out = args.get("--out");
  std::system(("mkdir -p '" + out + "'").c_str());
  std::vector<std::string> common{
      "--domain", args.get("--domain"), "--transport", args.get("--transport"),
      "--qos",    args.get("--qos"),    "--streams",   args.get("--streams")};
  if (args.has("--cpus")) common.insert(common.end(), {"--cpus", args.get("--cpus")});
  std::vector<std::unique_ptr<service::Child>> procs;
  // The loop services real-time when this process may give it (root or RLIMIT_RTPRIO): on a
  // busy computer they keep their deadlines only so.
  const bool realtime = !args.has("--no-realtime") && service::realtime_permitted();
  if (args.has("--no-realtime"))
    std::printf("%s: --no-realtime: the loop services run at normal priority\n", kName);
  else if (!realtime)
    std::printf(
        "%s: not permitted to run real-time (needs root or RLIMIT_RTPRIO): the loop services run "
        "at normal priority, and on a busy computer the base may fault when commands stop\n",
        kName);
  auto start = [&](const std::string& svc, std::vector<std::string> extra) -> service::Child& {
    std::vector<std::string> argv{bin + "/motioncue-" + svc};
    argv.insert(argv.end(), common.begin(), common.end());
    const bool loop =
        svc == "flight" || svc == "washout" || svc == "actuators" || svc == "platform";
    if (realtime && loop) argv.push_back("--realtime");
    argv.insert(argv.end(), extra.begin(), extra.end());
    procs.push_back(std::make_unique<service::Child>(argv, out + "/" + svc + ".log"));
    service::Child& c = *procs.back();
    if (svc != "flight" && !c.wait_for("motioncue-" + svc + ": ready", std::chrono::seconds(20)))
      throw std::runtime_error(svc + " did not start; its log:\n" + c.output());
    std::printf("%s: started %s (pid %d)\n", kName, svc.c_str(), c.pid());
    return c;
  };

  bus::Participant part(service::participant_options(args, kName));
  service::Recorder rec(part, out);
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> motion_cmd(
      part, bus::topic::kMotionCommand, "command");

  std::vector<std::string> sup{"--params", args.get("--params")};
  if (args.has("--pilot")) sup = {"--pilot", args.get("--pilot")};
  start("supervisor", sup);
  start("platform", {"--engage", "--geometry", args.get("--geometry")});
  start("actuators", {"--geometry", args.get("--geometry")});
  start("washout", {"--params", args.get("--params"), "--geometry", args.get("--geometry")});
  // "Ready" means a service's entities exist, not that discovery has matched them: the
  // recording starts complete once every stage's stream is matched here.
  const std::int64_t match_by = bus::monotonic_ns() + 20'000'000'000;
  while (!rec.chain_matched() && bus::monotonic_ns() < match_by && !bus::stop_requested())
    rec.wait(std::chrono::milliseconds(10));
  if (!rec.chain_matched())
    std::printf("%s: the recorder did not match every stage within 20 s\n", kName);
  service::Child& flight =
      start("flight", {"--scenario", args.get("--scenario"), "--wait-subscribers", "2"});

  std::int64_t next_line = bus::monotonic_ns();
  auto progress = [&] {
    const auto& s = rec.stats();
    std::printf(
        "  t %6.2f s  alt %6.1f m  %-8s  base %+6.3f %+6.3f %+6.3f m  %+6.2f %+6.2f %+6.2f deg  "
        "limited %llu%s\n",
        s.t, s.altitude, platform::mode_name(static_cast<platform::Mode>(s.mode)), s.achieved[0],
        s.achieved[1], s.achieved[2], s.achieved[3] / kDegToRad, s.achieved[4] / kDegToRad,
        s.achieved[5] / kDegToRad, s.limited_commands, s.frozen ? "  FROZEN" : "");
    std::fflush(stdout);
  };
  // Park while the last 1.5 s of the scenario still plays: when the stream then ends the base
  // is already settling, and settles to park rather than to a fault. The scenario's own clock
  // (FlightPhase.scenario_left_s) says when: it stands still while the flight is frozen, and
  // starts again with another scenario the instructor chose.
  bool parked = false;
  msg::MotionCommand park;
  park.id(1);
  park.kind(msg::MotionCommandKind::PARK);
  park.source(kName);
  while (flight.running() && !bus::stop_requested()) {
    rec.wait(std::chrono::milliseconds(50));
    rec.poll();
    const service::RecorderStats& now = rec.stats();
    if (!parked && now.scenario_left >= 0 && now.scenario_left <= 1.5 && !now.frozen) {
      motion_cmd.write(park);
      parked = true;
    }
    if (bus::monotonic_ns() >= next_line) {
      progress();
      next_line += 1'000'000'000;
    }
  }

  // The scenario is over: let the base settle, then stop everything.
  if (!parked) motion_cmd.write(park);
  const std::int64_t give_up = bus::monotonic_ns() + 30'000'000'000;
  do {
    rec.wait(std::chrono::milliseconds(50));
    rec.poll();
  } while (rec.stats().mode != 0 && rec.stats().mode != 4 && bus::monotonic_ns() < give_up &&
           !bus::stop_requested());
  progress();
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) (*it)->stop();
  rec.poll();
  rec.close();

  const auto& c = rec.counts();
  const auto& s = rec.stats();
  std::printf("\nmotioncue-suite summary (%s)\n", args.get("--scenario").c_str());
  std::printf(
      "  samples: aircraft %llu -> washout poses %llu -> actuator commands %llu -> platform took "
      "%llu\n",
      c.motion, c.pose, c.command, s.commands_received);
  std::printf(
      "  max excursions: surge %.3f  sway %.3f  heave %.3f m,  roll %.2f  pitch %.2f  yaw %.2f "
      "deg\n",
      s.max_abs[0], s.max_abs[1], s.max_abs[2], s.max_abs[3] / kDegToRad, s.max_abs[4] / kDegToRad,
      s.max_abs[5] / kDegToRad);
  std::printf(
      "  limiting acted in %llu commands, hard clips %llu, platform setpoint clips %llu, platform "
      "faults %llu, final mode %s\n",
      s.limited_commands, s.hard_clips, s.setpoint_clips, s.faults,
      platform::mode_name(static_cast<platform::Mode>(s.mode)));
  for (const auto& p : procs) {  // each service's own closing line: deadline misses, overruns
    const std::string text = p->output();
    std::string line = last_line_with(text, "deadline misses");
    if (line.empty()) line = last_line_with(text, "overruns");
    if (!line.empty()) std::printf("  %s\n", line.c_str());
  }
  std::printf("  recording: %s/*.csv, logs: %s/*.log\n", out.c_str(), out.c_str());
  // Success: the scenario ran through every stage and the base ended parked. Best-effort
  // streams may lose a sample (the washout steps over it; this recording may miss one too);
  // reliable ones may not.
  const bool complete = c.pose == c.motion && c.command == c.motion;
  if (!complete)
    std::printf("  the recording missed samples (best-effort streams): see the counts above\n");
  const bool ok = c.motion > 0 && c.command > 0 &&
                  s.mode == static_cast<int>(platform::Mode::kParked) && s.hard_clips == 0 &&
                  s.setpoint_clips == 0 && (complete || args.get("--streams") != "reliable");
  if (!ok)
    std::printf(
        "  NOT OK: the base did not park, the hard clip acted, or reliable streams lost samples\n");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "Runs the whole suite locally: every service as its own process.",
      [](cli::Args& a) {
        a.option("--scenario", "FILE.yaml", "flight scenario",
                 service::config_dir() + "/scenarios/touch-and-go.yaml")
            .option("--params", "FILE.yaml", "washout parameter set",
                    service::config_dir() + "/washout/AW4G.yaml")
            .option("--geometry", "FILE.yaml", "motion-base geometry",
                    service::config_dir() + "/platform/default.yaml")
            .option(
                "--pilot", "NAME",
                "pilot profile (configs/pilots/NAME.yaml): set and schedule; instead of --params")
            .option("--out", "DIR", "recording and logs", "out/suite")
            .option("--bin-dir", "DIR", "where the services are (default: next to this program)")
            .flag("--no-realtime",
                  "run the loop services at normal priority even where real-time is permitted");
      },
      run);
}
