// Single-axis reach of a geometry: how far the SRP can go along each axis alone, from neutral,
// with every actuator inside [min_length, max_length].
#pragma once

#include <array>

#include "motioncue/platform/geometry.hpp"

namespace motioncue::platform {

struct AxisReach {
  double plus = 0, minus = 0;  // m for x, y, z; rad for roll, pitch, yaw (both positive)
};

// Bisection to 1e-7 along each of the six axes.
std::array<AxisReach, 6> workspace_reach(const Geometry& g);

}  // namespace motioncue::platform
