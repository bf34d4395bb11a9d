// Objective Motion Cueing Test (OMCT, after ICAO Doc 9625's tests of Hosman and Advani): the
// frequency response of the whole motion system at the pilot reference point, from sinusoids.
//
// The pilot reference point is the pilot's head (Geometry::pilot_head, from the SRP): the washout
// takes the aircraft's motion there (its cockpit reference point) and computes the simulator's
// specific force there, so input and output are at one point, as the test requires. The aircraft
// rotates about that point without translating: in the rotational runs its specific force is
// gravity turned by its attitude (pitch theta: f_x = g sin(theta); roll phi: f_y = -g sin(phi)).
//
// Ten tests from six runs:
//   1 pitch, 2 roll, 3 yaw: body rate in -> the simulator's body rate out;
//   4 surge, 5 sway, 6 heave: specific force increment in -> the simulator's increment out;
//   7 pitch -> surge, 8 roll -> sway: the simulator's surge (sway) specific force over the
//     aircraft's own on that axis (g sin(theta), -g sin(phi)): 1 is what the aircraft gives;
//   9 surge -> pitch, 10 sway -> roll: the simulator's pitch (roll) rate over the rate of the
//     attitude whose gravity would give that specific force (d/dt of f_x/g, of -f_y/g): 1 is
//     perfect tilt coordination.
// "Achieved": the whole chain (washout, actuator block, MotionBase over the simulated servos),
// the measured lengths through forward kinematics, and the rates and specific force derived at
// the pilot's head from that pose at the servo rate. "Washout only": the washout's own outputs.
// Plain C++: no files, no clocks.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "motioncue/platform/geometry.hpp"
#include "motioncue/washout/params.hpp"

namespace motioncue::offline {

struct OmctTest {
  int number;          // 1..10
  const char* name;    // "pitch", "pitch-surge", ...
  const char* input;   // "pitch rate", "surge specific force", ...
  const char* output;  // what is measured
  int run;             // the run it is measured in: 0..2 rates p, q, r; 3..5 forces x, y, z
  int out_axis;        // 0..2 rate p, q, r; 3..5 specific force x, y, z (simulator)
};
const std::array<OmctTest, 10>& omct_tests();
// The run of each test: 0 roll rate, 1 pitch rate, 2 yaw rate, 3 surge, 4 sway, 5 heave.
const char* omct_run_name(int run);

// Twelve frequencies 10^(k/5) rad/s, k = -5..6 (0.100 to 15.85 rad/s).
std::array<double, 12> omct_frequencies();

struct OmctOptions {
  double rate_hz = 500;           // washout and actuator block
  int servo_per_sample = 2;       // base ticks per sample (1 kHz)
  bool washout_only = false;      // the washout's own outputs instead of the achieved motion
  double distortion_limit = 0.1;  // a point is flagged "not sinusoidal" above this
};

struct OmctPoint {
  int test = 0;
  double frequency = 0;   // rad/s
  double gain = 0;        // dimensionless (see above)
  double phase_deg = 0;   // output after input, degrees in (-180, 180]
  bool steady = false;    // the two measured halves agree within 1% and 1 deg
  double distortion = 0;  // rms of what is not the fundamental (nor the mean) over its amplitude
  bool limited = false;   // a limit acted while it was measured (washout, actuators, base)
};

// One run at one frequency: the points of every test measured in it. `amplitude` is of the run's
// input: rad/s for the rate runs, m/s^2 for the force runs. The geometry is needed for the
// achieved motion (and gives the pilot's head); washout-only uses its pilot_head alone.
std::vector<OmctPoint> omct_run(const washout::WashoutParams& params,
                                const platform::Geometry& geometry, int run, double omega,
                                double amplitude, const OmctOptions& options);

}  // namespace motioncue::offline
