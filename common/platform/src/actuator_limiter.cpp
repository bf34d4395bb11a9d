#include "motioncue/platform/actuator_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace motioncue::platform {

double soft_limit(double e, double stroke, double soft_zone) {
  const double es = (1.0 - soft_zone) * stroke;
  const double a = std::abs(e);
  if (a <= es) return e;
  const double band = stroke - es;
  return std::copysign(es + band * std::tanh((a - es) / band), e);
}

ActuatorLimiter::ActuatorLimiter(const Geometry& g) : g_(g) {
  reset();
}

void ActuatorLimiter::reset() {
  cmd_ = ActuatorCommand{};
  cmd_.length = g_.neutral;
  target_ = g_.neutral;
  for (std::size_t i = 0; i < kNumActuators; ++i) track_[i] = {g_.neutral[i], 0, 0, g_.neutral[i]};
}

namespace {

// Largest speed from which the acceleration limit a still stops within distance r, in the
// discrete semi-implicit scheme: v' + ... <= r  <=>  v' <= -a dt + sqrt(a^2 dt^2 + 2 a r).
double stopping_speed(double r, double a, double dt) {
  return -a * dt + std::sqrt(a * a * dt * dt + 2.0 * a * std::max(r, 0.0));
}

}  // namespace

bool LengthTracker::step(double tgt, double dt, double vmax, double amax, double lo, double hi) {
  const double vt = std::clamp((tgt - target) / dt, -vmax, vmax);  // the target's own speed
  target = tgt;
  const double e = tgt - x;
  const double v_reach = e / dt;  // lands on the target this step
  const double v_hi = std::min(vmax, stopping_speed(hi - x, amax, dt));
  const double v_lo = -std::min(vmax, stopping_speed(x - lo, amax, dt));
  // Landing is allowed when it needs no more than the acceleration limit now, and leaves a
  // speed the target's own that the limit can match next step.
  const bool exact = v_reach >= v_lo && v_reach <= v_hi && std::abs(v_reach - v) <= amax * dt &&
                     std::abs(v_reach - vt) <= amax * dt;
  double x_new = tgt;
  if (!exact) {
    // Close the residual the target's motion does not carry away, no faster than one can stop.
    const double r = e - vt * dt;
    const double w =
        std::copysign(std::min(std::abs(r) / dt, stopping_speed(std::abs(r), amax, dt)), r);
    const double v_des = std::clamp(vt + w, v_lo, v_hi);
    const double a_used = std::clamp((v_des - v) / dt, -amax, amax);
    x_new = x + (v + a_used * dt) * dt;
  }
  const double v_new = (x_new - x) / dt;
  a = (v_new - v) / dt;
  v = v_new;
  x = x_new;
  return !exact;
}

const ActuatorCommand& ActuatorLimiter::step(const Lengths& raw, double dt) {
  cmd_.soft_mask = cmd_.rate_mask = cmd_.hard_mask = 0;
  cmd_.fault = false;
  if (!(dt > 0) || !std::isfinite(dt)) {
    cmd_.fault = true;
    return cmd_;
  }
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    if (std::isfinite(raw[i])) {
      const double e = raw[i] - g_.neutral[i];
      const double stroke = e >= 0 ? g_.max_length - g_.neutral[i] : g_.neutral[i] - g_.min_length;
      const double es = soft_limit(e, stroke, g_.soft_zone);
      if (es != e) cmd_.soft_mask |= static_cast<std::uint8_t>(1u << i);
      target_[i] = g_.neutral[i] + es;
    } else {
      cmd_.fault = true;  // hold the last valid target
    }
    LengthTracker& t = track_[i];
    const auto bit = static_cast<std::uint8_t>(1u << i);
    if (t.step(target_[i], dt, g_.max_velocity, g_.max_acceleration, g_.min_length, g_.max_length))
      cmd_.rate_mask |= bit;
    if (t.x > g_.max_length || t.x < g_.min_length) {  // the last hard clip, reported
      t.x = std::clamp(t.x, g_.min_length, g_.max_length);
      t.v = 0;
      cmd_.hard_mask |= bit;
      ++hard_clips_;
    }
    cmd_.length[i] = t.x;
    cmd_.velocity[i] = t.v;
  }
  return cmd_;
}

}  // namespace motioncue::platform
