// Storing the supervisor's target set to a file, for every instructor tool (the console's
// `store FILE`, the browser station's store): the set with who stored it, when, from which set,
// and the changes made since it was last taken whole (from the supervisor's history).
#pragma once

#include <cstdint>
#include <string>

#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/service/instructor_link.hpp"

namespace motioncue::service {

// user@host of this process, at most 40 characters.
std::string whoami();
// Local time of a wall-clock instant (ns since the epoch), strftime's format.
std::string clock_text(std::int64_t wall_ns, const char* format = "%H:%M:%S");
std::int64_t wall_now_ns();

// The file to store: the view's targets (have_targets and have_supervisor must hold), with its
// notes. `who` names the storer ("alice@sim1", "station session 1a2b from 10.0.0.5").
config::ParamSetFile set_to_store(const InstructorView& v, const std::string& who,
                                  std::int64_t wall_ns);

}  // namespace motioncue::service
