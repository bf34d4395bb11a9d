#include "motioncue/stages/washout_stage.hpp"

namespace motioncue::stages {

WashoutStage::WashoutStage(const washout::WashoutParams& initial, const Vec3& pilot_head,
                           double nominal_dt)
    : filter_(initial, pilot_head), limiter_(initial), guard_(nominal_dt) {}

void WashoutStage::set_target(const washout::WashoutParams& validated) {
  limiter_.set_target(validated);
  filter_.set_params(limiter_.effective());  // the cost order switches at once
  moved_ = true;
}

WashoutStage::Step WashoutStage::step(double sample_time, std::uint64_t epoch,
                                      const washout::WashoutInput& in) {
  const auto dt = guard_.dt(sample_time, epoch);
  if (!dt) return Step::kNotAfter;  // never step backwards
  t_ = sample_time;
  if (limiter_.limiting()) {  // eq. (5) at the loop rate, then into the filter
    limiter_.step(*dt);
    filter_.set_params(limiter_.effective());
    moved_ = true;
  }
  // A non-finite aircraft sample is refused (the output holds), and flagged: the flight model
  // is broken, so the base is to settle. A state gone non-finite is reset to neutral: flagged.
  const bool taken = filter_.step(in, *dt);
  if (!taken || filter_.resets() != resets_) fault_until_ = t_ + kFaultHold;
  resets_ = filter_.resets();
  return taken ? Step::kStepped : Step::kRefused;
}

}  // namespace motioncue::stages
