// The motion-base driver section of a geometry file (configs/platform/*.yaml, key `driver`):
// which driver the platform runs and its settings. Absent, the simulated base.
//
//   driver:
//     kind: moog6dof2000e        # simulated | moog6dof2000e
//     moog6dof2000e:
//       base: 192.168.10.2:991   # the base's address and port
//       bind: 0.0.0.0:0          # the local address and port it is sent from (0: any)
//       rate_hz: 60              # frames per second (the base's rate)
//       silent_s: 0.25           # no valid response for this long: the base is silent
//       engage_timeout_s: 30
//       park_timeout_s: 30
#pragma once

#include <string>

#include "motioncue/platform/moog_driver.hpp"

namespace motioncue::config {

struct DriverConfig {
  std::string kind = "simulated";
  std::string base, bind = "0.0.0.0:0";  // moog6dof2000e: ADDR:PORT
  platform::MoogDriverOptions moog;
};

// Unknown keys rejected, numbers in their bounds; every error is "FILE:LINE: FIELD: message".
DriverConfig load_driver(const std::string& path);
DriverConfig parse_driver(const std::string& text, const std::string& source);

// "ADDR:PORT" with a dotted IPv4 address and a port 0..65535; false when it is not one.
bool is_ipv4_endpoint(const std::string& s);

}  // namespace motioncue::config
