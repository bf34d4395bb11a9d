// Schedules (configs/schedules/*.yaml) and pilot profiles (configs/pilots/*.yaml).
#pragma once

#include <optional>
#include <string>

#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/supervisor/supervisor.hpp"

namespace motioncue::config {

// Paths inside a file are relative to that file's directory.
std::string relative_to(const std::string& file, const std::string& path);

// sets: {key: FILE.yaml}, rules: [{phase, on_ground?, touchdown?, turbulence_at_least?, set}],
// default: key. Every set is loaded and validated at loop_dt.
supervisor::Schedule load_schedule(const std::string& path, double loop_dt = kNominalLoopDt);

struct PilotProfile {
  std::string pilot;
  std::string params;    // path of the preferred set
  std::string schedule;  // path of the pilot's schedule, or empty
};
PilotProfile load_pilot(const std::string& path);

}  // namespace motioncue::config
