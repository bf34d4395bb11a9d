#include <cmath>

#include "motioncue/platform/kinematics.hpp"

namespace motioncue::platform {

namespace {

bool finite(const Vec3& v) {
  return v.allFinite();
}

void positive(std::vector<GeometryIssue>& out, const std::string& field, double v) {
  if (!(v > 0) || !std::isfinite(v)) out.push_back({field, "must be a positive number"});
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
  positive(out, "actuator.min_length_m", g.min_length);
  if (!(g.max_length > g.min_length))
    out.push_back({"actuator.max_length_m", "must be greater than min_length_m"});
  positive(out, "actuator.max_velocity_mps", g.max_velocity);
  positive(out, "actuator.max_acceleration_mps2", g.max_acceleration);
  if (!(g.soft_zone > 0 && g.soft_zone < 1))
    out.push_back({"actuator.soft_zone_fraction", "must be in (0, 1)"});
  if (!(g.end_margin >= 0 && g.end_margin <= 0.1 * (g.max_length - g.min_length)))
    out.push_back({"actuator.end_margin_m", "must be in [0, a tenth of the stroke]"});
  if (!finite(g.pilot_head)) out.push_back({"pilot_head_m", "is not finite"});
  positive(out, "servo.bandwidth_hz", g.servo.bandwidth);
  positive(out, "servo.damping", g.servo.damping);
  positive(out, "servo.max_velocity_mps", g.servo.max_velocity);
  positive(out, "servo.max_acceleration_mps2", g.servo.max_acceleration);
  positive(out, "profile.max_velocity_mps", g.profile.max_velocity);
  positive(out, "profile.max_acceleration_mps2", g.profile.max_acceleration);
  positive(out, "profile.max_jerk_mps3", g.profile.max_jerk);
  positive(out, "profile.brake_jerk_mps3", g.profile.brake_jerk);
  if (!(g.profile.park_margin >= 0) || !(g.profile.park_margin < g.max_length - g.min_length))
    out.push_back({"profile.park_margin_m", "must be in [0, stroke)"});
  if (g.profile.max_velocity > g.max_velocity)
    out.push_back({"profile.max_velocity_mps", "exceeds actuator.max_velocity_mps"});
  positive(out, "profile.engage_fade_s", g.profile.engage_fade);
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
