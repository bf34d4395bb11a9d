// Fast DDS's log, routed once per process to stderr under the process's name and rate-limited
// per category.
#pragma once

#include <string>

namespace motioncue::bus {

void route_fastdds_log(const std::string& process_name);

}  // namespace motioncue::bus
