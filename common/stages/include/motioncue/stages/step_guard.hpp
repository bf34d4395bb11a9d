// The step of a stage that runs on each sample, from the samples' own times (no clock).
#pragma once

#include <cstdint>
#include <optional>

#include "motioncue/math/stream_order.hpp"

namespace motioncue::stages {

// The step of a service that runs on each sample: dt from the samples' own times, guarded.
// The first sample steps the nominal dt; a sample not after the previous one is skipped
// (nullopt: never step backwards), and so is one with a non-finite time; one less than
// min_periods after it is skipped too (a step of 1e-9 s would make the derivatives the filter
// forms, such as the angular acceleration at the pilot's head, absurd); a gap (pause, lost
// samples) steps at most max_periods.
// It follows a stream that starts again, by the one rule every stage keeps (StreamOrder): at
// once when the epoch changes (a restarted writer), and after kRestartAfter samples in a row
// that are not after the last one taken but are in order among themselves. Either steps the
// nominal dt, and counts a restart.
class StepGuard {
 public:
  static constexpr int kRestartAfter = StreamOrder::kRestartAfter;
  explicit StepGuard(double nominal_dt, double max_periods = 5, double min_periods = 0.25)
      : dt_(nominal_dt), max_(max_periods), min_(min_periods) {}
  std::optional<double> dt(double sample_time, std::uint64_t epoch = 0);
  bool started() const { return order_.started(); }
  unsigned long long clamped() const { return clamped_; }
  unsigned long long out_of_order() const { return out_of_order_; }
  unsigned long long too_soon() const { return too_soon_; }
  unsigned long long non_finite() const { return non_finite_; }
  unsigned long long restarts() const { return restarts_; }

 private:
  double dt_, max_, min_;
  StreamOrder order_;
  unsigned long long clamped_ = 0, out_of_order_ = 0, too_soon_ = 0, non_finite_ = 0, restarts_ = 0;
};

}  // namespace motioncue::stages
