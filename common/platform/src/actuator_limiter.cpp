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
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    stroke_[0][i] = g.neutral[i] - g.min_length;  // shortening
    stroke_[1][i] = g.max_length - g.neutral[i];  // extending
    for (std::size_t side = 0; side < 2; ++side)
      linear_[side][i] = (1.0 - g.soft_zone) * stroke_[side][i];  // e_s, as soft_limit() forms it
  }
  reset();
}

void ActuatorLimiter::reset() {
  cmd_ = ActuatorCommand{};
  cmd_.length = g_.neutral;
  target_ = g_.neutral;
  for (std::size_t i = 0; i < kNumActuators; ++i) track_[i] = {g_.neutral[i], 0, g_.neutral[i]};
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
      const bool out = e >= 0;
      // Within the linear part (the common case) the soft map is the identity: no call.
      const double es =
          std::abs(e) <= linear_[out][i] ? e : soft_limit(e, stroke_[out][i], g_.soft_zone);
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
