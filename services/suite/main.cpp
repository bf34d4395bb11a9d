// motioncue-suite: the whole suite on this computer, for a run or a demonstration.
//
// Starts the supervisor, the platform (engaged), the actuators and the washout as separate
// processes, records every topic itself, then starts the flight model on the scenario. While
// it flies: a progress line every second. When the scenario ends: park the base, wait for it
// to settle, stop every process (SIGTERM, then SIGKILL), and print a summary.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "ControlPubSubTypes.h"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/service/child_process.hpp"
#include "motioncue/service/recorder.hpp"
#include "motioncue/service/service.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-suite";

// The whole suite on this computer: the services started in order, the recorder, the park
// before the scenario ends, the settle, the summary.
class SuiteNode {
 public:
  explicit SuiteNode(cli::Args& args);
  SuiteNode(const SuiteNode&) = delete;
  SuiteNode& operator=(const SuiteNode&) = delete;
  void start_chain();
  void start_station();  // --station: the instructor station in a browser  // supervisor, platform,
                         // actuators, washout; then the flight once matched
  void fly();            // until the flight ends, parking before the scenario does
  void settle();         // the base at rest (or 30 s), then every service stopped
  bool summarize() const;

 private:
  service::Child& start(const std::string& svc, std::vector<std::string> extra);
  void progress() const;
  void park();

  const cli::Args& args_;
  const std::string bin_, out_;
  std::vector<std::string> common_;
  bool realtime_ = false;
  std::vector<std::unique_ptr<service::Child>> procs_;
  bus::Participant part_;
  service::Recorder rec_;
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> motion_cmd_;
  service::Child* flight_ = nullptr;
  bool parked_ = false;
};

// The directory made before the participant (the recorder writes there).
std::string made_dir(const std::string& dir) {
  std::filesystem::create_directories(dir);
  return dir;
}

SuiteNode::SuiteNode(cli::Args& args)
    : args_(args),
      bin_(args.has("--bin-dir") ? args.get("--bin-dir") : service::own_dir()),
      out_(made_dir(args.get("--out"))),
      common_{"--domain", args.get("--domain"), "--transport", args.get("--transport"),
              "--qos",    args.get("--qos"),    "--streams",   args.get("--streams")},
      part_(service::participant_options(args, kName)),
      rec_(part_, out_),
      motion_cmd_(part_, bus::topic::kMotionCommand, "command") {
  if (args.get("--flight") != "stub" && args.get("--flight") != "flightgear")
    throw std::runtime_error("--flight is stub or flightgear, not " + args.get("--flight"));
  if (args.has("--cpus")) common_.insert(common_.end(), {"--cpus", args.get("--cpus")});
  // Each service with its own role from the same directory.
  if (args.has("--security")) common_.insert(common_.end(), {"--security", args.get("--security")});
  // The loop services real-time when this process may give it (root or RLIMIT_RTPRIO): on a
  // busy computer they keep their deadlines only so.
  realtime_ = !args.has("--no-realtime") && service::realtime_permitted();
  if (args.has("--no-realtime"))
    std::printf("%s: --no-realtime: the loop services run at normal priority\n", kName);
  else if (!realtime_)
    std::printf(
        "%s: not permitted to run real-time (needs root or RLIMIT_RTPRIO): the loop services run "
        "at normal priority, and on a busy computer the base may fault when commands stop\n",
        kName);
}

service::Child& SuiteNode::start(const std::string& svc, std::vector<std::string> extra) {
  std::vector<std::string> argv{bin_ + "/motioncue-" + svc};
  argv.insert(argv.end(), common_.begin(), common_.end());
  const bool loop = svc == "flight" || svc == "flightgear" || svc == "washout" ||
                    svc == "actuators" || svc == "platform";
  if (realtime_ && loop) argv.push_back("--realtime");
  argv.insert(argv.end(), extra.begin(), extra.end());
  procs_.push_back(std::make_unique<service::Child>(argv, out_ + "/" + svc + ".log"));
  service::Child& c = *procs_.back();
  if (svc != "flight" && !c.wait_for("motioncue-" + svc + ": ready", std::chrono::seconds(20)))
    throw std::runtime_error(svc + " did not start; its log:\n" + c.output());
  std::printf("%s: started %s (pid %d)\n", kName, svc.c_str(), c.pid());
  return c;
}

// The browser station beside the chain; its URL (with the token) said again here.
void SuiteNode::start_station() {
  service::Child& st = start("station", {"--listen", args_.get("--station-listen"), "--geometry",
                                         args_.get("--geometry")});
  const std::string log = st.output();
  const auto at = log.find("motioncue-station: open ");
  if (at != std::string::npos)
    std::printf("%s: the station: %s\n", kName,
                log.substr(at + 24, log.find('\n', at) - at - 24).c_str());
}

void SuiteNode::start_chain() {
  std::vector<std::string> sup{"--params", args_.get("--params")};
  if (args_.has("--pilot")) sup = {"--pilot", args_.get("--pilot")};
  start("supervisor", sup);
  start("platform", {"--engage", "--geometry", args_.get("--geometry")});
  start("actuators", {"--geometry", args_.get("--geometry")});
  start("washout", {"--params", args_.get("--params"), "--geometry", args_.get("--geometry")});
  if (args_.has("--station")) start_station();
  // "Ready" means a service's entities exist, not that discovery has matched them: the
  // recording starts complete once every stage's stream is matched here.
  const std::int64_t match_by = runtime::monotonic_ns() + 20'000'000'000;
  while (!rec_.chain_matched() && runtime::monotonic_ns() < match_by && !runtime::stop_requested())
    rec_.wait(std::chrono::milliseconds(10));
  if (!rec_.chain_matched())
    std::printf("%s: the recorder did not match every stage within 20 s\n", kName);
  if (args_.get("--flight") == "flightgear") {  // FlightGear in the loop, through the bridge
    std::vector<std::string> fg{
        "--listen", args_.get("--fg-listen"), "--seconds", args_.get("--seconds"), "--wait", "180"};
    if (args_.has("--fg-props")) fg.insert(fg.end(), {"--fg-props", args_.get("--fg-props")});
    flight_ = &start("flightgear", fg);
  } else {
    flight_ = &start("flight", {"--scenario", args_.get("--scenario"), "--wait-subscribers", "2"});
  }
}

void SuiteNode::progress() const {
  const auto& s = rec_.stats();
  std::printf(
      "  t %6.2f s  alt %6.1f m  %-8s  base %+6.3f %+6.3f %+6.3f m  %+6.2f %+6.2f %+6.2f deg  "
      "limited %llu%s\n",
      s.t, s.altitude, platform::mode_name(static_cast<platform::Mode>(s.mode)), s.achieved[0],
      s.achieved[1], s.achieved[2], s.achieved[3] / kDegToRad, s.achieved[4] / kDegToRad,
      s.achieved[5] / kDegToRad, s.limited_commands, s.frozen ? "  FROZEN" : "");
  std::fflush(stdout);
}

void SuiteNode::park() {
  msg::MotionCommand park;
  park.id(1);
  park.kind(msg::MotionCommandKind::PARK);
  park.source(kName);
  motion_cmd_.write(park);
  parked_ = true;
}

// Park while the last 1.5 s of the scenario still plays: when the stream then ends the base is
// already settling, and settles to park rather than to a fault. The scenario's own clock
// (FlightPhase.scenario_left_s) says when: it stands still while the flight is frozen, and
// starts again with another scenario the instructor chose.
void SuiteNode::fly() {
  std::int64_t next_line = runtime::monotonic_ns();
  while (flight_->running() && !runtime::stop_requested()) {
    rec_.wait(std::chrono::milliseconds(50));
    rec_.poll();
    const service::RecorderStats& now = rec_.stats();
    if (!parked_ && now.scenario_left >= 0 && now.scenario_left <= 1.5 && !now.frozen) park();
    if (runtime::monotonic_ns() >= next_line) {
      progress();
      next_line += 1'000'000'000;
    }
  }
}

void SuiteNode::settle() {
  if (!parked_) park();
  const std::int64_t give_up = runtime::monotonic_ns() + 30'000'000'000;
  const auto at_rest = [this] {
    const auto m = static_cast<platform::Mode>(rec_.stats().mode);
    return m == platform::Mode::kParked || m == platform::Mode::kFault;
  };
  do {
    rec_.wait(std::chrono::milliseconds(50));
    rec_.poll();
  } while (!at_rest() && runtime::monotonic_ns() < give_up && !runtime::stop_requested());
  progress();
  for (auto it = procs_.rbegin(); it != procs_.rend(); ++it) (*it)->stop();
  rec_.poll();
  rec_.close();
}

// Success: the scenario ran through every stage and the base ended parked. Best-effort streams
// may lose a sample (the washout steps over it; this recording may miss one too); reliable ones
// may not.
bool SuiteNode::summarize() const {
  const auto& c = rec_.counts();
  const auto& s = rec_.stats();
  std::printf("\nmotioncue-suite summary (%s)\n", args_.get("--flight") == "flightgear"
                                                      ? "FlightGear"
                                                      : args_.get("--scenario").c_str());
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
  // The services' own counts, from their latest samples (not their logs).
  std::printf(
      "  washout: %llu samples rejected, %llu filter resets, %llu deadline misses; actuators: "
      "%llu deadline misses; platform: %llu overruns, %llu brake overrides\n",
      s.rejected_samples, s.filter_resets, s.washout_deadline_misses, s.actuator_deadline_misses,
      s.overruns, s.brake_overrides);
  std::printf("  recording: %s/*.csv, logs: %s/*.log\n", out_.c_str(), out_.c_str());
  const bool complete = c.pose == c.motion && c.command == c.motion;
  if (!complete)
    std::printf("  the recording missed samples (best-effort streams): see the counts above\n");
  const bool ok = c.motion > 0 && c.command > 0 &&
                  s.mode == static_cast<int>(platform::Mode::kParked) && s.hard_clips == 0 &&
                  s.setpoint_clips == 0 && (complete || args_.get("--streams") != "reliable");
  if (!ok)
    std::printf(
        "  NOT OK: the base did not park, the hard clip acted, or reliable streams lost samples\n");
  return ok;
}

int run(cli::Args& args) {
  SuiteNode suite(args);
  suite.start_chain();
  suite.fly();
  suite.settle();
  return suite.summarize() ? 0 : 1;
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
            .flag("--station", "start the instructor station in a browser too (its URL is printed)")
            .option("--station-listen", "ADDR:PORT", "where the station serves its page",
                    "127.0.0.1:8080")
            .option("--bin-dir", "DIR", "where the services are (default: next to this program)")
            .option("--flight", "SOURCE",
                    "stub (the flight model, --scenario) or flightgear (the bridge: FlightGear "
                    "sends to --fg-listen)",
                    "stub")
            .option("--fg-listen", "ADDR:PORT", "flightgear: where FlightGear sends",
                    "127.0.0.1:5510")
            .option("--fg-props", "HOST:PORT",
                    "flightgear: FlightGear's property server, for the instructor's freeze")
            .option("--seconds", "S",
                    "flightgear: how long to fly (from its first moving frame) before parking",
                    "60")
            .flag("--no-realtime",
                  "run the loop services at normal priority even where real-time is permitted");
      },
      run);
}
