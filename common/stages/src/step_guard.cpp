#include "motioncue/stages/step_guard.hpp"

#include <cmath>

namespace motioncue::stages {

std::optional<double> StepGuard::dt(double t, std::uint64_t epoch) {
  if (!std::isfinite(t)) {
    ++non_finite_;
    return std::nullopt;
  }
  switch (order_.classify(t, epoch)) {
    case StreamOrder::Verdict::kRestart:  // the nominal step, and a restart counted
      if (order_.started()) ++restarts_;
      order_.take(t, epoch);
      return dt_;
    case StreamOrder::Verdict::kStale:
      ++out_of_order_;
      return std::nullopt;
    case StreamOrder::Verdict::kNext:
      break;
  }
  double dt = t - order_.last();
  if (dt < min_ * dt_) {
    ++too_soon_;
    return std::nullopt;
  }
  if (dt > max_ * dt_) {
    dt = max_ * dt_;
    ++clamped_;
  }
  order_.take(t, epoch);
  return dt;
}

}  // namespace motioncue::stages
