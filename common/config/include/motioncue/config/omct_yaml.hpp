// The input amplitudes of motioncue-omct's six runs (configs/evaluation/omct.yaml).
#pragma once

#include <array>
#include <string>

namespace motioncue::config {

// SI, in the runs' order (roll, pitch, yaw rate in rad/s; surge, sway, heave in m/s^2). Errors
// name the file, line and key.
std::array<double, 6> load_omct_amplitudes(const std::string& path);

}  // namespace motioncue::config
