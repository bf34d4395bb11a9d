#include "motioncue/service/recorder.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/offline/csv_columns.hpp"

namespace motioncue::service {

namespace {

using offline::CsvColumns;
constexpr auto kWhole = offline::CsvKind::kWhole;

template <typename T>
double as_real(T v) {
  return static_cast<double>(v);
}

// Every file's first columns: the sample's header.
template <typename T>
CsvColumns<T> stamped() {
  CsvColumns<T> c;
  c.add("seq", [](const T& s, std::size_t) { return as_real(s.header().seq()); })
      .add("t", [](const T& s, std::size_t) { return s.header().sample_time_s(); })
      .add("origin_ns",
           [](const T& s, std::size_t) { return as_real(s.header().origin_stamp_ns()); })
      .add("stamp_ns", [](const T& s, std::size_t) { return as_real(s.header().stamp_ns()); });
  return c;
}

CsvColumns<msg::AircraftMotion> motion_columns() {
  using M = msg::AircraftMotion;
  auto c = stamped<M>();
  c.add_each({"fx", "fy", "fz"}, [](const M& m, std::size_t i) { return m.specific_force()[i]; })
      .add_each({"p", "q", "r"}, [](const M& m, std::size_t i) { return m.body_rate()[i]; })
      .add("airspeed", [](const M& m, std::size_t) { return m.airspeed_mps(); })
      .add("altitude", [](const M& m, std::size_t) { return m.altitude_m(); })
      .add_each({"roll", "pitch", "heading"},
                [](const M& m, std::size_t i) { return m.attitude()[i]; });
  return c;
}

CsvColumns<msg::PlatformPose> pose_columns() {
  using P = msg::PlatformPose;
  std::vector<std::string> adaptive;
  for (const char* a : {"x", "y", "z"})
    for (int i = 1; i <= 4; ++i) adaptive.push_back(std::string("P_") + a + std::to_string(i));
  auto c = stamped<P>();
  c.add_each({"sx", "sy", "sz"}, [](const P& p, std::size_t i) { return p.position()[i]; })
      .add_each({"roll", "pitch", "yaw"}, [](const P& p, std::size_t i) { return p.attitude()[i]; })
      .add_each({"fpx", "fpy", "fpz"}, [](const P& p, std::size_t i) { return p.pilot_force()[i]; })
      .add_each({"wx", "wy", "wz"}, [](const P& p, std::size_t i) { return p.body_rate()[i]; })
      .add_each(adaptive, [](const P& p, std::size_t i) { return p.adaptive_p()[i]; })
      .add("rejected", [](const P& p, std::size_t) { return as_real(p.rejected_samples()); });
  return c;
}

CsvColumns<msg::ActuatorCommand> command_columns() {
  using C = msg::ActuatorCommand;
  auto c = stamped<C>();
  c.add_each("l", 6, [](const C& a, std::size_t i) { return a.length()[i]; })
      .add(
          "limited",
          [](const C& a, std::size_t) {
            return as_real(a.soft_mask() | a.rate_mask() | a.hard_mask());
          },
          kWhole)
      .add(
          "hard_mask", [](const C& a, std::size_t) { return as_real(a.hard_mask()); }, kWhole)
      .add(
          "fault", [](const C& a, std::size_t) { return as_real(a.fault()); }, kWhole)
      .add("hard_clips", [](const C& a, std::size_t) { return as_real(a.hard_clips()); });
  return c;
}

CsvColumns<msg::PlatformState> state_columns() {
  using S = msg::PlatformState;
  auto c = stamped<S>();
  c.add("tick", [](const S& s, std::size_t) { return as_real(s.tick()); })
      .add(
          "mode", [](const S& s, std::size_t) { return as_real(s.mode()); }, kWhole)
      .add_each("m", 6, [](const S& s, std::size_t i) { return s.measured()[i]; })
      .add_each({"x", "y", "z"}, [](const S& s, std::size_t i) { return s.position()[i]; })
      .add_each({"roll", "pitch", "yaw"}, [](const S& s, std::size_t i) { return s.attitude()[i]; })
      .add("faults", [](const S& s, std::size_t) { return as_real(s.faults()); })
      .add("commands_received",
           [](const S& s, std::size_t) { return as_real(s.commands_received()); })
      .add("command_seq", [](const S& s, std::size_t) { return as_real(s.command_seq()); })
      .add("command_latency_ns",
           [](const S& s, std::size_t) { return as_real(s.command_latency_ns()); })
      .add("taken", [](const S& s, std::size_t) { return as_real(s.taken_count()); })
      .add("setpoint_clips", [](const S& s, std::size_t) { return as_real(s.setpoint_clips()); })
      .add("brake_overrides", [](const S& s, std::size_t) { return as_real(s.brake_overrides()); });
  return c;
}

CsvColumns<msg::FlightPhase> phase_columns() {
  using F = msg::FlightPhase;
  auto c = stamped<F>();
  c.add(
       "on_ground", [](const F& f, std::size_t) { return as_real(f.on_ground()); }, kWhole)
      .add(
          "touchdown", [](const F& f, std::size_t) { return as_real(f.touchdown()); }, kWhole)
      .add("turbulence", [](const F& f, std::size_t) { return f.turbulence_level(); })
      .add(
          "frozen", [](const F& f, std::size_t) { return as_real(f.frozen()); }, kWhole);
  return c;
}

CsvColumns<msg::ParamStatus> status_columns() {
  using P = msg::ParamStatus;
  auto c = stamped<P>();
  c.add("target_revision", [](const P& p, std::size_t) { return as_real(p.target_revision()); })
      .add(
          "rate_limiting", [](const P& p, std::size_t) { return as_real(p.rate_limiting()); },
          kWhole)
      .add(
          "limited_count", [](const P& p, std::size_t) { return as_real(p.limited().size()); },
          kWhole);
  return c;
}

// A topic's reader, its file and the file's columns.
template <typename T, typename PubSub>
struct Recording {
  Recording(bus::Participant& p, const char* topic, const std::string& profile,
            const std::string& path, CsvColumns<T> cols)
      : reader(p, topic, profile), csv(path), columns(std::move(cols)) {
    columns.header(csv);
  }
  // The next sample, written as a row.
  bool take(T& sample) {
    if (!reader.take(sample)) return false;
    columns.write(csv, sample);
    return true;
  }
  bus::Reader<T, PubSub> reader;
  offline::CsvWriter csv;
  CsvColumns<T> columns;
};

}  // namespace

struct Recorder::Impl {
  Impl(bus::Participant& p, const std::string& dir)
      : motion(p, bus::topic::kAircraftMotion, p.stream_profile(), dir + "/aircraft_motion.csv",
               motion_columns()),
        pose(p, bus::topic::kPlatformPose, p.stream_profile(), dir + "/platform_pose.csv",
             pose_columns()),
        command(p, bus::topic::kActuatorCommand, p.stream_profile(), dir + "/actuator_command.csv",
                command_columns()),
        state(p, bus::topic::kPlatformState, p.stream_profile(), dir + "/platform_state.csv",
              state_columns()),
        phase(p, bus::topic::kFlightPhase, "state", dir + "/flight_phase.csv", phase_columns()),
        status(p, bus::topic::kParamStatus, "state", dir + "/param_status.csv", status_columns()) {}
  Recording<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion;
  Recording<msg::PlatformPose, msg::PlatformPosePubSubType> pose;
  Recording<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> command;
  Recording<msg::PlatformState, msg::PlatformStatePubSubType> state;
  Recording<msg::FlightPhase, msg::FlightPhasePubSubType> phase;
  Recording<msg::ParamStatus, msg::ParamStatusPubSubType> status;
};

Recorder::Recorder(bus::Participant& part, const std::string& out_dir) {
  ::mkdir(out_dir.c_str(), 0755);
  impl_ = std::make_unique<Impl>(part, out_dir);
}

Recorder::~Recorder() = default;

int Recorder::matched_writers() const {
  return impl_->motion.reader.matched() + impl_->pose.reader.matched() +
         impl_->command.reader.matched() + impl_->state.reader.matched();
}

bool Recorder::wait(std::chrono::nanoseconds timeout) {
  return impl_->motion.reader.wait(timeout);
}

std::size_t Recorder::take_motion() {
  Impl& r = *impl_;
  msg::AircraftMotion m;
  std::size_t n = 0;
  while (r.motion.take(m)) {
    stats_.t = m.header().sample_time_s();
    stats_.altitude = m.altitude_m();
    stats_.airspeed = m.airspeed_mps();
    ++n;
    ++counts_.motion;
  }
  return n;
}

std::size_t Recorder::take_poses() {
  Impl& r = *impl_;
  msg::PlatformPose p;
  std::size_t n = 0;
  while (r.pose.take(p)) {
    for (std::size_t i = 0; i < 3; ++i) {
      stats_.pose[i] = p.position()[i];
      stats_.pose[3 + i] = p.attitude()[i];
    }
    for (int i = 0; i < 6; ++i)
      stats_.max_abs[i] = std::max(stats_.max_abs[i], std::abs(stats_.pose[i]));
    stats_.rejected_samples = p.rejected_samples();
    stats_.filter_resets = p.filter_resets();
    stats_.washout_deadline_misses = p.deadline_misses();
    ++n;
    ++counts_.pose;
  }
  return n;
}

std::size_t Recorder::take_commands() {
  Impl& r = *impl_;
  msg::ActuatorCommand c;
  std::size_t n = 0;
  while (r.command.take(c)) {
    if ((c.soft_mask() | c.rate_mask() | c.hard_mask()) != 0) ++stats_.limited_commands;
    stats_.hard_clips = c.hard_clips();
    stats_.actuator_deadline_misses = c.deadline_misses();
    ++n;
    ++counts_.command;
  }
  return n;
}

void Recorder::take_states() {
  Impl& r = *impl_;
  msg::PlatformState s;
  while (r.state.take(s)) {
    stats_.mode = static_cast<int>(s.mode());
    for (std::size_t i = 0; i < 3; ++i) {
      stats_.achieved[i] = s.position()[i];
      stats_.achieved[3 + i] = s.attitude()[i];
    }
    stats_.faults = s.faults();
    stats_.setpoint_clips = s.setpoint_clips();
    stats_.overruns = s.overruns();
    stats_.brake_overrides = s.brake_overrides();
    stats_.commands_received = s.commands_received();
    if (s.commands_received() > 0)
      stats_.max_latency_ns = std::max<long long>(stats_.max_latency_ns, s.command_latency_ns());
    ++counts_.state;
  }
}

void Recorder::take_phases() {
  Impl& r = *impl_;
  msg::FlightPhase f;
  while (r.phase.take(f)) {
    stats_.scenario_left = f.scenario_left_s();
    stats_.frozen = f.frozen();
    ++counts_.phase;
  }
}

void Recorder::take_status() {
  Impl& r = *impl_;
  msg::ParamStatus ps;
  while (r.status.take(ps)) {
    ++counts_.param_status;
  }
}

// Every sample waiting, topic by topic; the stream samples (motion, poses, commands) counted.
std::size_t Recorder::poll() {
  const std::size_t n = take_motion() + take_poses() + take_commands();
  take_states();
  take_phases();
  take_status();
  return n;
}

bool Recorder::chain_matched() const {
  const Impl& r = *impl_;
  return r.pose.reader.matched() > 0 && r.command.reader.matched() > 0 &&
         r.state.reader.matched() > 0;
}

void Recorder::close() {
  Impl& r = *impl_;
  for (auto* w :
       {&r.motion.csv, &r.pose.csv, &r.command.csv, &r.state.csv, &r.phase.csv, &r.status.csv})
    w->close();
}

}  // namespace motioncue::service
