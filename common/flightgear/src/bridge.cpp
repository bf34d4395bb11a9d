#include "motioncue/flightgear/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motioncue::flightgear {

namespace {

constexpr double kFoot = 0.3048;                  // m
constexpr double kKnot = 1852.0 / 3600.0;         // m/s
constexpr double kOffsetWindowS = 2.0;            // s: offsets kept for the time map
constexpr double kReorderS = 0.5;                 // s: sim time back by less is a late datagram
constexpr double kSlewLo = 0.75, kSlewHi = 1.25;  // tau's rate against the clock's

double lerp(double a, double b, double u) {
  return a + (b - a) * u;
}

// Heading between two samples the short way round (FlightGear gives 0..360 deg).
double lerp_angle(double a, double b, double u) {
  const double d = std::remainder(b - a, 2 * kPi);
  return a + d * u;
}

}  // namespace

FgSample to_si(const Packet& p, double severe_turbulence_rms) {
  FgSample s;
  s.t = p.sim_time_s;
  s.f = p.accel_fps2 * kFoot;  // same body axes: z down, about -g at rest
  s.w = p.rate_rps;
  s.attitude = p.attitude_deg * kDegToRad;
  s.airspeed = p.airspeed_kt * kKnot;
  s.altitude = p.altitude_agl_ft * kFoot;
  s.turbulence = severe_turbulence_rms * std::clamp(p.turbulence, 0.0, 1.0);
  s.paused = p.paused;
  s.replay = p.replay;
  s.crashed = p.crashed;
  s.on_ground = p.wow[0] || p.wow[1] || p.wow[2];
  return s;
}

std::string_view source_name(Source s) {
  switch (s) {
    case Source::kWaiting:
      return "waiting";
    case Source::kLive:
      return "live";
    case Source::kHeld:
      return "held";
    case Source::kStalled:
      return "stalled";
    case Source::kPaused:
      return "paused";
    case Source::kReplay:
      return "replay";
    case Source::kCrashed:
      return "crashed";
  }
  return "?";
}

BridgeCore::BridgeCore(const BridgeOptions& options, std::uint64_t epoch)
    : opt_(options), freeze_(options.fade_s) {
  if (!(opt_.delay_s >= 0) || !(opt_.horizon_s >= 0) || !(opt_.hold_s > 0) ||
      !(opt_.epoch_jump_s > 0) || !(opt_.touchdown_s >= 0) || !(opt_.severe_turbulence_rms >= 0))
    throw std::invalid_argument("the bridge's times must be positive");
  freeze_.hold_at_rest();  // nothing from FlightGear yet: at rest
  out_.epoch = epoch;
}

Refusal BridgeCore::arrive(const std::uint8_t* data, std::size_t size, double now_s) {
  Packet p;
  const Refusal r = decode(data, size, p);
  if (r != Refusal::kNone) {
    ++counts_.refused[static_cast<std::size_t>(r)];
    return r;
  }
  ++counts_.taken;
  arrive(to_si(p, opt_.severe_turbulence_rms), now_s);
  return r;
}

void BridgeCore::arrive(const FgSample& s, double now_s) {
  if (size_ == 0 || s.t < newest().t - kReorderS || s.t > newest().t + opt_.epoch_jump_s) {
    new_epoch();  // the first sample, a reset, or a jump: the stream starts again
  } else if (!(s.t > newest().t)) {
    // Sim time not advancing (paused, loading scenery) or a late datagram: its flags count,
    // its values do not.
    ++counts_.repeats;
    FgSample& n = ring_[(head_ + kRing - 1) % kRing];
    n.paused = s.paused;
    n.replay = s.replay;
    n.crashed = s.crashed;
    return;
  }
  ring_[head_] = s;
  head_ = (head_ + 1) % kRing;
  size_ = std::min(size_ + 1, kRing);
  last_advance_s_ = now_s;
  note_offset(s.t - now_s, now_s);
}

void BridgeCore::new_epoch() {
  if (size_ > 0 || anchored_ || out_.source != Source::kWaiting) ++counts_.epochs;
  size_ = 0;
  offsets_size_ = 0;
  anchored_ = false;
  ++out_.epoch;
  restart_published_ = true;
  // The cues go from what they were to the new epoch's over fade_s: a reset never steps them.
  blend_from_f_ = out_.cues.f;
  blend_from_w_ = out_.cues.w;
  blend_ = 0;
}

void BridgeCore::note_offset(double offset, double now_s) {
  offsets_[offsets_head_] = {offset, now_s};
  offsets_head_ = (offsets_head_ + 1) % kOffsets;
  offsets_size_ = std::min(offsets_size_ + 1, kOffsets);
}

// The least delayed of the last two seconds' arrivals: sim time = clock + offset.
double BridgeCore::offset(double now_s) const {
  double best = -HUGE_VAL;
  for (std::size_t k = 0; k < offsets_size_; ++k) {
    const auto& [off, at] = offsets_[(offsets_head_ + kOffsets - 1 - k) % kOffsets];
    if (k > 0 && at < now_s - kOffsetWindowS) break;
    best = std::max(best, off);
  }
  return best;
}

Source BridgeCore::source_at(double now_s) const {
  if (size_ == 0) return Source::kWaiting;
  const FgSample& n = newest();
  if (n.crashed) return Source::kCrashed;
  if (n.replay) return Source::kReplay;
  if (n.paused) return Source::kPaused;
  if (now_s - last_advance_s_ > opt_.hold_s) return Source::kStalled;
  return Source::kLive;
}

void BridgeCore::advance(double now_s, double dt, bool resting) {
  if (size_ > 0) {
    const bool interpolate = opt_.method == Resampling::kInterpolate;
    const double target = now_s + offset(now_s) - (interpolate ? opt_.delay_s : 0);
    const double limit = newest().t + (interpolate ? 0 : opt_.horizon_s);
    if (!anchored_) {  // a new epoch, or the end of a rest: tau joins the clock
      // (Before the oldest sample it reads the oldest: the delay fills up behind it.)
      const double joined = std::min(target, limit);
      tau_ = restart_published_ ? joined : std::max(tau_, joined);
      anchored_ = true;
    } else if (!resting) {
      const double next =
          std::min(std::clamp(target, tau_ + kSlewLo * dt, tau_ + kSlewHi * dt), limit);
      tau_ = std::max(next, tau_);
    }
  }
  if (restart_published_ && anchored_) {
    published_ = tau_;  // a new epoch starts at FlightGear's sim time
    restart_published_ = false;
  } else {
    published_ += dt;  // uniform steps (source_time_s carries FlightGear's own time)
  }
}

FgSample BridgeCore::read_at(double tau) const {
  if (size_ == 0) return FgSample{};
  const FgSample& last = newest();
  if (tau >= last.t) {
    if (opt_.method == Resampling::kExtrapolate && size_ >= 2 && tau > last.t) {
      const FgSample& prev = at(size_ - 2);
      const double u = 1 + (tau - last.t) / (last.t - prev.t);
      FgSample s = last;
      s.f = prev.f + (last.f - prev.f) * u;
      s.w = prev.w + (last.w - prev.w) * u;
      s.t = tau;
      return s;
    }
    return last;
  }
  std::size_t k = size_ - 1;
  while (k > 0 && at(k - 1).t > tau) --k;  // at(k - 1).t <= tau < at(k).t, or tau before all
  if (k == 0) return at(0);
  const FgSample &a = at(k - 1), &b = at(k);
  const double u = (tau - a.t) / (b.t - a.t);
  FgSample s = a;
  s.t = tau;
  s.f = a.f + (b.f - a.f) * u;
  s.w = a.w + (b.w - a.w) * u;
  for (int i = 0; i < 3; ++i) s.attitude[i] = lerp_angle(a.attitude[i], b.attitude[i], u);
  s.airspeed = lerp(a.airspeed, b.airspeed, u);
  s.altitude = lerp(a.altitude, b.altitude, u);
  s.turbulence = lerp(a.turbulence, b.turbulence, u);
  return s;
}

void BridgeCore::phase_flags(const FgSample& s) {
  if (s.on_ground && !was_on_ground_ && out_.source != Source::kWaiting)
    touchdown_until_ = published_ + opt_.touchdown_s;
  was_on_ground_ = s.on_ground;
  out_.cues.on_ground = s.on_ground;
  out_.cues.touchdown = published_ < touchdown_until_;
  out_.cues.turbulence = s.turbulence;
}

const BridgeOutput& BridgeCore::step(double now_s, double dt) {
  Source src = source_at(now_s);
  const bool resting = src != Source::kLive;
  if (src == Source::kStalled && out_.source != Source::kStalled) ++counts_.stalls;
  if (resting) {
    freeze_.freeze();
  } else if (freeze_.frozen()) {
    freeze_.resume();   // fade in from rest
    anchored_ = false;  // and tau joins the clock again: what is read was at rest
  }
  advance(now_s, dt, resting);
  const FgSample s = read_at(tau_);
  if (!resting && opt_.method == Resampling::kInterpolate && tau_ >= newest().t)
    src = Source::kHeld;
  if (!resting && opt_.method == Resampling::kExtrapolate && tau_ >= newest().t + opt_.horizon_s)
    src = Source::kHeld;
  out_.source = src;
  offline::AircraftSample a;
  a.t = published_;
  a.f = s.f;
  a.w = s.w;
  phase_flags(s);
  a.on_ground = out_.cues.on_ground;
  a.touchdown = out_.cues.touchdown;
  a.turbulence = out_.cues.turbulence;
  out_.cues = freeze_.step(a, dt);
  if (blend_ < 1) {  // a new epoch: from the last epoch's cues into the new ones
    blend_ = std::min(1.0, blend_ + dt / opt_.fade_s);
    const double u = blend_ * blend_ * (3 - 2 * blend_);
    out_.cues.f = (1 - u) * blend_from_f_ + u * out_.cues.f;
    out_.cues.w = (1 - u) * blend_from_w_ + u * out_.cues.w;
  }
  out_.resting = freeze_.weight() > 0;
  out_.attitude = s.attitude;
  out_.airspeed = s.airspeed;
  out_.altitude = s.altitude;
  out_.sim_time = tau_;
  return out_;
}

}  // namespace motioncue::flightgear
