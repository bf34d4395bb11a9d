// Soft limiting per actuator (the paper's Ref. 10 idea, settled in ALGORITHM.md), then
// velocity and acceleration limits, then a last hard clip to the stroke.
//
// Soft map of the extension e = l - l_neutral with stroke E on that side and soft zone m:
//   |e| <= e_s = (1 - m) E:  e_out = e
//   beyond:                  e_out = sign(e) (e_s + (E - e_s) tanh((|e| - e_s) / (E - e_s)))
// C1 at e_s (slope 1 on both sides) and never past E.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "motioncue/platform/geometry.hpp"

namespace motioncue::platform {

double soft_limit(double e, double stroke, double soft_zone);

// Follows a target length within a speed and an acceleration limit, braking in time for
// either end of the stroke [lo, hi] and, in the frame moving with the target (its speed
// estimated from successive targets, clamped to vmax), for the target itself: a jump is
// approached without overshoot, a smooth target is followed exactly. From a state it produced
// itself it never needs the hard clip.
struct LengthTracker {
  double x = 0;       // m
  double v = 0;       // m/s over the last step
  double target = 0;  // m: the previous target, for its speed
  // Returns true when a limit acted; otherwise x lands on the target exactly.
  bool step(double target, double dt, double vmax, double amax, double lo, double hi);
};

namespace detail {

// Largest speed from which the acceleration limit a still stops within distance r, in the
// discrete semi-implicit scheme: v' + ... <= r  <=>  v' <= -a dt + sqrt(a^2 dt^2 + 2 a r).
inline double stopping_speed(double r, double a, double dt) {
  return -a * dt + std::sqrt(a * a * dt * dt + 2.0 * a * std::max(r, 0.0));
}

}  // namespace detail

[[gnu::always_inline]] inline bool LengthTracker::step(double tgt, double dt, double vmax,
                                                       double amax, double lo, double hi) {
  const double vt = std::clamp((tgt - target) / dt, -vmax, vmax);  // the target's own speed
  target = tgt;
  const double e = tgt - x;
  const double v_reach = e / dt;  // lands on the target this step
  // Far from an end the speed limit is the tighter one: stopping_speed(r) >= vmax exactly when
  // 2 a r >= vmax (vmax + 2 a dt). With 1 nm to spare (a speed 1e-8 m/s above vmax, far beyond
  // rounding) min() gives vmax without the square root.
  const double brake = vmax * (vmax + 2.0 * amax * dt);
  const auto limit = [&](double r) {
    return 2.0 * amax * (r - 1e-9) > brake ? vmax
                                           : std::min(vmax, detail::stopping_speed(r, amax, dt));
  };
  const double v_hi = limit(hi - x);
  const double v_lo = -limit(x - lo);
  // Landing is allowed when it needs no more than the acceleration limit now, and leaves a
  // speed the target's own that the limit can match next step.
  const bool exact = v_reach >= v_lo && v_reach <= v_hi && std::abs(v_reach - v) <= amax * dt &&
                     std::abs(v_reach - vt) <= amax * dt;
  double x_new = tgt, v_new = v_reach;  // landing: x_new - x is e itself
  if (!exact) {
    // Close the residual the target's motion does not carry away, no faster than one can stop.
    const double r = e - vt * dt;
    const double w =
        std::copysign(std::min(std::abs(r) / dt, detail::stopping_speed(std::abs(r), amax, dt)), r);
    const double v_des = std::clamp(vt + w, v_lo, v_hi);
    const double a_used = std::clamp((v_des - v) / dt, -amax, amax);
    x_new = x + (v + a_used * dt) * dt;
    v_new = (x_new - x) / dt;
  }
  v = v_new;
  x = x_new;
  return !exact;
}

struct ActuatorCommand {
  Lengths length{};            // m: commanded, after limiting
  Lengths velocity{};          // m/s
  std::uint8_t soft_mask = 0;  // bit i: the soft map changed actuator i's length
  std::uint8_t rate_mask = 0;  // bit i: the velocity or acceleration limit acted
  std::uint8_t hard_mask = 0;  // bit i: the last hard clip acted (should never happen)
  bool fault = false;          // this step held a non-finite input (or dt) off
  std::uint8_t limited() const { return soft_mask | rate_mask | hard_mask; }
};

class ActuatorLimiter {
 public:
  explicit ActuatorLimiter(const Geometry& g);

  // One step from raw lengths. A non-finite length holds that actuator's last valid target and
  // raises the fault for this step; the output keeps moving smoothly within the limits.
  const ActuatorCommand& step(const Lengths& raw, double dt);
  const ActuatorCommand& command() const { return cmd_; }
  std::uint64_t hard_clips() const { return hard_clips_; }
  void reset();  // back to neutral at rest, fault cleared

 private:
  const Geometry& g_;
  std::array<LengthTracker, kNumActuators> track_{};
  std::array<Lengths, 2> stroke_{}, linear_{};  // per side (0 shorter, 1 longer): E and e_s
  Lengths target_{};                            // last valid soft-limited target
  ActuatorCommand cmd_;
  std::uint64_t hard_clips_ = 0;
};

}  // namespace motioncue::platform
