#include "motioncue/washout/param_limiter.hpp"

#include "motioncue/math/frames.hpp"

namespace motioncue::washout {

ParamRateLimiter::ParamRateLimiter(const WashoutParams& initial)
    : schema_(ParamSchema::instance()), target_(initial), effective_(initial) {
  target_flat_ = schema_.flatten(initial);
  effective_flat_ = target_flat_;
  for (const auto& s : schema_.specs()) rate_si_.push_back(s.from_file(s.rate_limit));
}

void ParamRateLimiter::set_target(const WashoutParams& target) {
  target_ = target;
  target_flat_ = schema_.flatten(target);
  effective_.cost_order = target.cost_order;
  refresh_limited();
}

bool ParamRateLimiter::step(double dt) {
  if (limited_.empty()) return false;
  for (std::size_t i : limited_)
    rate_limit_step(effective_flat_[i], target_flat_[i], rate_si_[i], dt);  // (5)
  schema_.unflatten(effective_flat_, effective_);
  refresh_limited();
  return !limited_.empty();
}

void ParamRateLimiter::refresh_limited() {
  limited_.clear();
  for (std::size_t i = 0; i < target_flat_.size(); ++i)
    if (effective_flat_[i] != target_flat_[i]) limited_.push_back(i);
}

}  // namespace motioncue::washout
