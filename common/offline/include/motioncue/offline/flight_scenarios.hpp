// Flight scenarios for the flight model stub: plain formulas and filters, no I/O. Each makes a
// uniformly sampled track of body specific force and rates at the cockpit, with flags and the
// information variables an instructor watches.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motioncue/offline/track.hpp"

namespace motioncue::offline {

struct InfoSample {
  double airspeed = 0;           // m/s
  double altitude = 0;           // m above the runway
  Vec3 attitude = Vec3::Zero();  // rad: roll, pitch, heading
};

struct FlightTrack {
  Track track;
  std::vector<InfoSample> info;  // one per sample
};

// Boeing 747-like manoeuvres (coordinated, at approach speed).
struct ManoeuvreSpec {
  std::string kind;                  // "turn-entries" (three alternating) or "pushover-pullup"
  double airspeed = 80;              // m/s
  double bank = 25 * kDegToRad;      // rad: turn entries
  double roll_rate = 5 * kDegToRad;  // rad/s: turn entries
  double load_delta = 0.3;           // g: pushover/pull-up excursion of the load factor
};

// Dryden turbulence (MIL-F-8785C, low altitude): gust velocities from seeded white noise
// through the Dryden shaping filters, turned into body specific force and rates by the
// aircraft's gust response (lift slope, side force, roll). Same seed, same gusts.
struct TurbulenceSpec {
  double intensity = 1.5;  // m/s: rms of the vertical gust (sigma_w)
  double altitude = 150;   // m: sets the scale lengths
  double airspeed = 75;    // m/s
  std::uint64_t seed = 1;
  double lift_response = 0.54;   // (m/s^2)/(m/s): vertical acceleration per m/s of w_g (747)
  double side_response = 0.12;   // (m/s^2)/(m/s): lateral acceleration per m/s of v_g
  double roll_response = 0.004;  // (rad/s)/(m/s): roll rate per m/s of lateral gust
};

struct ApproachSpec {
  TurbulenceSpec turbulence;
  double glide_slope = 3 * kDegToRad;  // rad
  double start_altitude = 300;         // m
};

struct TouchAndGoSpec {
  TurbulenceSpec turbulence;  // light turbulence on final
  double approach_time = 20;  // s before the flare
  double flare_time = 4;      // s
  double sink_rate = 1.2;     // m/s at touchdown
  double bump = 0.35;         // g: peak of the touchdown bump
  double ground_time = 10;    // s rolling: rumble, then take-off acceleration
  double climb_time = 15;     // s after lift-off
};

FlightTrack make_manoeuvre(const ManoeuvreSpec& s, double duration, double rate_hz);
FlightTrack make_approach(const ApproachSpec& s, double duration, double rate_hz);
FlightTrack make_touch_and_go(const TouchAndGoSpec& s, double rate_hz);
// A track without information variables (replay, built-in scenarios): level at 0 m, 0 m/s.
FlightTrack with_still_info(Track t);

// Gust velocities [u_g, v_g, w_g] (m/s) sampled at dt; for tests of the shaping filters.
std::vector<Vec3> dryden_gusts(const TurbulenceSpec& s, std::size_t n, double dt);

}  // namespace motioncue::offline
