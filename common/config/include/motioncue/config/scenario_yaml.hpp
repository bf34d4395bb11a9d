// Flight scenario files (configs/scenarios/*.yaml) for the flight model stub.
#pragma once

#include <string>

#include "motioncue/offline/flight_scenarios.hpp"

namespace motioncue::config {

struct FlightScenario {
  std::string name;
  offline::FlightTrack flight;
};

// type: builtin (formula: one of the offline runner's), manoeuvre, approach, touch-and-go, or
// csv (file: relative to the scenario file). Errors "FILE:LINE: FIELD: message".
FlightScenario load_flight_scenario(const std::string& path, double rate_hz);

}  // namespace motioncue::config
