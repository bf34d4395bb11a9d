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
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/supervisor/supervisor.hpp"
#include "motioncue/text/quote.hpp"
#include "motioncue/washout/param_schema.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-supervisor";

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A whole set from a request (SI, as every value on the wire).
bool set_from_request(const msg::SetAll& r, supervisor::NamedSet& out, std::string* why) {
  out.name = r.set_name();
  return service::plain_name("set name", r.set_name(), why) &&
         service::params_from(r.params(), r.cost_order(), out.params, why);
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

// The supervisor service: the core (supervisor::Supervisor) owns the target set; this node reads
// requests and phases, publishes the targets on each change and the status.
class SupervisorNode {
 public:
  SupervisorNode(cli::Args& args, const Config& cfg);
  SupervisorNode(const SupervisorNode&) = delete;
  SupervisorNode& operator=(const SupervisorNode&) = delete;
  void run();  // each 20 ms, until a stop is requested

 private:
  bool take_requests();  // 1
  supervisor::Result answer(msg::ParamRequest& req);
  supervisor::Result select_pilot(const std::string& name, const supervisor::Origin& from);
  bool take_phases();  // 2
  void publish_targets();
  void publish_status(std::int64_t now);  // 3

  const double dt_;
  supervisor::Supervisor sup_;
  bus::Participant part_;
  bus::Reader<msg::ParamRequest, msg::ParamRequestPubSubType> requests_;
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phases_;
  bus::Writer<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_out_;
  bus::Writer<msg::SupervisorStatus, msg::SupervisorStatusPubSubType> status_out_;
  msg::ParamTargets targets_;
  msg::SupervisorStatus st_;
  msg::ParamRequest req_;
  msg::FlightPhase phase_;
  std::uint64_t published_changes_ = 0;
  std::int64_t next_status_ = 0;
};

SupervisorNode::SupervisorNode(cli::Args& args, const Config& cfg)
    : dt_(cfg.dt),
      sup_({cfg.initial.configuration, cfg.initial.params}, cfg.dt, cfg.schedule),
      part_(service::participant_options(args, kName)),
      requests_(part_, bus::topic::kParamRequest, "command"),
      phases_(part_, bus::topic::kFlightPhase, "state"),
      targets_out_(part_, bus::topic::kParamTargets, "state"),
      status_out_(part_, bus::topic::kSupervisorStatus, "state") {
  sup_.set_pilot_name(cfg.pilot);
  st_.pilot(cfg.pilot);
  publish_targets();
  service::announce_ready(kName);
}

void SupervisorNode::run() {
  while (!runtime::stop_requested()) {
    bool changed = take_requests();
    changed |= take_phases();
    const std::int64_t now = runtime::monotonic_ns();
    if (changed || now >= next_status_) publish_status(now);
    runtime::sleep_until_ns(now + 20'000'000);
  }
}

// Another pilot, asked for by the instructor: the profile from this computer's configs/pilots/
// (the name must be a plain name: no path), loaded and checked whole before anything changes.
supervisor::Result SupervisorNode::select_pilot(const std::string& name,
                                                const supervisor::Origin& from) {
  std::string why;
  if (!service::plain_name("pilot", name, &why) || name.find('/') != std::string::npos ||
      name[0] == '.')
    return {false, why.empty() ? "pilot " + text::quoted(name) + " is not a profile name" : why};
  try {
    const config::PilotProfile prof =
        config::load_pilot(service::config_dir() + "/pilots/" + name + ".yaml");
    const config::ParamSetFile set = config::load_param_set(prof.params, dt_);
    std::optional<supervisor::Schedule> sched;
    if (!prof.schedule.empty()) sched = config::load_schedule(prof.schedule, dt_);
    return sup_.select_pilot(prof.pilot, {set.configuration, set.params}, std::move(sched), from);
  } catch (const std::exception& e) {
    return {false, e.what()};
  }
}

supervisor::Result SupervisorNode::answer(msg::ParamRequest& req) {
  const auto origin = [&] {
    return supervisor::Origin{part_.sender_of(requests_.info()), req.source(), wall_ns()};
  };
  std::string bad;
  if (!service::plain_name("source", req.source(), &bad)) {
    req.source("?");
    return {false, bad};  // nothing it says is echoed whole
  }
  const msg::ParamChange& change = req.change();
  switch (change._d()) {
    case msg::ParamRequestKind::SET_ONE:
      return sup_.set_one(change.set_one().name(), change.set_one().value(), origin());
    case msg::ParamRequestKind::SELECT_PILOT:
      return select_pilot(change.select_pilot().pilot(), origin());
    case msg::ParamRequestKind::SET_ALL: {
      supervisor::NamedSet set;
      std::string why;
      return set_from_request(change.set_all(), set, &why) ? sup_.set_all(set, origin())
                                                           : supervisor::Result{false, why};
    }
    default:
      return {false, "unknown request kind " + std::to_string(static_cast<unsigned>(change._d()))};
  }
}

// Each request validated as a set, applied whole (a new revision published) or refused; either
// way acked in the status with a reason.
bool SupervisorNode::take_requests() {
  bool any = false;
  while (requests_.take(req_)) {
    const supervisor::Result r = answer(req_);
    service::answer(st_.ack(), req_.id(), r.accepted, r.reason);
    // The sender by its authenticated identity (--security), and what it says it is.
    std::printf("%s: request %llu from %s (says %s) %s%s\n", kName,
                static_cast<unsigned long long>(req_.id()),
                part_.sender_of(requests_.info()).c_str(), req_.source().c_str(),
                r.accepted ? "applied" : "refused: ", r.reason.c_str());
    if (r.accepted) publish_targets();
    any = true;
  }
  return any;
}

// The flight phase flags: the schedule may switch the target set.
bool SupervisorNode::take_phases() {
  bool any = false;
  while (phases_.take(phase_)) {
    if (sup_.on_phase({phase_.on_ground(), phase_.touchdown(), phase_.turbulence_level()},
                      wall_ns()))
      publish_targets();
    any = true;
  }
  return any;
}

void SupervisorNode::publish_targets() {
  targets_.header().seq(targets_.header().seq() + 1);
  targets_.header().stamp_ns(runtime::monotonic_ns());
  targets_.revision(sup_.revision());
  targets_.set_name(sup_.target().name);
  targets_.cost_order(service::wire_cost_order(sup_.target().params.cost_order));
  service::fill_params(targets_.params(), sup_.target().params);
  targets_out_.write(targets_);
  std::printf("%s: target %s, revision %llu (%s)\n", kName, sup_.target().name.c_str(),
              static_cast<unsigned long long>(sup_.revision()), sup_.phase().c_str());
  std::fflush(stdout);
}

// On every change and every second; the history only when it changed.
void SupervisorNode::publish_status(std::int64_t now) {
  st_.header().seq(st_.header().seq() + 1);
  st_.header().stamp_ns(now);
  st_.active_set(sup_.target().name);
  st_.schedule_phase(sup_.phase());
  st_.pilot(sup_.pilot());
  st_.modified(sup_.modified());
  if (sup_.changes() != published_changes_) {
    published_changes_ = sup_.changes();
    st_.history().clear();
    for (const supervisor::Change& c : sup_.history()) {
      msg::ChangeRecord rec;
      rec.wall_time_ns(c.origin.wall_ns);
      rec.who(c.origin.who);
      rec.source(c.origin.source);
      rec.what(c.what);
      st_.history().push_back(rec);
    }
  }
  status_out_.write(st_);
  next_status_ = now + 1'000'000'000;
}

int run(cli::Args& args) {
  SupervisorNode node(args, load(args));
  node.run();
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
