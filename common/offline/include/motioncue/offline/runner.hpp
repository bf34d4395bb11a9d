// The whole motion chain in one process, no DDS: track in, one output row per step. The same
// stages as the services, in the same order (stages::WashoutStage, and stages::ActuatorStage
// when a geometry is given), each stepped on its input's sample time as the services step it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/offline/track.hpp"
#include "motioncue/platform/geometry.hpp"
#include "motioncue/washout/params.hpp"

namespace motioncue::offline {

struct RunSummary {
  std::uint64_t steps = 0;
  std::uint64_t rejected = 0;        // steps the washout refused (non-finite input)
  std::uint64_t skipped = 0;         // samples not after the one before (no row, as no pose)
  Vec3 max_abs_S = Vec3::Zero();     // m
  Vec3 max_abs_beta = Vec3::Zero();  // rad
  std::uint64_t limited_steps = 0;   // steps where soft, rate or hard limiting acted
  std::uint64_t hard_clips = 0;      // actuator-steps where the last hard clip acted
};

// Output columns, in order, for a run with or without actuator lengths.
std::vector<std::string> output_columns(bool with_actuators);

// Runs the washout over `track` and, with a geometry, the actuator block (pilot's head from the
// geometry; without one, f_p is the specific force at the SRP). Writes `out_path`; throws
// std::runtime_error on I/O errors.
RunSummary run_offline(const Track& track, const washout::WashoutParams& params,
                       const std::string& out_path, const platform::Geometry* geometry = nullptr);

}  // namespace motioncue::offline
