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

MotionBase::MotionBase(const Geometry& g, ActuatorDriver& driver) : g_(g), driver_(driver), fk_(g) {
  st_.feedback = driver_.read();
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const double x = st_.feedback.length[i];
    ref_[i] = {x, 0, 0, x};
    st_.setpoint[i] = x;
  }
}

void MotionBase::start_profile(const std::vector<Lengths>& targets) {
  if (&targets != &targets_) targets_ = targets;
  braking_ = false;
  for (const auto& r : ref_) braking_ = braking_ || r.v != 0 || r.a != 0;
  if (braking_) return;  // run_profile() plans once the reference is at rest
  Lengths from;
  for (std::size_t i = 0; i < kNumActuators; ++i) from[i] = ref_[i].x;
  profile_ = Profile(from, targets_.front(), g_.profile);
  profile_t_ = 0;
}

void MotionBase::run_profile(double dt) {
  if (braking_) {
    bool rest = true;
    for (auto& r : ref_) {
      rest = brake_step(r.x, r.v, r.a, g_.max_acceleration, g_.profile.brake_jerk, dt) && rest;
      r.target = r.x;
    }
    if (rest) start_profile(targets_);
    return;
  }
  profile_t_ += dt;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const double x = profile_.position(i, profile_t_);
    const double v = (x - ref_[i].x) / dt;
    ref_[i] = {x, v, (v - ref_[i].v) / dt, x};
  }
  if (profile_t_ < profile_.duration()) return;
  for (auto& r : ref_) r.v = r.a = 0;  // the quintic ends at rest
  targets_.erase(targets_.begin());
  if (!targets_.empty()) {
    start_profile(targets_);
  } else if (st_.mode == Mode::kEngaging) {
    st_.mode = Mode::kEngaged;
    cmd_age_ = 0;
  } else if (st_.mode == Mode::kSettling) {
    st_.mode = Mode::kParked;
  }
}

bool MotionBase::engage(std::string* why) {
  if (st_.mode != Mode::kParked) {
    if (why) *why = std::string("cannot engage from ") + mode_name(st_.mode);
    return false;
  }
  st_.mode = Mode::kEngaging;
  have_cmd_ = false;
  start_profile({g_.neutral});
  return true;
}

void MotionBase::settle(Mode mode) {
  // From ENGAGED: back to neutral, then down. From ENGAGING (below neutral): straight down.
  const bool via_neutral = st_.mode == Mode::kEngaged;
  st_.mode = mode;
  start_profile(via_neutral ? std::vector<Lengths>{g_.neutral, park_lengths(g_)}
                            : std::vector<Lengths>{park_lengths(g_)});
}

bool MotionBase::park(std::string* why) {
  if (st_.mode != Mode::kEngaging && st_.mode != Mode::kEngaged) {
    if (why) *why = std::string("nothing to park from ") + mode_name(st_.mode);
    return st_.mode == Mode::kParked || st_.mode == Mode::kSettling;
  }
  settle(Mode::kSettling);
  return true;
}

void MotionBase::emergency_stop() {
  park();
}

bool MotionBase::reset_fault(std::string* why) {
  if (st_.mode != Mode::kFault || !targets_.empty()) {
    if (why) *why = st_.mode != Mode::kFault ? "no fault to reset" : "still settling";
    return false;
  }
  st_.mode = Mode::kParked;
  st_.fault.clear();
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

void MotionBase::command(const Lengths& lengths) {
  cmd_ = lengths;
  have_cmd_ = true;
  cmd_age_ = 0;
}

const BaseStatus& MotionBase::step(double dt) {
  cmd_age_ += dt;
  if (st_.mode == Mode::kEngaged && have_cmd_) {
    bool finite = true;
    for (double l : cmd_) finite = finite && std::isfinite(l);
    if (!finite) {
      fault("non-finite actuator command");
    } else if (cmd_age_ > g_.command_timeout) {
      fault("actuator commands stopped");
    }
  }
  if (!st_.feedback.healthy && st_.mode != Mode::kFault && st_.mode != Mode::kParked)
    fault("driver reports a fault");

  if (st_.mode == Mode::kEngaged) {
    const Lengths& target = have_cmd_ ? cmd_ : g_.neutral;  // neutral until a first command
    for (std::size_t i = 0; i < kNumActuators; ++i)
      ref_[i].step(target[i], dt, g_.max_velocity, g_.max_acceleration, g_.min_length,
                   g_.max_length);
  } else if (!targets_.empty()) {
    run_profile(dt);  // ENGAGING, SETTLING, or FAULT still settling
  }
  for (std::size_t i = 0; i < kNumActuators; ++i)
    st_.setpoint[i] = std::clamp(ref_[i].x, g_.min_length, g_.max_length);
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
