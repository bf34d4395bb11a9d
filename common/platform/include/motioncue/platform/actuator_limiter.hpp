// Soft limiting per actuator (the paper's Ref. 10 idea, settled in ALGORITHM.md), then
// velocity and acceleration limits, then a last hard clip to the stroke.
//
// Soft map of the extension e = l - l_neutral with stroke E on that side and soft zone m:
//   |e| <= e_s = (1 - m) E:  e_out = e
//   beyond:                  e_out = sign(e) (e_s + (E - e_s) tanh((|e| - e_s) / (E - e_s)))
// C1 at e_s (slope 1 on both sides) and never past E.
#pragma once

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
  double a = 0;       // m/s^2 over the last step
  double target = 0;  // m: the previous target, for its speed
  // Returns true when a limit acted; otherwise x lands on the target exactly.
  bool step(double target, double dt, double vmax, double amax, double lo, double hi);
};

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
  Lengths target_{};  // last valid soft-limited target
  ActuatorCommand cmd_;
  std::uint64_t hard_clips_ = 0;
};

}  // namespace motioncue::platform
