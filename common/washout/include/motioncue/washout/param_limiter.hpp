// Supervisory rate limiting of a whole parameter set, eq. (5): every parameter moves from its
// effective value toward its target at no more than the rate its schema declares. The cost
// order, a choice rather than a value, switches at once: it shapes only dP/dt, never P itself.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "motioncue/washout/param_schema.hpp"
#include "motioncue/washout/params.hpp"

namespace motioncue::washout {

class ParamRateLimiter {
 public:
  explicit ParamRateLimiter(const WashoutParams& initial);

  void set_target(const WashoutParams& target);
  const WashoutParams& target() const { return target_; }
  const WashoutParams& effective() const { return effective_; }

  // One loop step; returns true while any parameter still differs from its target.
  bool step(double dt);
  bool limiting() const { return !limited_.empty(); }
  // Schema indices of the parameters still being rate limited after the last step.
  const std::vector<std::size_t>& limited() const { return limited_; }

 private:
  void refresh_limited();

  const ParamSchema& schema_;
  WashoutParams target_, effective_;
  std::vector<double> target_flat_, effective_flat_, rate_si_;
  std::vector<std::size_t> limited_;
};

}  // namespace motioncue::washout
