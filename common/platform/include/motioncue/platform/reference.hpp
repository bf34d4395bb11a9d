// The reference the motion base writes to one actuator while it follows commands, kept safe by
// construction.
//
// The brake is brake_step() (profile.hpp): jerk- and acceleration-limited, time-optimal to rest.
// It is what an emergency stop, a park or a fault starts from whatever state the reference is
// in. A state is *viable* when that brake, run from it, stays inside the stroke [lo, hi] and
// never exceeds the speed limit. Each tick the reference either takes its tracking step, when
// the state it leads to is viable, or the brake's own step. The brake's successor is viable
// because the brake from there is the rest of the brake from here (brake_step depends on the
// state alone). The first state (at rest inside the stroke) is viable, so by induction every
// state is: whenever a stop takes over, at any tick, it stops inside the stroke within the speed,
// acceleration and jerk limits. This holds for a constant servo period dt.
//
// Tracking: a critically damped second-order law toward the target (position, speed and
// acceleration), with the jerk limited to the brake's, the acceleration to the command limit,
// and the acceleration that the speed limit can still absorb (a <= sqrt(2 j (vmax - v))).
#pragma once

namespace motioncue::platform {

struct ReferenceLimits {
  double max_velocity = 0;      // m/s
  double max_acceleration = 0;  // m/s^2
  double jerk = 0;              // m/s^3: of the tracking and of the brake
  double lo = 0, hi = 0;        // m: the stroke
};

// One actuator's reference: position, speed and acceleration over the last tick.
struct RefState {
  double x = 0;  // m
  double v = 0;  // m/s
  double a = 0;  // m/s^2
};

// Whether the brake run from s at step dt stays in [lo, hi] and within max_velocity. A cheap
// conservative bound answers far from the ends; near them, the brake itself is run.
bool brake_viable(const RefState& s, const ReferenceLimits& lim, double dt);

// The cheap bound alone: true only where the brake certainly stays inside (tests check it
// against the brake itself).
bool brake_clearly_viable(const RefState& s, const ReferenceLimits& lim, double dt);

// Bandwidth of the tracking law (rad/s), chosen against the jerk bound: the law asks for a jerk
// of about omega^3 times its position error, and above j / omega^3 the jerk limit slews it. A
// slewed second-order loop lags and limit-cycles: at 60 rad/s (0.46 mm) it did, mid-stroke, at
// about 3 Hz, with the brake overriding it (5233 ticks of the touch-and-go flight offline, the
// base 45-66 mm off a periodic flight's commands, +-10 m/s^2 at the pilot's head; 40 rad/s still
// did on the 10 deg roll). At 20 rad/s the loop stays linear up to 12.5 mm of error, ten times
// what it meets; the feedforward of the command's speed and acceleration carries the motion, so
// the base follows within 3 to 6 mm (tests/behaviour/test_offline_runner.cpp). Slow against the
// 1 kHz tick (omega dt = 0.02).
inline constexpr double kTrackingBandwidth = 20.0;

// One tick toward the target. Returns true when the tracking step was not viable and the brake
// step was taken instead.
bool track_step(RefState& s, double x_target, double v_target, double a_target,
                const ReferenceLimits& lim, double dt);

}  // namespace motioncue::platform
