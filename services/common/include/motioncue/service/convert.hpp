// Between the algorithm blocks' plain structs and the IDL messages: the only place that knows
// both, so the services stay thin.
#pragma once

#include <string>

#include "AircraftMotion.h"
#include "Control.h"
#include "Platform.h"
#include "motioncue/platform/actuator_transform.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/washout/params.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::service {

// Header of a sample derived from `from` (same sample time and origin), stamped now.
void derive_header(msg::Header& h, const msg::Header& from, unsigned long long seq);

washout::WashoutInput washout_input(const msg::AircraftMotion& m);
void fill_pose(msg::PlatformPose& p, const washout::WashoutOutput& o, unsigned long long rejected);
platform::Pose pose_of(const msg::PlatformPose& p);
void fill_command(msg::ActuatorCommand& c, const platform::ActuatorOutput& o,
                  unsigned long long hard_clips);
platform::Lengths lengths_of(const msg::ActuatorCommand& c);
void fill_state(msg::PlatformState& s, const platform::BaseStatus& b);

// Every schema parameter by name, SI.
void fill_params(std::vector<msg::Param>& out, const washout::WashoutParams& p);
// A complete, known set back into WashoutParams; false with the reason otherwise (nothing is
// written to `out` then).
bool params_from(const std::vector<msg::Param>& in, const std::string& cost_order,
                 washout::WashoutParams& out, std::string* why);

}  // namespace motioncue::service
