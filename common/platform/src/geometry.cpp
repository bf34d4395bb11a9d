#include <cmath>
#include <sstream>

#include "motioncue/platform/kinematics.hpp"

namespace motioncue::platform {

namespace {

bool finite(const Vec3& v) {
  return v.allFinite();
}

// In (0, hi] (the bound of a base of this class, with room to spare).
void up_to(std::vector<GeometryIssue>& out, const std::string& field, double v, double hi,
           const char* unit) {
  if (!(v > 0 && v <= hi)) {
    std::ostringstream os;
    os << "must be in (0, " << hi << "] " << unit;
    out.push_back({field, os.str()});
  }
}

}  // namespace

std::vector<GeometryIssue> validate(Geometry& g) {
  std::vector<GeometryIssue> out;
  for (const auto* set : {&g.base, &g.platform}) {
    const std::string field = set == &g.base ? "base_joints_m" : "platform_joints_m";
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      if (!finite((*set)[i]))
        out.push_back({field, "joint " + std::to_string(i + 1) + " is not finite"});
      for (std::size_t j = 0; j < i; ++j)
        if (((*set)[i] - (*set)[j]).norm() < 1e-3)
          out.push_back({field, "joints " + std::to_string(j + 1) + " and " +
                                    std::to_string(i + 1) + " coincide"});
    }
  }
  up_to(out, "actuator.min_length_m", g.min_length, 10, "m");
  if (!(g.max_length > g.min_length && g.max_length <= 10))
    out.push_back({"actuator.max_length_m", "must be greater than min_length_m, at most 10 m"});
  up_to(out, "actuator.max_velocity_mps", g.max_velocity, 5, "m/s");
  up_to(out, "actuator.max_acceleration_mps2", g.max_acceleration, 100, "m/s^2");
  if (!(g.soft_zone > 0 && g.soft_zone < 1))
    out.push_back({"actuator.soft_zone_fraction", "must be in (0, 1)"});
  if (!(g.end_margin >= 0 && g.end_margin <= 0.1 * (g.max_length - g.min_length)))
    out.push_back({"actuator.end_margin_m", "must be in [0, a tenth of the stroke]"});
  if (!finite(g.pilot_head)) out.push_back({"pilot_head_m", "is not finite"});
  // The simulated servo is integrated at the servo rate (1 kHz): 50 Hz keeps it well resolved
  // (an electric actuator's position loop is 10 to 30 Hz).
  up_to(out, "servo.bandwidth_hz", g.servo.bandwidth / (2 * kPi), 50, "Hz");
  up_to(out, "servo.damping", g.servo.damping, 5, "(dimensionless)");
  up_to(out, "servo.max_velocity_mps", g.servo.max_velocity, 5, "m/s");
  up_to(out, "servo.max_acceleration_mps2", g.servo.max_acceleration, 100, "m/s^2");
  up_to(out, "profile.max_velocity_mps", g.profile.max_velocity, 5, "m/s");
  up_to(out, "profile.max_acceleration_mps2", g.profile.max_acceleration, 100, "m/s^2");
  up_to(out, "profile.max_jerk_mps3", g.profile.max_jerk, 1e4, "m/s^3");
  up_to(out, "profile.brake_jerk_mps3", g.profile.brake_jerk, 1e4, "m/s^3");
  if (!(g.profile.park_margin >= 0) || !(g.profile.park_margin < g.max_length - g.min_length))
    out.push_back({"profile.park_margin_m", "must be in [0, stroke)"});
  if (g.profile.max_velocity > g.max_velocity)
    out.push_back({"profile.max_velocity_mps", "exceeds actuator.max_velocity_mps"});
  if (!(g.profile.engage_fade >= 0.05 && g.profile.engage_fade <= 30))
    out.push_back({"profile.engage_fade_s", "must be in [0.05, 30] s"});
  // The watchdog is the base's last line: a timeout longer than a few tenths of a second is a
  // watchdog switched off. The servo step must stay below it (MotionBase refuses longer steps).
  if (!(g.command_timeout >= 0.005 && g.command_timeout <= 0.5))
    out.push_back({"command_timeout_s", "must be in [0.005, 0.5] s"});
  if (!(g.first_command_timeout >= g.command_timeout && g.first_command_timeout <= 600))
    out.push_back({"first_command_timeout_s", "must be in [command_timeout_s, 600] s"});
  if (!out.empty()) return out;

  g.neutral = inverse_kinematics(g, Pose{});
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const double l = g.neutral[i];
    if (!(l > g.min_length && l < g.max_length))
      out.push_back({l <= g.min_length ? "actuator.min_length_m" : "actuator.max_length_m",
                     "neutral pose unreachable: actuator " + std::to_string(i + 1) + " length " +
                         std::to_string(l) + " m outside [" + std::to_string(g.min_length) + ", " +
                         std::to_string(g.max_length) + "]"});
  }
  return out;
}

}  // namespace motioncue::platform
