// Rest-to-rest motion of the six actuators to a target: x(t) = x0 + d s(t/T) with the quintic
// s = 10 u^3 - 15 u^4 + 6 u^5 (zero speed and acceleration at both ends), over the common
// duration T that puts every actuator's peak speed (1.875 d/T), acceleration (5.774 d/T^2)
// and jerk (60 d/T^3) within bounds. Closed form: planned once per transition.
#pragma once

#include "motioncue/platform/geometry.hpp"

namespace motioncue::platform {

class Profile {
 public:
  Profile() = default;
  Profile(const Lengths& from, const Lengths& to, const ProfileParams& limits);
  double position(std::size_t i, double t) const;  // holds the target after duration()
  double duration() const { return T_; }

 private:
  Lengths from_{}, to_{};
  double T_ = 0;
};

// One tick of braking to rest within acceleration a_max and jerk j_max, along the time-optimal
// switching curve a = -sign(v) sqrt(2 j |v|). Returns true once at rest (v = a = 0). The state
// is always what the positions written show (v and a are their differences over the tick).
bool brake_step(double& x, double& v, double& a, double a_max, double j_max, double dt);

}  // namespace motioncue::platform
