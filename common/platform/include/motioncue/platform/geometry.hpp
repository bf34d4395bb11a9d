// Geometry and limits of a six-actuator synergistic motion base, as explicit joint coordinates.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "motioncue/math/frames.hpp"

namespace motioncue::platform {

inline constexpr std::size_t kNumActuators = 6;
using Lengths = std::array<double, kNumActuators>;

// Each actuator as a second-order position servo (the simulated base).
struct ServoParams {
  double bandwidth = 0;         // rad/s: natural frequency of the position loop
  double damping = 0;           // -
  double max_velocity = 0;      // m/s: saturation
  double max_acceleration = 0;  // m/s^2: saturation
};

// Bounds of the engage and settle profiles, per actuator.
struct ProfileParams {
  double max_velocity = 0;      // m/s
  double max_acceleration = 0;  // m/s^2
  double max_jerk = 0;          // m/s^3
  double brake_jerk = 0;        // m/s^3: bringing a moving base to rest before a profile
  double park_margin = 0;       // m: parked length above the minimum length
  double engage_fade = 0;       // s: entering ENGAGED, the commands fade in from neutral
};

struct Geometry {
  std::string name;
  std::array<Vec3, kNumActuators> base{};      // B_i, inertial axes, origin at the SRP's neutral
  std::array<Vec3, kNumActuators> platform{};  // A_i, simulator axes, from the SRP
  double min_length = 0, max_length = 0;       // m: actuator length limits (joint to joint)
  double max_velocity = 0;                     // m/s: command velocity limit
  double max_acceleration = 0;                 // m/s^2: command acceleration limit
  double soft_zone = 0;                        // -: fraction m of the stroke on each side
  double end_margin = 0;  // m: the base's reference keeps this clear of each end (room for the
                          // servo's tracking error, so the measured length never reaches it)
  Vec3 pilot_head = Vec3::Zero();  // m: pilot's head from the SRP, simulator axes
  ServoParams servo;
  ProfileParams profile;
  double command_timeout = 0;        // s: the base settles when commands are older than this
  double first_command_timeout = 0;  // s: engaged, it waits this long for a first command

  // Derived at validation: neutral length of each actuator.
  Lengths neutral{};
};

struct GeometryIssue {
  std::string field;
  std::string message;
};

// Checks a geometry and fills `neutral`: six distinct joints each, finite values, limits that
// are consistent, and the neutral pose inside every actuator's stroke. Empty when valid.
std::vector<GeometryIssue> validate(Geometry& g);

}  // namespace motioncue::platform
