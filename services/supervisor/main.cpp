// motioncue-supervisor: owns the washout's target parameter set.
//
// At start: the set (and schedule) from --pilot's profile, or from --params / --schedule;
// published as the target (reliable, transient local: a washout that starts later gets it).
// Then each cycle (20 ms):
//  1. parameter requests (one parameter or a whole set): validated as a set, applied whole
//     (new revision published) or refused; either way acked in the status with a reason;
//  2. flight phase flags: the schedule may switch the target set;
//  3. the status, on every change and every second.
// The washout ramps every change through eq. (5): nothing here steps the motion.
#include <chrono>
#include <cstdio>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "motioncue/config/supervisor_yaml.hpp"
#include "motioncue/files/quote.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/supervisor/supervisor.hpp"
#include "motioncue/washout/param_schema.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-supervisor";

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A whole set from a request (file units, as in a set file) into SI.
bool set_from_request(const msg::ParamRequest& r, supervisor::NamedSet& out, std::string* why) {
  std::vector<msg::Param> si = r.params();
  for (auto& p : si) {
    const auto* spec = washout::ParamSchema::instance().find(p.name());
    if (spec != nullptr) p.value(p.value() * spec->to_si);
  }
  out.name = r.set_name();
  return service::plain_name("set name", r.set_name(), why) &&
         service::params_from(si, r.cost_order(), out.params, why);
}

// What the supervisor loads before its participant (and --check validates): the pilot's profile,
// its set and schedule, or those given.
struct Config {
  double dt = 0;
  std::string pilot = "none";
  config::ParamSetFile initial;
  std::optional<supervisor::Schedule> schedule;
};
Config load(const cli::Args& args) {
  Config c;
  c.dt = service::nominal_step(args);
  std::string params_path = args.get("--params"), schedule_path;
  if (args.has("--pilot")) {
    const config::PilotProfile prof =
        config::load_pilot(service::config_dir() + "/pilots/" + args.get("--pilot") + ".yaml");
    c.pilot = prof.pilot;
    params_path = prof.params;
    schedule_path = prof.schedule;
  }
  if (args.has("--params")) params_path = args.get("--params");
  if (args.has("--schedule")) schedule_path = args.get("--schedule");
  c.initial = config::load_param_set(params_path, c.dt);
  if (!schedule_path.empty()) c.schedule = config::load_schedule(schedule_path, c.dt);
  return c;
}

int run(cli::Args& args) {
  const Config cfg = load(args);
  const double dt = cfg.dt;
  const std::string& pilot = cfg.pilot;
  const config::ParamSetFile& initial = cfg.initial;
  const std::optional<supervisor::Schedule>& schedule = cfg.schedule;
  supervisor::Supervisor sup({initial.configuration, initial.params}, dt, schedule);
  sup.set_pilot_name(pilot);
  // Another pilot, asked for by the instructor: the profile from this computer's configs/pilots/
  // (the name must be a plain name: no path), loaded and checked whole before anything changes.
  const auto select_pilot = [&](const std::string& name,
                                const supervisor::Origin& from) -> supervisor::Result {
    std::string why;
    if (!service::plain_name("pilot", name, &why) || name.find('/') != std::string::npos ||
        name[0] == '.')
      return {false, why.empty() ? "pilot " + files::quoted(name) + " is not a profile name" : why};
    try {
      const config::PilotProfile prof =
          config::load_pilot(service::config_dir() + "/pilots/" + name + ".yaml");
      const config::ParamSetFile set = config::load_param_set(prof.params, dt);
      std::optional<supervisor::Schedule> sched;
      if (!prof.schedule.empty()) sched = config::load_schedule(prof.schedule, dt);
      return sup.select_pilot(prof.pilot, {set.configuration, set.params}, std::move(sched), from);
    } catch (const std::exception& e) {
      return {false, e.what()};
    }
  };

  bus::Participant part(service::participant_options(args, kName));
  bus::Reader<msg::ParamRequest, msg::ParamRequestPubSubType> requests(
      part, bus::topic::kParamRequest, "command");
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phases(part, bus::topic::kFlightPhase,
                                                                   "state");
  bus::Writer<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_out(
      part, bus::topic::kParamTargets, "state");
  bus::Writer<msg::SupervisorStatus, msg::SupervisorStatusPubSubType> status_out(
      part, bus::topic::kSupervisorStatus, "state");

  msg::ParamTargets targets;
  msg::SupervisorStatus st;
  st.pilot(pilot);
  auto publish_targets = [&] {
    targets.header().seq(targets.header().seq() + 1);
    targets.header().stamp_ns(bus::monotonic_ns());
    targets.revision(sup.revision());
    targets.set_name(sup.target().name);
    targets.cost_order(std::string(washout::cost_order_name(sup.target().params.cost_order)));
    service::fill_params(targets.params(), sup.target().params);
    targets_out.write(targets);
    std::printf("%s: target %s, revision %llu (%s)\n", kName, sup.target().name.c_str(),
                static_cast<unsigned long long>(sup.revision()), sup.phase().c_str());
    std::fflush(stdout);
  };
  publish_targets();
  service::announce_ready(kName);

  msg::ParamRequest req;
  msg::FlightPhase phase;
  std::uint64_t published_changes = 0;
  std::int64_t next_status = 0;
  while (!bus::stop_requested()) {
    bool changed = false;
    while (requests.take(req)) {  // 1
      const auto origin = [&] {
        return supervisor::Origin{part.sender_of(requests.info()), req.source(), wall_ns()};
      };
      supervisor::Result r;
      std::string bad;
      if (!service::plain_name("source", req.source(), &bad)) {
        r = {false, bad};  // nothing it says is echoed whole
        req.source("?");
      } else if (req.kind() == msg::ParamRequestKind::SET_ONE) {
        r = sup.set_one(req.name(), req.value(), origin());
      } else if (req.kind() == msg::ParamRequestKind::SELECT_PILOT) {
        r = select_pilot(req.name(), origin());
      } else if (req.kind() != msg::ParamRequestKind::SET_ALL) {
        r = {false, "unknown request kind " + std::to_string(static_cast<unsigned>(req.kind()))};
      } else {
        supervisor::NamedSet set;
        std::string why;
        r = set_from_request(req, set, &why) ? sup.set_all(set, origin())
                                             : supervisor::Result{false, why};
      }
      st.last_request_id(req.id());
      st.last_request_accepted(r.accepted);
      st.last_request_reason(r.reason);
      // The sender by its authenticated identity (--security), and what it says it is.
      std::printf("%s: request %llu from %s (says %s) %s%s\n", kName,
                  static_cast<unsigned long long>(req.id()),
                  part.sender_of(requests.info()).c_str(), req.source().c_str(),
                  r.accepted ? "applied" : "refused: ", r.reason.c_str());
      if (r.accepted) publish_targets();
      changed = true;
    }
    while (phases.take(phase)) {  // 2
      if (sup.on_phase({phase.on_ground(), phase.touchdown(), phase.turbulence_level()}, wall_ns()))
        publish_targets();
      changed = true;
    }
    const std::int64_t now = bus::monotonic_ns();
    if (changed || now >= next_status) {  // 3
      st.header().seq(st.header().seq() + 1);
      st.header().stamp_ns(now);
      st.active_set(sup.target().name);
      st.schedule_phase(sup.phase());
      st.pilot(sup.pilot());
      st.modified(sup.modified());
      if (sup.changes() != published_changes) {  // the history only when it changed
        published_changes = sup.changes();
        st.history().clear();
        for (const supervisor::Change& c : sup.history()) {
          msg::ChangeRecord rec;
          rec.wall_time_ns(c.origin.wall_ns);
          rec.who(c.origin.who);
          rec.source(c.origin.source);
          rec.what(c.what);
          st.history().push_back(rec);
        }
      }
      status_out.write(st);
      next_status = now + 1'000'000'000;
    }
    bus::sleep_until_ns(now + 20'000'000);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName,
      "Supervisor: owns the washout's target set; validates change requests; switches sets on "
      "flight phase flags.",
      [](cli::Args& a) {
        a.option("--params", "FILE.yaml", "the parameter set to start with",
                 service::config_dir() + "/washout/AW4G.yaml")
            .option("--schedule", "FILE.yaml", "flight phase schedule (configs/schedules/)")
            .option("--pilot", "NAME",
                    "pilot profile configs/pilots/NAME.yaml: preferred set and schedule")
            .option("--rate", "HZ", "the washout's rate, for the stability check", "500");
      },
      run, [](const cli::Args& a) { load(a); });
}
