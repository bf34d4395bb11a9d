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
//
//   driver:
//     kind: template             # a hobby controller: frames rendered from templates
//     template:
//       output: serial:/dev/ttyACM0   # or udp:ADDR:PORT
//       baud: 115200             # serial: 8N1 at this rate
//       rate_hz: 100             # frames per second
//       values: lengths          # or pose: surge, sway, heave (m), roll, pitch, yaw (rad)
//       pose_range: [[-0.2, 0.2], [-0.2, 0.2], [-0.2, 0.2], [-0.35, 0.35], [-0.35, 0.35],
//                    [-0.4, 0.4]]    # with pose: each axis's range onto the field's
//       field: {bits: 16, signed: false, byte_order: big, text: false, lo: 0.722, hi: 1.042}
//       start: ""                # sent on engage (no fields)
//       frame: "<255><255><A1><A2><A3><A4><A5><A6>"
//       stop: ""                 # sent once parked, on a fault's settle, at exit (no fields)
#pragma once

#include <string>

#include "motioncue/platform/frame_template.hpp"
#include "motioncue/platform/moog_driver.hpp"
#include "motioncue/platform/template_driver.hpp"

namespace motioncue::config {

struct DriverConfig {
  std::string kind = "simulated";
  std::string base, bind = "0.0.0.0:0";  // moog6dof2000e: ADDR:PORT
  platform::MoogDriverOptions moog;
  // template: where the frames go ("serial:PATH" or "udp:ADDR:PORT"), and how.
  std::string output;
  int baud = 115200;
  platform::TemplateDriverOptions tmpl;
  platform::FieldFormat field;
  std::string start, frame, stop;  // template texts, checked at load
};

// Unknown keys rejected, numbers in their bounds; every error is "FILE:LINE: FIELD: message".
DriverConfig load_driver(const std::string& path);
DriverConfig parse_driver(const std::string& text, const std::string& source);

// "ADDR:PORT" with a dotted IPv4 address and a port 0..65535; false when it is not one.
bool is_ipv4_endpoint(const std::string& s);

}  // namespace motioncue::config
