#include "motioncue/platform/moog_driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace motioncue::platform {

namespace {

using moog::State;

bool is_fault(State s) {
  return s == State::kFault1 || s == State::kFault2 || s == State::kFault3;
}

// Whether the base makes this change of state: a response that shows another is not trusted.
bool makes(State from, State to) {
  if (from == to || is_fault(to)) return true;
  switch (from) {
    case State::kPowerUp:
      return to == State::kIdle;
    case State::kIdle:
      return to == State::kStandby || to == State::kDisabled || to == State::kInhibited;
    case State::kStandby:
      return to == State::kEngaged || to == State::kParking || to == State::kIdle;
    case State::kEngaged:
      return to == State::kParking;
    case State::kParking:
      return to == State::kIdle;
    case State::kFault1:
    case State::kFault2:
    case State::kFault3:
      return to == State::kIdle || to == State::kParking;
    case State::kDisabled:
    case State::kInhibited:
      return to == State::kIdle;
  }
  return false;
}

// How far outside its envelope a feedback value may be and still be believed (m or rad).
constexpr float kFeedbackSlack = 0.1f;

}  // namespace

const char* phase_name(MoogDriver::Phase p) {
  switch (p) {
    case MoogDriver::Phase::kComms:
      return "comms";
    case MoogDriver::Phase::kParked:
      return "parked";
    case MoogDriver::Phase::kEngaging:
      return "engaging";
    case MoogDriver::Phase::kEngaged:
      return "engaged";
    case MoogDriver::Phase::kParking:
      return "parking";
    case MoogDriver::Phase::kResetting:
      return "resetting";
  }
  return "?";
}

MoogDriver::MoogDriver(const Geometry& g, DatagramLink& link, const MoogDriverOptions& o)
    : g_(g), link_(link), opt_(o), fk_(g) {
  fb_.length = park_lengths(g);  // until the base says where it is
  fb_.motion = DriverMotion::kParked;
  last_dof_ = opt_.envelope.neutral;
}

std::array<float, 6> MoogDriver::dof_of(const Pose& p) const {
  return {static_cast<float>(p.beta.x()),
          static_cast<float>(p.beta.y()),
          static_cast<float>(p.S.z() + opt_.envelope.neutral[2]),
          static_cast<float>(p.S.x()),
          static_cast<float>(p.beta.z()),
          static_cast<float>(p.S.y())};
}

Pose MoogDriver::pose_of(const std::array<float, 6>& d) const {
  Pose p;
  p.S = Vec3(d[3], d[5], static_cast<double>(d[2]) - opt_.envelope.neutral[2]);
  p.beta = Vec3(d[0], d[1], d[4]);
  return p;
}

void MoogDriver::write(const Lengths& setpoint, double dt) {
  if (!(dt > 0 && dt < 1)) return;  // MotionBase never steps with such a dt
  now_ += dt;
  receive_all();
  advance_phase();
  for (std::size_t i = 0; i < kNumActuators; ++i) sum_[i] += setpoint[i];
  ++summed_;
  if (now_ >= next_send_) {
    send_frame();
    next_send_ += 1.0 / opt_.rate_hz;
    if (next_send_ <= now_) next_send_ = now_ + 1.0 / opt_.rate_hz;  // held up: no burst
  }
  check_health();
}

void MoogDriver::receive_all() {
  std::uint8_t buf[2 * moog::kResponseBytes];
  for (int n = 0; n < 16; ++n) {  // bounded: a flood does not hold the servo loop
    const long size = link_.receive(buf, sizeof buf);
    if (size < 0) return;
    if (static_cast<std::size_t>(size) != moog::kResponseBytes) {
      ++counts_.wrong_size;
      continue;
    }
    const auto r = moog::decode(buf, moog::kResponseBytes);
    if (!r) {
      ++counts_.undecodable;  // an unknown state, non-finite feedback
      continue;
    }
    if (plausible(*r)) take(*r);
  }
}

bool MoogDriver::plausible(const moog::Response& r) {
  for (std::size_t i = 0; i < 6; ++i)
    if (!(r.feedback[i] >= opt_.envelope.lo[i] - kFeedbackSlack &&
          r.feedback[i] <= opt_.envelope.hi[i] + kFeedbackSlack)) {
      ++counts_.implausible;
      return false;
    }
  // After a silence the next response is a first contact again (a base restarted).
  const bool silent = frame_sent_ && now_ - std::max(last_valid_, first_sent_) > opt_.silent_s;
  if (heard_ && !silent && !makes(state_, r.state)) {
    ++counts_.state_jumps;
    return false;
  }
  return true;
}

void MoogDriver::take(const moog::Response& r) {
  ++counts_.responses;
  const bool first = !heard_;
  heard_ = true;
  last_valid_ = now_;
  state_ = r.state;
  mode_ = r.mode;
  faults_ = r.faults;
  feedback_dof_ = r.feedback;
  const Lengths l = inverse_kinematics(g_, pose_of(r.feedback));  // DOF mode: lengths by IK
  const double since = now_ - last_fb_t_;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    if (first || since > opt_.silent_s)
      fb_.velocity[i] = 0;
    else if (since > 0)
      fb_.velocity[i] = (l[i] - fb_.length[i]) / since;
  }
  fb_.length = l;
  last_fb_t_ = now_;
}

void MoogDriver::advance_phase() {
  const Phase before = phase_;
  const bool faulted = faults_ != 0 || is_fault(state_);
  const bool up = state_ == State::kEngaged || state_ == State::kStandby;
  const double in_phase = now_ - phase_since_;
  switch (phase_) {
    case Phase::kComms:
      if (!heard_) break;
      if (up || faulted) {
        phase_ = Phase::kParking;  // found engaged, not by us: down first
      } else if (state_ == State::kIdle && mode_ == moog::CommandMode::kDof) {
        phase_ = Phase::kParked;
      }
      break;
    case Phase::kParked:
      if (up) {
        phase_ = Phase::kParking;
      } else if (engage_wanted_ && !faulted && state_ == State::kIdle &&
                 mode_ == moog::CommandMode::kDof) {
        phase_ = Phase::kEngaging;
      }
      break;
    case Phase::kEngaging:
      if (faulted) {
        phase_ = Phase::kParking;
      } else if (state_ == State::kEngaged) {
        phase_ = Phase::kEngaged;
      } else if (in_phase > opt_.engage_timeout_s) {
        sticky_ = "base did not engage within " +
                  std::to_string(std::lround(opt_.engage_timeout_s)) + " s (" +
                  moog::state_name(state_) + ")";
        phase_ = Phase::kParking;
      } else if (state_ == State::kParking) {
        sticky_ = "base left its engage on its own (PARKING)";
        phase_ = Phase::kParking;
      }
      break;
    case Phase::kEngaged:
      if (state_ != State::kEngaged) {
        if (!faulted)
          sticky_ = std::string("base left ENGAGED on its own (") + moog::state_name(state_) + ")";
        phase_ = Phase::kParking;
      }
      break;
    case Phase::kParking:
      if (state_ == State::kIdle) {
        phase_ = Phase::kParked;
      } else if (in_phase > opt_.park_timeout_s && sticky_.empty()) {
        sticky_ = "base did not park within " + std::to_string(std::lround(opt_.park_timeout_s)) +
                  " s (" + moog::state_name(state_) + ")";
      }
      break;
    case Phase::kResetting:
      if (faults_ == 0 && !is_fault(state_) && state_ == State::kIdle) phase_ = Phase::kParked;
      break;
  }
  if (phase_ == before) return;
  phase_since_ = now_;
  if (phase_ == Phase::kEngaged) {  // the frames start from where the base is
    fk_.reset(pose_of(feedback_dof_));
    last_dof_ = feedback_dof_;
    sum_ = {};
    summed_ = 0;
  }
  if (phase_ == Phase::kParking) engage_wanted_ = false;  // an engage asked before comms holds
}

void MoogDriver::engage() {
  engage_wanted_ = true;
  sticky_.clear();
}

void MoogDriver::park() {
  engage_wanted_ = false;
  if (phase_ == Phase::kEngaging || phase_ == Phase::kEngaged) {
    phase_ = Phase::kParking;
    phase_since_ = now_;
  }
}

void MoogDriver::reset() {
  sticky_.clear();
  if (faults_ != 0 || is_fault(state_)) {
    phase_ = Phase::kResetting;
    phase_since_ = now_;
  }
}

moog::CommandPacket MoogDriver::next_packet() {
  moog::CommandPacket c;
  c.value = opt_.envelope.neutral;
  const bool dof = mode_ == moog::CommandMode::kDof;
  switch (phase_) {
    case Phase::kComms:
    case Phase::kParked:
      c.word = heard_ && dof ? moog::Command::kNewPosition : moog::Command::kDofMode;
      break;
    case Phase::kEngaging:
      c.word = moog::Command::kStart;  // as MCIS engages (ENGAGE, 180, is not used)
      break;
    case Phase::kParking:
      c.word = moog::Command::kPark;
      break;
    case Phase::kResetting:
      c.word = moog::Command::kReset;
      break;
    case Phase::kEngaged: {
      c.word = moog::Command::kNewPosition;
      if (summed_ > 0) {
        Lengths mean;
        for (std::size_t i = 0; i < kNumActuators; ++i) mean[i] = sum_[i] / summed_;
        const ForwardResult f = fk_.solve(mean);
        if (f.converged)
          last_dof_ = dof_of(f.pose);
        else
          ++counts_.unsolved;  // the frame before, again
      }
      bool clamped = false;
      for (std::size_t i = 0; i < 6; ++i) {
        const float lo = opt_.envelope.lo[i] + opt_.envelope_margin;
        const float hi = opt_.envelope.hi[i] - opt_.envelope_margin;
        const float v = std::clamp(last_dof_[i], lo, hi);
        clamped = clamped || v != last_dof_[i];
        c.value[i] = v;
      }
      if (clamped) ++counts_.envelope_clamps;
      break;
    }
  }
  return c;
}

void MoogDriver::send_frame() {
  const auto bytes = moog::encode(next_packet());
  sum_ = {};
  summed_ = 0;
  if (!link_.send(bytes.data(), bytes.size())) ++counts_.send_failures;
  ++counts_.frames;
  if (!frame_sent_) first_sent_ = now_;
  frame_sent_ = true;
}

void MoogDriver::check_health() {
  const bool silent = frame_sent_ && now_ - std::max(last_valid_, first_sent_) > opt_.silent_s;
  const bool faulted = faults_ != 0 || is_fault(state_);
  // The reason text is made anew only when what it says changes (not every tick).
  const std::uint64_t key =
      silent    ? 1
      : faulted ? (2ull << 40) | (std::uint64_t{faults_} << 8) | static_cast<std::uint8_t>(state_)
      : sticky_.empty() ? 0
                        : 3;
  if (key != health_key_ || (key == 3 && fb_.fault != sticky_)) {
    health_key_ = key;
    if (silent) {
      char text[96];
      std::snprintf(text, sizeof text, "base silent: no valid response for %.2g s", opt_.silent_s);
      fb_.fault = text;
    } else if (faulted) {
      fb_.fault = "base fault: " + (faults_ != 0 ? moog::fault_names(faults_) : "none latched") +
                  " (" + moog::state_name(state_) + ")";
    } else {
      fb_.fault = sticky_;
    }
  }
  fb_.healthy = key == 0;
  if (phase_ == Phase::kEngaged && state_ == State::kEngaged)
    fb_.motion = DriverMotion::kFollows;
  else if (phase_ == Phase::kParked || phase_ == Phase::kComms ||
           (phase_ == Phase::kResetting &&
            !(state_ == State::kEngaged || state_ == State::kStandby || state_ == State::kParking)))
    fb_.motion = DriverMotion::kParked;
  else
    fb_.motion = DriverMotion::kOwnMotion;
}

}  // namespace motioncue::platform
