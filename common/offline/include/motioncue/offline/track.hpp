// Aircraft motion as a uniformly sampled track: what the offline runner and the flight stub
// feed the washout.
#pragma once

#include <string>
#include <vector>

#include "motioncue/math/frames.hpp"

namespace motioncue::offline {

struct AircraftSample {
  double t = 0;                    // s
  Vec3 f = Vec3(0, 0, -kGravity);  // m/s^2: body specific force at the cockpit
  Vec3 w = Vec3::Zero();           // rad/s: body rates p, q, r
  bool on_ground = false;
  bool touchdown = false;
  double turbulence = 0;  // turbulence level (0 none)
};

struct Track {
  std::vector<AircraftSample> samples;
  double dt = 0;           // s: uniform step
  bool has_flags = false;  // flags came from the input
};

// Linear interpolation onto a new uniform rate (flags: the earlier sample's).
Track resample(const Track& in, double rate_hz);

// The same flight at another intensity: each sample's departure from level flight at rest
// (specific force [0, 0, -g], no rotation) times k, flags unchanged.
Track with_intensity(const Track& in, double k);

// The paper's idealised single-degree-of-freedom inputs (ALGORITHM.md, "Testing the Algorithm").
struct ScenarioInfo {
  std::string name;
  double duration_s;
  std::string formula;
};
const std::vector<ScenarioInfo>& builtin_scenarios();
// Throws std::invalid_argument for an unknown name.
Track make_scenario(const std::string& name, double rate_hz);

}  // namespace motioncue::offline
