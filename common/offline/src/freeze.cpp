#include "motioncue/offline/freeze.hpp"

#include <algorithm>
#include <stdexcept>

namespace motioncue::offline {

FlightFreeze::FlightFreeze(double fade_s) : fade_s_(fade_s) {
  if (!(fade_s > 0)) throw std::invalid_argument("freeze fade must be > 0 s");
}

double FlightFreeze::weight() const {
  return tau_ * tau_ * (3 - 2 * tau_);  // smoothstep: zero slope at both ends
}

AircraftSample FlightFreeze::step(const AircraftSample& track, double dt) {
  const double d = dt / fade_s_;
  tau_ = std::clamp(frozen_ ? tau_ + d : tau_ - d, 0.0, 1.0);
  if (tau_ == 0) return track;  // running: the track, bit for bit
  const double w = weight();
  AircraftSample out = track;
  out.f = (1 - w) * track.f + w * Vec3(0, 0, -kGravity);
  out.w = (1 - w) * track.w;
  return out;
}

}  // namespace motioncue::offline
