#include "motioncue/platform/reference.hpp"

#include <algorithm>
#include <cmath>

#include "motioncue/platform/profile.hpp"

namespace motioncue::platform {

namespace {

// More ticks than any brake from within the limits takes (about 0.3 s at 1 kHz); a brake still
// running after them is treated as not viable.
constexpr int kMaxBrakeTicks = 100000;

}  // namespace

bool brake_clearly_viable(const RefState& s, const ReferenceLimits& lim, double dt) {
  const double j = lim.jerk, amax = lim.max_acceleration;
  // Peak speed of the brake: an acceleration along v adds a^2 / 2j before it is taken away; one
  // against v can carry the speed through zero by as much; a tick of slack for the discrete form.
  const double along = s.a * s.v > 0 ? s.a * s.a / (2 * j) : 0.0;
  const double against = s.a * s.v <= 0 ? s.a * s.a / (2 * j) : 0.0;
  const double v_peak = std::max(std::abs(s.v) + along, against) + amax * dt;
  if (v_peak > lim.max_velocity) return false;
  // Its duration: the acceleration turned to the switching curve (at most |a| + 2 amax at rate
  // j, counting a reversal), the constant-deceleration part, the last ramp, and slack.
  const double t = (std::abs(s.a) + 2 * amax) / j + v_peak / amax + 6 * dt;
  const double d = v_peak * t;
  return s.x - d >= lim.lo && s.x + d <= lim.hi;
}

bool brake_viable(const RefState& s, const ReferenceLimits& lim, double dt) {
  if (!(s.x >= lim.lo && s.x <= lim.hi && std::abs(s.v) <= lim.max_velocity)) return false;
  if (brake_clearly_viable(s, lim, dt)) return true;
  double x = s.x, v = s.v, a = s.a;
  for (int k = 0; k < kMaxBrakeTicks; ++k) {
    const bool rest = brake_step(x, v, a, lim.max_acceleration, lim.jerk, dt);
    if (!(x >= lim.lo && x <= lim.hi && std::abs(v) <= lim.max_velocity)) return false;
    if (rest) return true;
  }
  return false;
}

bool track_step(RefState& s, double x_target, double v_target, double a_target,
                const ReferenceLimits& lim, double dt) {
  const double w = kTrackingBandwidth;
  double a = a_target + w * w * (x_target - s.x) + 2 * w * (v_target - s.v);
  // Keep the acceleration that the jerk limit can take away before the speed limit is reached.
  const double j = lim.jerk;
  a = std::min(a, std::sqrt(2 * j * std::max(lim.max_velocity - s.v, 0.0)));
  a = std::max(a, -std::sqrt(2 * j * std::max(lim.max_velocity + s.v, 0.0)));
  a = std::clamp(a, s.a - j * dt, s.a + j * dt);
  a = std::clamp(a, -lim.max_acceleration, lim.max_acceleration);
  RefState next;
  next.a = a;
  next.v = s.v + a * dt;
  next.x = s.x + next.v * dt;
  if (brake_viable(next, lim, dt)) {
    s = next;
    return false;
  }
  brake_step(s.x, s.v, s.a, lim.max_acceleration, lim.jerk, dt);
  return true;
}

}  // namespace motioncue::platform
