// How strong and how well shaped the cues are, over a run: per axis, the RMS of the simulator's
// cue at the pilot's head against the aircraft's (strength), their correlation coefficient
// (shape: the paper finds it matters more to pilots than the amplitude), and the false cues the
// report defines (a specific force of the wrong sign; a tilt felt as a rotation). Specific force
// is taken as its departure from level flight at rest. Plain accumulation: no I/O.
#pragma once

#include <array>
#include <cstdint>

#include "motioncue/math/frames.hpp"

namespace motioncue::offline {

class CueMetrics {
 public:
  static constexpr double kWrongSign = 0.3;  // m/s^2: each of the two cues past it, either way
  static constexpr double kTiltFeltDps = 3.0 + 0.01;  // deg/s: the simulator's roll or pitch rate
  static constexpr double kStillDps = 1.0;            // deg/s: the aircraft's below it

  // One step: the aircraft's specific force and body rates, and the simulator's at the head.
  void add(const Vec3& f_aircraft, const Vec3& w_aircraft, const Vec3& f_sim, const Vec3& w_sim,
           double dt);

  // Axis 0..2: specific force x, y, z; 3..5: rates p, q, r.
  double aircraft_rms(int axis) const;  // m/s^2 or rad/s
  double strength(int axis) const;      // RMS(simulator) / RMS(aircraft); 0 for a still axis
  double correlation(int axis) const;   // Pearson's r; 0 for a still axis
  double wrong_sign_s() const { return wrong_sign_s_; }  // surge and sway
  double tilt_felt_s() const { return tilt_felt_s_; }    // roll and pitch

 private:
  struct Axis {
    double n = 0, sa = 0, ss = 0, saa = 0, sss = 0, sas = 0;
  };
  std::array<Axis, 6> axes_{};
  double wrong_sign_s_ = 0, tilt_felt_s_ = 0;
};

}  // namespace motioncue::offline
