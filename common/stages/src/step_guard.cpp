#include "motioncue/stages/step_guard.hpp"

#include <cmath>

namespace motioncue::stages {

std::optional<double> StepGuard::restart(double t, std::uint64_t epoch) {
  if (started_) ++restarts_;
  started_ = true;
  epoch_ = epoch;
  prev_ = t;
  behind_ = 0;
  return dt_;
}

std::optional<double> StepGuard::dt(double t, std::uint64_t epoch) {
  if (!std::isfinite(t)) {
    ++non_finite_;
    return std::nullopt;
  }
  if (!started_ || epoch != epoch_) return restart(t, epoch);
  double dt = t - prev_;
  if (!(dt > 0)) {
    ++out_of_order_;
    behind_ = behind_ > 0 && t > behind_t_ ? behind_ + 1 : 1;
    behind_t_ = t;
    if (behind_ >= kRestartAfter) return restart(t, epoch);
    return std::nullopt;
  }
  behind_ = 0;
  if (dt < min_ * dt_) {
    ++too_soon_;
    return std::nullopt;
  }
  if (dt > max_ * dt_) {
    dt = max_ * dt_;
    ++clamped_;
  }
  prev_ = t;
  return dt;
}

}  // namespace motioncue::stages
