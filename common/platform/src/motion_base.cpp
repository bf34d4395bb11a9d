#include "motioncue/platform/motion_base.hpp"

#include <algorithm>
#include <cmath>

namespace motioncue::platform {

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::kParked:
      return "PARKED";
    case Mode::kEngaging:
      return "ENGAGING";
    case Mode::kEngaged:
      return "ENGAGED";
    case Mode::kSettling:
      return "SETTLING";
    case Mode::kFault:
      return "FAULT";
  }
  return "?";
}

Lengths park_lengths(const Geometry& g) {
  Lengths l;
  l.fill(g.min_length + g.profile.park_margin);
  return l;
}

SimulatedDriver::SimulatedDriver(const Geometry& g, const Lengths& initial) : g_(g) {
  fb_.length = initial;
}

void SimulatedDriver::write(const Lengths& setpoint, double dt) {
  if (!(dt > 0 && dt < 1)) return;  // a hardware driver would not integrate either
  const ServoParams& s = g_.servo;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    double& x = fb_.length[i];
    double& v = fb_.velocity[i];
    const double a =
        std::clamp(s.bandwidth * s.bandwidth * (setpoint[i] - x) - 2 * s.damping * s.bandwidth * v,
                   -s.max_acceleration, s.max_acceleration);
    v = std::clamp(v + dt * a, -s.max_velocity, s.max_velocity);
    x += dt * v;
  }
}

namespace {

bool finite(const Lengths& l) {
  for (double x : l)
    if (!std::isfinite(x)) return false;
  return true;
}

// Quintic smoothstep: 0 to 1 with zero slope and curvature at both ends.
double smoothstep5(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 + u * (-15 + 6 * u));
}

}  // namespace

MotionBase::MotionBase(const Geometry& g, ActuatorDriver& driver)
    : g_(g), driver_(driver), fk_(g), cmd_fk_(g), park_(park_lengths(g)) {
  lim_.max_velocity = g.max_velocity;
  lim_.max_acceleration = g.max_acceleration;
  lim_.jerk = g.profile.brake_jerk;
  lim_.lo = g.min_length + g.end_margin;
  lim_.hi = g.max_length - g.end_margin;
  st_.feedback = driver_.read();
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    // A driver that starts outside the stroke is held at the nearest end until it is moved.
    const double x = std::clamp(st_.feedback.length[i], g.min_length, g.max_length);
    ref_[i] = {std::isfinite(x) ? x : g.neutral[i], 0, 0};
    st_.setpoint[i] = ref_[i].x;
  }
}

void MotionBase::start_profile(const std::vector<Lengths>& targets) {
  if (&targets != &targets_) targets_ = targets;
  braking_ = false;
  for (const auto& r : ref_) braking_ = braking_ || r.v != 0 || r.a != 0;
  planned_ = false;  // run_profile() plans once the reference is at rest
}

void MotionBase::run_profile(double dt) {
  if (braking_) {
    bool rest = true;
    for (auto& r : ref_)  // the brake that the ENGAGED reference keeps viable (reference.hpp)
      rest = brake_step(r.x, r.v, r.a, lim_.max_acceleration, lim_.jerk, dt) && rest;
    braking_ = !rest;
    return;
  }
  if (!planned_) {  // planned at rest (the brake is done), on a tick of its own
    Lengths from;
    for (std::size_t i = 0; i < kNumActuators; ++i) from[i] = ref_[i].x;
    profile_ = Profile(from, targets_.front(), g_.profile);
    profile_t_ = 0;
    planned_ = true;
    return;
  }
  profile_t_ += dt;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const double x = profile_.position(i, profile_t_);
    const double v = (x - ref_[i].x) / dt;
    ref_[i] = {x, v, (v - ref_[i].v) / dt};
  }
  if (profile_t_ < profile_.duration()) return;
  for (auto& r : ref_) r.v = r.a = 0;  // the quintic ends at rest
  targets_.erase(targets_.begin());
  if (!targets_.empty()) {
    start_profile(targets_);
  } else if (st_.mode == Mode::kEngaging) {
    st_.mode = Mode::kEngaged;  // at neutral, following once the commands are live
    engaged_t_ = 0;
    live_ = false;
  } else {
    if (st_.mode == Mode::kSettling) st_.mode = Mode::kParked;
    driver_.parked();  // SETTLING or FAULT: at rest, parked
  }
}

bool MotionBase::engage(std::string* why) {
  if (st_.emergency) {
    if (why) *why = "emergency stop latched: reset first";
    return false;
  }
  if (!st_.feedback.healthy) {  // a base that reports a fault, or is silent
    if (why) *why = st_.feedback.fault.empty() ? "driver reports a fault" : st_.feedback.fault;
    return false;
  }
  if (st_.feedback.motion == DriverMotion::kOwnMotion && st_.mode == Mode::kParked) {
    if (why) *why = "the base is still moving on its own";
    return false;
  }
  if (st_.mode != Mode::kParked) {
    if (why) *why = std::string("cannot engage from ") + mode_name(st_.mode);
    return false;
  }
  st_.mode = Mode::kEngaging;
  have_cmd_ = false;  // commands from before the engage are not followed
  order_ = StreamOrder{};
  cmd_age_ = 0;
  start_profile({g_.neutral});
  driver_.engage();
  return true;
}

void MotionBase::settle(Mode mode, bool direct) {
  // From ENGAGED: back to neutral, then down. From ENGAGING (below neutral), or direct (a base
  // that parks itself, on an emergency stop): straight down.
  const bool via_neutral = st_.mode == Mode::kEngaged && !direct;
  st_.mode = mode;
  start_profile(via_neutral ? std::vector<Lengths>{g_.neutral, park_}
                            : std::vector<Lengths>{park_});
}

bool MotionBase::park(std::string* why) {
  if (st_.mode != Mode::kEngaging && st_.mode != Mode::kEngaged) {
    if (why) *why = std::string("nothing to park from ") + mode_name(st_.mode);
    return st_.mode == Mode::kParked || st_.mode == Mode::kSettling;
  }
  settle(Mode::kSettling);
  return true;
}

void MotionBase::emergency_stop(bool latch) {
  st_.emergency = st_.emergency || latch;
  // A base that parks itself is told at once: its own controlled descent, from where it is.
  if (driver_.parks_itself() && (st_.mode == Mode::kEngaging || st_.mode == Mode::kEngaged))
    settle(Mode::kSettling, /*direct=*/true);
  else
    park();
}

bool MotionBase::reset_fault(std::string* why) {
  if (st_.emergency && st_.mode != Mode::kFault) {
    if (st_.mode != Mode::kParked) {
      if (why) *why = "still settling";
      return false;
    }
    st_.emergency = false;  // at rest, parked: the stop is reset
    driver_.reset();
    st_.feedback = driver_.read();
    return true;
  }
  if (st_.mode != Mode::kFault || !targets_.empty()) {
    if (why) *why = st_.mode != Mode::kFault ? "no fault to reset" : "still settling";
    return false;
  }
  st_.mode = Mode::kParked;
  st_.fault.clear();
  st_.emergency = false;
  driver_.reset();  // a base's own latched faults too
  st_.feedback = driver_.read();
  return true;
}

void MotionBase::fault(const std::string& why) {
  ++st_.faults;
  st_.fault = why;
  if (st_.mode == Mode::kEngaged || st_.mode == Mode::kEngaging) {
    settle(Mode::kFault);
  } else {
    st_.mode = Mode::kFault;  // SETTLING goes on with its profile; PARKED stays put
  }
}

void MotionBase::command(const BaseCommand& c) {
  if (!std::isfinite(c.sample_time)) {
    ++st_.stale_commands;
    return;
  }
  // A new stream by the one rule (StreamOrder): the first command, a new epoch (a restarted
  // flight model), or kRestartAfter commands in a row not after the last one taken but in order
  // among themselves (time gone back in the same epoch, or one far ahead).
  const StreamOrder::Verdict order = order_.classify(c.sample_time, c.epoch);
  if (order == StreamOrder::Verdict::kStale) {
    ++st_.stale_commands;  // not after the previous (a repeat, or time gone back): not fresh
    return;
  }
  const bool restart = order == StreamOrder::Verdict::kRestart;
  if (restart && have_cmd_ && !(c.sample_time > cmd_.sample_time) && c.epoch == cmd_.epoch)
    ++st_.stale_commands;  // the third of a run gone back: counted stale, as the two before
  if (restart && have_cmd_) ++st_.stream_restarts;
  // Speed and acceleration of the command from its sample times; zero across a gap, at first
  // and at a restart.
  const double dt = c.sample_time - cmd_.sample_time;
  const bool derive = !restart && finite(c.length) && finite(cmd_.length) && std::isfinite(dt) &&
                      dt <= g_.command_timeout;
  // The latency estimate restarts with the stream (first command, or after a gap); it follows
  // any faster arrival at once and a slower one at 1 ms per second (clock drift).
  const double latency = now_ - c.sample_time;
  latency_ = derive ? std::min(latency, latency_) : latency;
  cmd_wrong_ = nullptr;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const double raw = derive ? (c.length[i] - cmd_.length[i]) / dt : 0.0;
    if (std::abs(raw) > kJumpFactor * g_.max_velocity + kJumpSlack)
      cmd_wrong_ = "actuator command jumps faster than the base moves";
    const double v = std::clamp(raw, -g_.max_velocity, g_.max_velocity);
    cmd_a_[i] =
        derive ? std::clamp((v - cmd_v_[i]) / dt, -g_.max_acceleration, g_.max_acceleration) : 0.0;
    cmd_v_[i] = v;
  }
  if (cmd_wrong_) ++st_.jump_commands;
  if (in_stroke(c.length) && !forms_pose(c.length)) {
    cmd_wrong_ = "actuator lengths form no pose";
    ++st_.unformed_commands;
  }
  cmd_ = c;
  have_cmd_ = true;
  order_.take(c.sample_time, c.epoch);
  cmd_age_ = 0;
}

void MotionBase::follow_driver() {
  // The reference holds at the measured lengths, at rest: the profile that runs once the base
  // follows again (to neutral, when it is engaged) starts where the base is.
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const double x = st_.feedback.length[i];
    ref_[i] = {std::isfinite(x) ? std::clamp(x, g_.min_length, g_.max_length) : ref_[i].x, 0, 0};
  }
  braking_ = planned_ = false;
  if (st_.mode == Mode::kEngaging) return;  // the base rises on its own: wait for it
  // Settling, and the base does not follow (it faulted, or it parks itself): its own descent.
  if (targets_.size() != 1 || targets_.front() != park_) targets_.assign(1, park_);
  driver_.park();
  if (st_.feedback.motion != DriverMotion::kParked) return;
  targets_.clear();
  if (st_.mode == Mode::kSettling) st_.mode = Mode::kParked;
  driver_.parked();
}

bool MotionBase::in_stroke(const Lengths& l) const {
  for (double x : l)
    if (!(x >= g_.min_length && x <= g_.max_length)) return false;
  return true;
}

bool MotionBase::forms_pose(const Lengths& l) {
  // From the previous command's pose (two or three iterations in a stream), else from neutral.
  if (cmd_fk_.solve(l).converged) return true;
  cmd_fk_.reset();
  return cmd_fk_.solve(l).converged;
}

void MotionBase::watch_commands() {
  if (!live_) {
    // Engaged at neutral: following starts with a fresh command (its age ran on through
    // ENGAGING, so one from a stream that stopped is never followed), faded in from here.
    if (!have_cmd_ || cmd_age_ > g_.command_timeout) {
      if (engaged_t_ > g_.first_command_timeout) fault("no actuator command since engaged");
      return;
    }
    live_ = true;
    live_t_ = 0;
  }
  if (cmd_.fault) {
    fault("actuator command flagged faulty upstream");
  } else if (!finite(cmd_.length)) {
    fault("non-finite actuator command");
  } else if (cmd_age_ > g_.command_timeout) {
    fault("actuator commands stopped");
  } else if (!in_stroke(cmd_.length)) {
    fault("actuator command outside the stroke");
  } else if (cmd_wrong_) {
    fault(cmd_wrong_);
  }
}

void MotionBase::follow(double dt) {
  // The command, extrapolated on its own time (from its sample time plus the least latency) with
  // its own speed and acceleration: the servo runs faster than the commands come, and takes
  // them a tick late now and then. Faded in from neutral after entering ENGAGED.
  const double fade = live_ ? smoothstep5(live_t_ / g_.profile.engage_fade) : 0.0;
  const double tau = std::clamp(now_ - cmd_.sample_time - latency_, 0.0, g_.command_timeout);
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    double x = g_.neutral[i], v = 0, a = 0;
    if (live_) {
      const double off = cmd_.length[i] - g_.neutral[i];
      v = cmd_v_[i] + cmd_a_[i] * tau;
      x += fade * (off + (cmd_v_[i] + 0.5 * cmd_a_[i] * tau) * tau);
      v *= fade;
      a = fade * cmd_a_[i];
    }
    if (track_step(ref_[i], x, v, a, lim_, dt)) ++st_.brake_overrides;
  }
}

const BaseStatus& MotionBase::step(double dt) {
  if (!(dt >= kMinStep && dt <= g_.command_timeout)) {  // NaN fails too
    ++st_.invalid_steps;
    if (st_.mode != Mode::kParked && st_.mode != Mode::kFault)
      fault(dt > g_.command_timeout ? "servo loop stalled" : "invalid servo step");
    return st_;  // nothing moves, nothing is written: no catching up
  }
  cmd_age_ += dt;
  now_ += dt;
  latency_ += 1e-3 * dt;
  if (st_.mode == Mode::kEngaged) {
    engaged_t_ += dt;
    live_t_ += dt;
    watch_commands();
  }
  const bool feedback_ok =
      st_.feedback.healthy && finite(st_.feedback.length) && finite(st_.feedback.velocity);
  if (!feedback_ok && st_.mode != Mode::kFault && st_.mode != Mode::kParked)
    fault(st_.feedback.healthy         ? "driver feedback not finite"
          : st_.feedback.fault.empty() ? "driver reports a fault"
                                       : st_.feedback.fault);
  if (st_.mode == Mode::kEngaged && st_.feedback.motion != DriverMotion::kFollows)
    fault("the base stopped following its setpoints");

  if (st_.mode == Mode::kEngaged) {
    follow(dt);
  } else if (!targets_.empty()) {  // ENGAGING, SETTLING, or FAULT still settling
    const bool own_park =
        driver_.parks_itself() && st_.mode != Mode::kEngaging && targets_.front() == park_;
    if (own_park) driver_.park();  // the descent is the base's own
    if (own_park || st_.feedback.motion != DriverMotion::kFollows)
      follow_driver();
    else
      run_profile(dt);
  }
  bool clamped = false;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const double x = ref_[i].x;
    if (!(x >= g_.min_length && x <= g_.max_length)) {  // the last clamp: never expected to act
      clamped = true;
      st_.setpoint[i] =
          std::isfinite(x) ? std::clamp(x, g_.min_length, g_.max_length) : st_.setpoint[i];
    } else {
      st_.setpoint[i] = x;
    }
  }
  if (clamped) ++st_.clamps;
  driver_.write(st_.setpoint, dt);
  st_.feedback = driver_.read();
  pose_current_ = false;
  return st_;
}

const Pose& MotionBase::achieved_pose() {
  if (!pose_current_) {
    pose_ = fk_.solve(st_.feedback.length).pose;
    pose_current_ = true;
  }
  return pose_;
}

}  // namespace motioncue::platform
