#include "motioncue/platform/profile.hpp"

#include <algorithm>
#include <cmath>

namespace motioncue::platform {

Profile::Profile(const Lengths& from, const Lengths& to, const ProfileParams& lim)
    : from_(from), to_(to) {
  double d = 0;
  for (std::size_t i = 0; i < kNumActuators; ++i) d = std::max(d, std::abs(to[i] - from[i]));
  T_ = std::max({1.875 * d / lim.max_velocity, std::sqrt(5.7735027 * d / lim.max_acceleration),
                 std::cbrt(60.0 * d / lim.max_jerk), 1e-3});
}

double Profile::position(std::size_t i, double t) const {
  if (t >= T_) return to_[i];
  const double u = t / T_;
  const double s = u * u * u * (10 + u * (-15 + 6 * u));
  return from_[i] + (to_[i] - from_[i]) * s;
}

bool brake_step(double& x, double& v, double& a, double a_max, double j_max, double dt) {
  if (v == 0 && a == 0) return true;
  // The last bit of speed, taken in one tick: x stays, so this tick's acceleration is -v/dt, and
  // the next tick's (back to zero) is v/dt. Both within a tick of jerk: the state stays what
  // the written positions show, so whatever follows the brake starts from the truth.
  if (std::abs(v) <= j_max * dt * dt && std::abs(a + v / dt) <= j_max * dt) {
    a = -v / dt;
    v = 0;
    return false;
  }
  if (v == 0 && std::abs(a) <= j_max * dt) {
    a = 0;
    return true;
  }
  const double a_ref = -std::copysign(std::min(a_max, std::sqrt(2 * j_max * std::abs(v))), v);
  a += std::clamp(a_ref - a, -j_max * dt, j_max * dt);
  v += a * dt;
  x += v * dt;
  return false;
}

}  // namespace motioncue::platform
