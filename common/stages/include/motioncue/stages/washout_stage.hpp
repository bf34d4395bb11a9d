// The washout stage, as the deployed chain runs it on each aircraft sample, and the offline
// runner too: the step from the samples' times (StepGuard), the eq. (5) rate limiter toward the
// validated target set, the hybrid washout filter, and the fault hold. Plain C++: no DDS, no
// clock; time comes with the samples.
#pragma once

#include <cstdint>

#include "motioncue/stages/step_guard.hpp"
#include "motioncue/washout/param_limiter.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::stages {

class WashoutStage {
 public:
  // A refused (non-finite) sample or a filter reset flags the poses as faulted for this long (s
  // of sample time): longer than any gap a best-effort stream may leave, so that the platform
  // sees it and settles.
  static constexpr double kFaultHold = 0.1;

  enum class Step {
    kStepped,   // the filter stepped: a new output
    kRefused,   // a non-finite sample: the output holds, and the fault is flagged
    kNotAfter,  // not after the previous sample (StepGuard): nothing stepped, no output
  };

  WashoutStage(const washout::WashoutParams& initial, const Vec3& pilot_head, double nominal_dt);

  // A whole set, validated: the effective set ramps toward it at the loop rate (eq. (5)); the
  // cost order switches at once.
  void set_target(const washout::WashoutParams& validated);
  Step step(double sample_time, std::uint64_t epoch, const washout::WashoutInput& in);

  const washout::WashoutOutput& output() const { return filter_.output(); }
  bool fault() const { return t_ < fault_until_; }
  double time() const { return t_; }
  const washout::WashoutParams& effective() const { return limiter_.effective(); }
  bool limiting() const { return limiter_.limiting(); }
  // Whether the effective set moved since this was last asked (and clears it).
  bool take_moved() {
    const bool m = moved_;
    moved_ = false;
    return m;
  }
  unsigned long long resets() const { return filter_.resets(); }
  unsigned long long rejected_steps() const { return filter_.rejected_steps(); }
  const StepGuard& guard() const { return guard_; }

 private:
  washout::WashoutFilter filter_;
  washout::ParamRateLimiter limiter_;
  StepGuard guard_;
  double t_ = 0, fault_until_ = -1;
  unsigned long long resets_ = 0;
  bool moved_ = false;
};

}  // namespace motioncue::stages
