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
#include "motioncue/files/quote.hpp"
#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/freeze.hpp"
#include "motioncue/service/match_watch.hpp"
#include "motioncue/service/service.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-flight";
constexpr std::size_t kReasonBytes = 200;  // of a refusal's reason, on the wire and in the log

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
  const double rate = args.get_double("--rate");
  if (!(rate >= 10 && rate <= 5000)) args.fail("--rate", "must be in [10, 5000] Hz");
  const double fade = args.get_double("--freeze-fade");
  if (!(fade > 0 && fade <= 30)) args.fail("--freeze-fade", "must be in (0, 30] s");
  args.get_int("--wait-subscribers", 0, 64);
  // A file, or a name in configs/scenarios/, as the instructor's SCENARIO command takes it.
  return {rate, fade, config::load_flight_scenario(scenario_path(args.get("--scenario")), rate)};
}

int run(cli::Args& args) {
  Config cfg = load(args);
  const double rate = cfg.rate, fade = cfg.fade;
  config::FlightScenario sc = std::move(cfg.scenario);
  const auto& samples = sc.flight.track.samples;
  if (args.has("--dump-track")) dump_track(args.get("--dump-track"), sc.flight.track);
  const long wait_for = args.get_int("--wait-subscribers", 0, 64);

  service::RealtimeStart realtime(args, kName);  // before the participant
  bus::Participant part(service::participant_options(args, kName));
  bus::Writer<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion_out(
      part, bus::topic::kAircraftMotion, part.stream_profile());
  bus::Writer<msg::FlightPhase, msg::FlightPhasePubSubType> phase_out(
      part, bus::topic::kFlightPhase, "state");
  bus::Reader<msg::FlightCommand, msg::FlightCommandPubSubType> commands_in(
      part, bus::topic::kFlightCommand, "command", /*listen=*/true);
  realtime.raise_new_threads();  // the participant's threads, not this one
  service::announce_ready(kName);
  // Says on the log, until it has, when a peer it needs is not to be seen (discovery).
  service::MatchWatch seen(kName, {{"aircraft-motion readers (motioncue-washout)", "washout",
                                    [&] { return motion_out.matched(); }}});

  service::raise_loop_priority(args, kName, service::kFlightPriority);
  const std::int64_t give_up = bus::monotonic_ns() + 30'000'000'000;
  while (motion_out.matched() < wait_for && !bus::stop_requested()) {
    if (bus::monotonic_ns() > give_up)
      throw std::runtime_error("subscribers did not appear within 30 s");
    bus::sleep_until_ns(bus::monotonic_ns() + 10'000'000);
  }
  std::printf("%s: %s, %zu samples at %.6g Hz\n", kName, sc.name.c_str(), samples.size(), rate);
  std::fflush(stdout);

  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  msg::AircraftMotion m;
  m.header().epoch(service::new_epoch());  // this run's: every stage follows a restart at once
  msg::FlightPhase phase;
  phase.scenario(sc.name);
  unsigned long long late = 0;
  std::int64_t longest_late_ns = 0, longest_write_ns = 0;  // the worst hold-ups, and where
  const bool repeat = args.has("--repeat");
  double t_offset = 0;
  offline::FlightFreeze freeze(fade);
  unsigned long long held_ticks = 0;  // periods the track held its sample (frozen)
  msg::FlightCommand fc;
  // A scenario change: loaded off the loop thread (making a track takes a while), then flown
  // once the cues have faded to rest, from its start, time running on.
  std::future<config::FlightScenario> loading;
  unsigned long long loading_id = 0;
  std::optional<config::FlightScenario> next;
  bool held_by_instructor = false;  // FREEZE, until RESUME (a scenario change holds it too)
  double t_last = 0;                // the last sample time published
  auto answer = [&](unsigned long long id, bool ok, const std::string& why) {
    phase.last_command_id(id);
    phase.last_command_accepted(ok);
    phase.last_command_reason(files::escaped(why, kReasonBytes));  // bounded on the wire too
    if (!ok)
      std::printf("%s: command %llu refused: %s\n", kName, id, phase.last_command_reason().c_str());
  };
  auto carry_out = [&](const msg::FlightCommand& c) {
    std::string what;
    switch (c.kind()) {
      case msg::FlightCommandKind::FREEZE:
        held_by_instructor = true;
        freeze.freeze();
        what = "frozen";
        break;
      case msg::FlightCommandKind::RESUME:
        held_by_instructor = false;
        if (!next) freeze.resume();  // otherwise once the new scenario starts
        what = "resumed";
        break;
      case msg::FlightCommandKind::SCENARIO:
        if (next || loading.valid()) return answer(c.id(), false, "a scenario change is under way");
        loading = std::async(std::launch::async, [path = scenario_path(c.scenario()), rate] {
          service::normal_priority();  // off the loop: not at the loop's class it inherited
          return config::load_flight_scenario(path, rate);
        });
        loading_id = c.id();
        what = "loading scenario " + files::quoted(c.scenario(), 80);
        break;
      default:  // a kind this flight model does not know (a foreign writer, a newer IDL)
        return answer(c.id(), false,
                      "unknown flight command kind " + std::to_string(static_cast<int>(c.kind())));
    }
    std::printf("%s: %s (from %s)\n", kName, what.c_str(), files::quoted(c.source(), 64).c_str());
    std::fflush(stdout);
    if (c.kind() != msg::FlightCommandKind::SCENARIO) answer(c.id(), true, "");
  };
  std::int64_t deadline = bus::monotonic_ns();
  std::size_t k = 0;
  bool first = true;
  std::uint32_t was_unseen = 0;
  std::int64_t next_phase_ns = 0;  // the phase is written on change and twice a second: a
                                   // heartbeat, so that a console sees when the flight stops
  while (!bus::stop_requested()) {
    if (k == samples.size()) {
      if (!repeat) break;
      k = 0;
      t_offset += static_cast<double>(samples.size()) / rate;
    }
    bus::sleep_until_ns(deadline);
    bool acked = false;
    while (commands_in.take(fc)) carry_out(fc), acked = true;
    if (loading.valid() && loading.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      try {
        next = loading.get();
        freeze.freeze();  // fade to rest first
        answer(loading_id, true, "");
      } catch (const std::exception& e) {
        answer(loading_id, false, e.what());
      }
      acked = true;
    }
    if (next && freeze.weight() == 1) {  // at rest: fly the new scenario from its start
      sc = std::move(*next);
      next.reset();
      k = 0;
      t_offset = t_last + 1.0 / rate - samples[0].t;
      held_ticks = 0;
      phase.scenario(sc.name);
      if (!held_by_instructor) freeze.resume();
      std::printf("%s: %s, %zu samples\n", kName, sc.name.c_str(), samples.size());
      std::fflush(stdout);
      acked = true;
    }
    const offline::AircraftSample s = freeze.step(samples[k], 1.0 / rate);
    const offline::InfoSample& info = sc.flight.info[k];
    const std::int64_t now = bus::monotonic_ns();
    if (now > deadline + period_ns / 2) ++late;
    longest_late_ns = std::max(longest_late_ns, now - deadline);
    // Held up (a write waited on a reader that died): go on from now rather than in a burst.
    if (now > deadline + 5 * period_ns) deadline = now;
    m.header().seq(m.header().seq() + 1);
    t_last = s.t + t_offset + static_cast<double>(held_ticks) / rate;
    m.header().sample_time_s(t_last);
    m.header().origin_stamp_ns(now);
    m.header().stamp_ns(now);
    for (std::size_t i = 0; i < 3; ++i) {
      m.specific_force()[i] = s.f[static_cast<Eigen::Index>(i)];
      m.body_rate()[i] = s.w[static_cast<Eigen::Index>(i)];
      m.attitude()[i] = info.attitude[static_cast<Eigen::Index>(i)];
    }
    m.airspeed_mps(info.airspeed);
    m.altitude_m(info.altitude);
    motion_out.write(m);
    longest_write_ns = std::max(longest_write_ns, bus::monotonic_ns() - now);
    const std::uint32_t unseen = seen.missing();
    if (first || acked || unseen != was_unseen || s.on_ground != phase.on_ground() ||
        s.touchdown != phase.touchdown() || s.turbulence != phase.turbulence_level() ||
        now >= next_phase_ns) {
      next_phase_ns = now + 500'000'000;
      phase.header() = m.header();
      phase.on_ground(s.on_ground);
      phase.touchdown(s.touchdown);
      phase.turbulence_level(s.turbulence);
      phase.frozen(freeze.frozen());
      phase.scenario_left_s(static_cast<double>(samples.size() - 1 - k) / rate);
      if (unseen != was_unseen) phase.unseen(seen.peers(unseen));
      was_unseen = unseen;
      const std::int64_t before = bus::monotonic_ns();
      phase_out.write(phase);
      longest_write_ns = std::max(longest_write_ns, bus::monotonic_ns() - before);
      first = false;
    }
    if (freeze.track_runs())
      ++k;
    else
      ++held_ticks;
    deadline += period_ns;
  }
  motion_out.wait_for_acks(std::chrono::milliseconds(1000));  // deliver the last samples too
  phase_out.wait_for_acks(std::chrono::milliseconds(200));
  std::printf(
      "%s: published %llu samples, %llu late by more than half a period, longest late %.1f ms, "
      "longest write %.1f ms\n",
      kName, static_cast<unsigned long long>(m.header().seq()), late,
      static_cast<double>(longest_late_ns) / 1e6, static_cast<double>(longest_write_ns) / 1e6);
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
                    "how long the cues take to fade to rest on a freeze, and back on resume", "1");
      },
      run, [](const cli::Args& a) { load(a); });
}
