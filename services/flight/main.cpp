// motioncue-flight: the flight/turbulence model stub, the clock of the pipeline.
//
// The scenario's track is made once at start (plain formulas and filters, seeded). Then, each
// period on absolute deadlines: carry out the instructor's flight commands (freeze, resume:
// offline::FlightFreeze fades the cues to rest and back, and the track holds its sample while
// frozen, sample time running on; scenario: loaded off this thread, flown from its start once
// the cues rest), publish aircraft motion sample k, and the flight phase when a flag changes or
// a command was answered (its ack). Optionally it first waits for its subscribers, so that no
// sample is lost.
#include <cstdio>
#include <future>
#include <optional>

#include "AircraftMotionPubSubTypes.h"
#include "motioncue/config/scenario_yaml.hpp"
#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/flight_player.hpp"
#include "motioncue/service/flight_outputs.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/text/quote.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-flight";

// A scenario file, or the name of one in configs/scenarios/.
std::string scenario_path(const std::string& s) {
  if (s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".yaml"))
    return s;
  return service::config_dir() + "/scenarios/" + s + ".yaml";
}

void dump_track(const std::string& path, const offline::Track& t) {
  offline::CsvWriter w(path);
  w.header({"t", "fx", "fy", "fz", "p", "q", "r", "on_ground", "touchdown", "turbulence"});
  for (const auto& s : t.samples) {
    w.value(s.t);
    for (int i = 0; i < 3; ++i) w.value(s.f[i]);
    for (int i = 0; i < 3; ++i) w.value(s.w[i]);
    w.value(static_cast<unsigned>(s.on_ground));
    w.value(static_cast<unsigned>(s.touchdown));
    w.value(s.turbulence);
    w.end_row();
  }
  w.close();
}

// What the flight model loads before its participant (and --check validates).
struct Config {
  double rate, fade;
  config::FlightScenario scenario;
};
Config load(const cli::Args& args) {
  const double rate = args.get_double("--rate");  // ranged where declared
  const double fade = args.get_double("--freeze-fade");
  args.get_int("--wait-subscribers", 0, 64);
  // A file, or a name in configs/scenarios/, as the instructor's SCENARIO command takes it.
  return {rate, fade, config::load_flight_scenario(scenario_path(args.get("--scenario")), rate)};
}

// The flight service: the player's sample each period on absolute deadlines, the instructor's
// commands before it, the phase after it.
class FlightNode {
 public:
  FlightNode(cli::Args& args, Config cfg);
  FlightNode(const FlightNode&) = delete;
  FlightNode& operator=(const FlightNode&) = delete;
  void wait_for_subscribers(long count);
  void run();  // until the track ends (without --repeat) or a stop is requested
  void report();

 private:
  bool take_commands();  // the instructor's; true when one was answered
  void carry_out(const msg::FlightCommand& c);
  bool take_loaded();  // a scenario loaded off this thread: to the player
  bool start_next();   // the new scenario, once the cues rest
  void publish(const offline::FlightPlayer::Sample& s, std::int64_t now, bool due);

  const double rate_;
  const std::int64_t period_ns_;
  offline::FlightPlayer player_;
  service::RealtimeStart realtime_;
  bus::Participant part_;
  service::FlightOutputs out_;
  bus::Reader<msg::FlightCommand, msg::FlightCommandPubSubType> commands_in_;
  const std::uint64_t epoch_;  // this run's: every stage follows a restart at once
  msg::FlightCommand fc_;
  // A scenario change: loaded off the loop thread (making a track takes a while).
  std::future<config::FlightScenario> loading_;
  unsigned long long loading_id_ = 0;
  std::int64_t deadline_ = 0;
  unsigned long long late_ = 0;
  std::int64_t longest_late_ns_ = 0;  // the worst hold-up
};

FlightNode::FlightNode(cli::Args& args, Config cfg)
    : rate_(cfg.rate),
      period_ns_(static_cast<std::int64_t>(1e9 / cfg.rate)),
      player_(cfg.scenario.name, std::move(cfg.scenario.flight), cfg.rate, cfg.fade,
              args.has("--repeat")),
      realtime_(args, kName),  // before the participant
      part_(service::participant_options(args, kName)),
      out_(part_, kName),
      commands_in_(part_, bus::topic::kFlightCommand, "command", /*listen=*/true),
      epoch_(service::new_epoch()) {
  realtime_.raise_new_threads();  // the participant's threads, not this one
  service::announce_ready(kName);
  service::raise_loop_priority(args, kName, service::kFlightPriority);
}

void FlightNode::wait_for_subscribers(long count) {
  const std::int64_t give_up = runtime::monotonic_ns() + 30'000'000'000;
  while (out_.motion_writer().matched() < count && !runtime::stop_requested()) {
    if (runtime::monotonic_ns() > give_up)
      throw std::runtime_error("subscribers did not appear within 30 s");
    runtime::sleep_until_ns(runtime::monotonic_ns() + 10'000'000);
  }
  std::printf("%s: %s, %zu samples at %.6g Hz\n", kName, player_.name().c_str(), player_.samples(),
              rate_);
  std::fflush(stdout);
}

void FlightNode::run() {
  deadline_ = runtime::monotonic_ns();
  while (!runtime::stop_requested() && player_.flying()) {
    runtime::sleep_until_ns(deadline_);
    bool due = take_commands();
    due |= take_loaded();
    due |= start_next();
    const offline::FlightPlayer::Sample s = player_.step();
    const std::int64_t now = runtime::monotonic_ns();
    if (now > deadline_ + period_ns_ / 2) ++late_;
    longest_late_ns_ = std::max(longest_late_ns_, now - deadline_);
    // Held up (a write waited on a reader that died): go on from now rather than in a burst.
    if (now > deadline_ + 5 * period_ns_) deadline_ = now;
    publish(s, now, due);
    deadline_ += period_ns_;
  }
}

bool FlightNode::take_commands() {
  bool any = false;
  while (commands_in_.take(fc_)) carry_out(fc_), any = true;
  return any;
}

void FlightNode::carry_out(const msg::FlightCommand& c) {
  std::string what;
  switch (c.kind()) {
    case msg::FlightCommandKind::FREEZE:
      player_.freeze();
      what = "frozen";
      break;
    case msg::FlightCommandKind::RESUME:
      player_.resume();
      what = "resumed";
      break;
    case msg::FlightCommandKind::SCENARIO:
      if (player_.switching() || loading_.valid())
        return out_.answer(c.id(), false, "a scenario change is under way");
      loading_ = std::async(std::launch::async, [path = scenario_path(c.scenario()), r = rate_] {
        service::normal_priority();  // off the loop: not at the loop's class it inherited
        return config::load_flight_scenario(path, r);
      });
      loading_id_ = c.id();
      what = "loading scenario " + text::quoted(c.scenario(), 80);
      break;
    default:  // a kind this flight model does not know (a foreign writer, a newer IDL)
      return out_.answer(
          c.id(), false,
          "unknown flight command kind " + std::to_string(static_cast<int>(c.kind())));
  }
  // The sender by its authenticated identity (--security), and what it says it is.
  std::printf("%s: %s (from %s, says %s)\n", kName, what.c_str(),
              text::quoted(part_.sender_of(commands_in_.info()), 48).c_str(),
              text::quoted(c.source(), 64).c_str());
  std::fflush(stdout);
  if (c.kind() != msg::FlightCommandKind::SCENARIO) out_.answer(c.id(), true, "");
}

bool FlightNode::take_loaded() {
  if (!loading_.valid() || loading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return false;
  try {
    config::FlightScenario next = loading_.get();
    player_.switch_to(next.name, std::move(next.flight));  // fades to rest first
    out_.answer(loading_id_, true, "");
  } catch (const std::exception& e) {
    out_.answer(loading_id_, false, e.what());
  }
  return true;
}

bool FlightNode::start_next() {
  if (!player_.start_next_at_rest()) return false;
  std::printf("%s: %s, %zu samples\n", kName, player_.name().c_str(), player_.samples());
  std::fflush(stdout);
  return true;
}

void FlightNode::publish(const offline::FlightPlayer::Sample& s, std::int64_t now, bool due) {
  out_.motion(s.t, s.cues, {s.info->attitude, s.info->airspeed, s.info->altitude, s.cues.t}, epoch_,
              now);
  out_.phase(s.cues, {player_.frozen(), player_.name(), s.left_s}, now, due);
}

void FlightNode::report() {
  out_.motion_writer().wait_for_acks(std::chrono::milliseconds(1000));  // the last samples too
  out_.phase_writer().wait_for_acks(std::chrono::milliseconds(200));
  std::printf(
      "%s: published %llu samples, %llu late by more than half a period, longest late %.1f ms, "
      "longest write %.1f ms\n",
      kName, out_.published(), late_, static_cast<double>(longest_late_ns_) / 1e6,
      static_cast<double>(out_.longest_write_ns()) / 1e6);
}

int run(cli::Args& args) {
  Config cfg = load(args);
  if (args.has("--dump-track")) dump_track(args.get("--dump-track"), cfg.scenario.flight.track);
  const long wait_for = args.get_int("--wait-subscribers", 0, 64);
  FlightNode node(args, std::move(cfg));
  node.wait_for_subscribers(wait_for);
  node.run();
  node.report();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "Flight/turbulence model stub: publishes a scenario's aircraft motion.",
      [](cli::Args& a) {
        a.option("--scenario", "FILE.yaml", "flight scenario (configs/scenarios/)",
                 service::config_dir() + "/scenarios/touch-and-go.yaml")
            .option("--rate", "HZ", "publication rate", "500")
            .option("--wait-subscribers", "N", "wait for N aircraft-motion readers before starting",
                    "0")
            .option("--dump-track", "FILE.csv",
                    "also write the scenario's input track (offline runner format)")
            .flag("--repeat", "start the scenario again at its end, time running on")
            .flag("--realtime",
                  "SCHED_FIFO (its loop above the DDS threads) and locked memory (root or "
                  "RLIMIT_RTPRIO)")
            .option("--freeze-fade", "S",
                    "how long the cues take to fade to rest on a freeze, and back on resume", "1")
            .range("--rate", 10, 5000, "Hz")
            .range("--freeze-fade", 0, 30, "s", /*lo_open=*/true);
      },
      run, [](const cli::Args& a) { load(a); });
}
