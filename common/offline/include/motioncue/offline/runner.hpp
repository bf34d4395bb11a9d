// The whole motion chain in one process, no DDS: track in, one output row per step. The same
// stages as the services, in the same order (stages::WashoutStage, and stages::ActuatorStage
// when a geometry is given), each stepped on its input's sample time as the services step it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/offline/cue_metrics.hpp"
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
  // Steps in which the washout's own limiters acted (WashoutOutput::limited): the scaled
  // specific force's limit, the scaled angular rate's, the tilt-rate limit.
  std::uint64_t washout_force_limited = 0, washout_rate_limited = 0, washout_tilt_limited = 0;
  std::uint64_t hard_clips = 0;  // actuator-steps where the last hard clip acted
  // With the base (RunOptions::base): its servo ticks, and what its safety did in them.
  std::uint64_t base_ticks = 0;
  std::uint64_t base_brake_overrides = 0;  // actuator ticks the brake envelope overrode tracking
  std::uint64_t base_clamps = 0;           // ticks the last clamp to the stroke acted
  std::uint64_t base_faults = 0;
  std::uint64_t preroll_ticks = 0;  // ticks to engage before the track's first sample
  std::string base_final_mode;
  CueMetrics cues;  // the pilot's cues against the aircraft's, every step
};

// What the chain is, offline: the washout stage alone; with a geometry the actuator stage too;
// and with `base`, the platform's servo (stages::PlatformServo over the simulated driver) at
// `base_rate`, engaged before the track starts and fed each actuator command at the first tick
// after it, as the platform service takes it.
struct RunOptions {
  const platform::Geometry* geometry = nullptr;
  bool base = false;
  double base_rate = 1000;  // Hz: the platform's --rate
};

// Output columns, in order, for a run with or without actuator lengths, and with the base: its
// measured lengths m1..m6 and its mode (MotionBase's Mode, as the IDL numbers it).
std::vector<std::string> output_columns(bool with_actuators, bool with_base = false);

// Runs the washout over `track` and, with a geometry, the actuator block (pilot's head from the
// geometry; without one, f_p is the specific force at the SRP). Writes `out_path`; throws
// std::runtime_error on I/O errors.
RunSummary run_offline(const Track& track, const washout::WashoutParams& params,
                       const std::string& out_path, const platform::Geometry* geometry = nullptr);
// The same, with the options: throws std::invalid_argument for a base without a geometry or a
// base rate that is not a whole multiple of the track's, at least as fast.
RunSummary run_offline(const Track& track, const washout::WashoutParams& params,
                       const std::string& out_path, const RunOptions& options);

}  // namespace motioncue::offline
