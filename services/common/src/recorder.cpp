#include "motioncue/service/recorder.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/offline/csv.hpp"

namespace motioncue::service {

namespace {

template <std::size_t N>
void values(offline::CsvWriter& w, const std::array<double, N>& a) {
  for (double v : a) w.value(v);
}

void header(offline::CsvWriter& w, const msg::Header& h) {
  w.value(static_cast<double>(h.seq()));
  w.value(h.sample_time_s());
  w.value(static_cast<double>(h.origin_stamp_ns()));
  w.value(static_cast<double>(h.stamp_ns()));
}

std::vector<std::string> cols(std::vector<std::string> c) {
  c.insert(c.begin(), {"seq", "t", "origin_ns", "stamp_ns"});
  return c;
}

}  // namespace

struct Recorder::Impl {
  Impl(bus::Participant& p, const std::string& dir)
      : motion(p, bus::topic::kAircraftMotion, p.stream_profile()),
        pose(p, bus::topic::kPlatformPose, p.stream_profile()),
        command(p, bus::topic::kActuatorCommand, p.stream_profile()),
        state(p, bus::topic::kPlatformState, p.stream_profile()),
        phase(p, bus::topic::kFlightPhase, "state"),
        status(p, bus::topic::kParamStatus, "state"),
        motion_csv(dir + "/aircraft_motion.csv"),
        pose_csv(dir + "/platform_pose.csv"),
        command_csv(dir + "/actuator_command.csv"),
        state_csv(dir + "/platform_state.csv"),
        phase_csv(dir + "/flight_phase.csv"),
        status_csv(dir + "/param_status.csv") {
    motion_csv.header(cols(
        {"fx", "fy", "fz", "p", "q", "r", "airspeed", "altitude", "roll", "pitch", "heading"}));
    std::vector<std::string> pc{"sx",  "sy",  "sz",  "roll", "pitch", "yaw",
                                "fpx", "fpy", "fpz", "wx",   "wy",    "wz"};
    for (const char* a : {"x", "y", "z"})
      for (int i = 1; i <= 4; ++i) pc.push_back(std::string("P_") + a + std::to_string(i));
    pc.push_back("rejected");
    pose_csv.header(cols(pc));
    std::vector<std::string> cc;
    for (int i = 1; i <= 6; ++i) cc.push_back("l" + std::to_string(i));
    for (const char* c : {"limited", "hard_mask", "fault", "hard_clips"}) cc.push_back(c);
    command_csv.header(cols(cc));
    std::vector<std::string> sc{"tick", "mode"};
    for (int i = 1; i <= 6; ++i) sc.push_back("m" + std::to_string(i));
    for (const char* c :
         {"x", "y", "z", "roll", "pitch", "yaw", "faults", "commands_received", "command_seq",
          "command_latency_ns", "taken", "setpoint_clips", "brake_overrides"})
      sc.push_back(c);
    state_csv.header(cols(sc));
    phase_csv.header(cols({"on_ground", "touchdown", "turbulence", "frozen"}));
    status_csv.header(cols({"target_revision", "rate_limiting", "limited_count"}));
  }
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion;
  bus::Reader<msg::PlatformPose, msg::PlatformPosePubSubType> pose;
  bus::Reader<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> command;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state;
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phase;
  bus::Reader<msg::ParamStatus, msg::ParamStatusPubSubType> status;
  offline::CsvWriter motion_csv, pose_csv, command_csv, state_csv, phase_csv, status_csv;
};

Recorder::Recorder(bus::Participant& part, const std::string& out_dir) {
  ::mkdir(out_dir.c_str(), 0755);
  impl_ = std::make_unique<Impl>(part, out_dir);
}

Recorder::~Recorder() = default;

int Recorder::matched_writers() const {
  return impl_->motion.matched() + impl_->pose.matched() + impl_->command.matched() +
         impl_->state.matched();
}

bool Recorder::wait(std::chrono::nanoseconds timeout) {
  return impl_->motion.wait(timeout);
}

std::size_t Recorder::take_motion() {
  Impl& r = *impl_;
  msg::AircraftMotion m;
  std::size_t n = 0;
  while (r.motion.take(m)) {
    header(r.motion_csv, m.header());
    values(r.motion_csv, m.specific_force());
    values(r.motion_csv, m.body_rate());
    r.motion_csv.value(m.airspeed_mps());
    r.motion_csv.value(m.altitude_m());
    values(r.motion_csv, m.attitude());
    r.motion_csv.end_row();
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
    header(r.pose_csv, p.header());
    values(r.pose_csv, p.position());
    values(r.pose_csv, p.attitude());
    values(r.pose_csv, p.pilot_force());
    values(r.pose_csv, p.body_rate());
    values(r.pose_csv, p.adaptive_p());
    r.pose_csv.value(static_cast<double>(p.rejected_samples()));
    r.pose_csv.end_row();
    for (std::size_t i = 0; i < 3; ++i) {
      stats_.pose[i] = p.position()[i];
      stats_.pose[3 + i] = p.attitude()[i];
    }
    for (int i = 0; i < 6; ++i)
      stats_.max_abs[i] = std::max(stats_.max_abs[i], std::abs(stats_.pose[i]));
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
    header(r.command_csv, c.header());
    values(r.command_csv, c.length());
    r.command_csv.value(static_cast<unsigned>(c.soft_mask() | c.rate_mask() | c.hard_mask()));
    r.command_csv.value(static_cast<unsigned>(c.hard_mask()));
    r.command_csv.value(static_cast<unsigned>(c.fault()));
    r.command_csv.value(static_cast<double>(c.hard_clips()));
    r.command_csv.end_row();
    if ((c.soft_mask() | c.rate_mask() | c.hard_mask()) != 0) ++stats_.limited_commands;
    stats_.hard_clips = c.hard_clips();
    ++n;
    ++counts_.command;
  }
  return n;
}

void Recorder::take_states() {
  Impl& r = *impl_;
  msg::PlatformState s;
  while (r.state.take(s)) {
    header(r.state_csv, s.header());
    r.state_csv.value(static_cast<double>(s.tick()));
    r.state_csv.value(static_cast<unsigned>(s.mode()));
    values(r.state_csv, s.measured());
    values(r.state_csv, s.position());
    values(r.state_csv, s.attitude());
    r.state_csv.value(static_cast<double>(s.faults()));
    r.state_csv.value(static_cast<double>(s.commands_received()));
    r.state_csv.value(static_cast<double>(s.command_seq()));
    r.state_csv.value(static_cast<double>(s.command_latency_ns()));
    r.state_csv.value(static_cast<double>(s.taken_count()));
    r.state_csv.value(static_cast<double>(s.setpoint_clips()));
    r.state_csv.value(static_cast<double>(s.brake_overrides()));
    r.state_csv.end_row();
    stats_.mode = static_cast<int>(s.mode());
    for (std::size_t i = 0; i < 3; ++i) {
      stats_.achieved[i] = s.position()[i];
      stats_.achieved[3 + i] = s.attitude()[i];
    }
    stats_.faults = s.faults();
    stats_.setpoint_clips = s.setpoint_clips();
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
    header(r.phase_csv, f.header());
    r.phase_csv.value(static_cast<unsigned>(f.on_ground()));
    r.phase_csv.value(static_cast<unsigned>(f.touchdown()));
    r.phase_csv.value(f.turbulence_level());
    r.phase_csv.value(static_cast<unsigned>(f.frozen()));
    r.phase_csv.end_row();
    stats_.scenario_left = f.scenario_left_s();
    stats_.frozen = f.frozen();
    ++counts_.phase;
  }
}

void Recorder::take_status() {
  Impl& r = *impl_;
  msg::ParamStatus ps;
  while (r.status.take(ps)) {
    header(r.status_csv, ps.header());
    r.status_csv.value(static_cast<double>(ps.target_revision()));
    r.status_csv.value(static_cast<unsigned>(ps.rate_limiting()));
    r.status_csv.value(static_cast<unsigned>(ps.limited().size()));
    r.status_csv.end_row();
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
  return r.pose.matched() > 0 && r.command.matched() > 0 && r.state.matched() > 0;
}

void Recorder::close() {
  Impl& r = *impl_;
  for (auto* w :
       {&r.motion_csv, &r.pose_csv, &r.command_csv, &r.state_csv, &r.phase_csv, &r.status_csv})
    w->close();
}

}  // namespace motioncue::service
