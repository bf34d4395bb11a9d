#include "motioncue/platform/head_cues.hpp"

#include <cmath>

namespace motioncue::platform {

HeadCues head_cues(const Pose& p0, const Pose& p1, const Pose& p2, double h0, double h1,
                   const Vec3& head) {
  const auto at_head = [&](const Pose& p) {
    return Vec3(p.S + rotation_is(EulerTrig(p.beta)) * head);
  };
  const double span = h0 + h1;
  const EulerTrig tr(p1.beta);
  HeadCues c;
  const Vec3 beta_dot = (p2.beta - p0.beta) / span;
  c.w = body_rates_from_euler_rates(tr, beta_dot);  // the Euler-rate relation
  const Vec3 x0 = at_head(p0), x1 = at_head(p1), x2 = at_head(p2);
  const Vec3 a = 2 * ((x2 - x1) / h1 - (x1 - x0) / h0) / span;
  c.f = rotation_is(tr).transpose() * (a - Vec3(0, 0, kGravity));  // f = L_IS^T (a - g)
  return c;
}

bool HeadCueEstimator::push(double t, const Pose& p) {
  if (!std::isfinite(t) || (n_ > 0 && !(t > t_[static_cast<std::size_t>(n_ - 1)]))) return false;
  if (n_ == 3) {
    p_[0] = p_[1], p_[1] = p_[2];
    t_[0] = t_[1], t_[1] = t_[2];
    n_ = 2;
  }
  p_[static_cast<std::size_t>(n_)] = p;
  t_[static_cast<std::size_t>(n_)] = t;
  if (++n_ < 3) return false;
  latest_ = head_cues(p_[0], p_[1], p_[2], t_[1] - t_[0], t_[2] - t_[1], head_);
  if (!latest_.w.allFinite() || !latest_.f.allFinite()) {  // a pose that was not one
    reset();
    return false;
  }
  sum_.w += latest_.w;
  sum_.f += latest_.f;
  ++summed_;
  return true;
}

bool HeadCueEstimator::take(HeadCues* mean, std::uint32_t* count) {
  if (count) *count = summed_;
  if (summed_ == 0) {
    *mean = latest_;
    return false;
  }
  mean->w = sum_.w / summed_;
  mean->f = sum_.f / summed_;
  sum_ = HeadCues{};
  summed_ = 0;
  return true;
}

void HeadCueEstimator::reset() {
  n_ = 0;
  latest_ = HeadCues{};
  sum_ = HeadCues{};
  summed_ = 0;
}

}  // namespace motioncue::platform
