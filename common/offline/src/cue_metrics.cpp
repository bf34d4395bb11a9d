#include "motioncue/offline/cue_metrics.hpp"

#include <cmath>

namespace motioncue::offline {

void CueMetrics::add(const Vec3& f_aircraft, const Vec3& w_aircraft, const Vec3& f_sim,
                     const Vec3& w_sim, double dt) {
  const Vec3 rest(0, 0, -kGravity);
  const Vec3 fa = f_aircraft - rest, fs = f_sim - rest;
  for (int i = 0; i < 6; ++i) {
    const double a = i < 3 ? fa[i] : w_aircraft[i - 3], s = i < 3 ? fs[i] : w_sim[i - 3];
    Axis& x = axes_[static_cast<std::size_t>(i)];
    x.n += 1;
    x.sa += a;
    x.ss += s;
    x.saa += a * a;
    x.sss += s * s;
    x.sas += a * s;
  }
  for (int i = 0; i < 2; ++i)
    if ((fa[i] > kWrongSign && fs[i] < -kWrongSign) || (fa[i] < -kWrongSign && fs[i] > kWrongSign))
      wrong_sign_s_ += dt;
  for (int i = 0; i < 2; ++i)
    if (std::abs(w_sim[i]) / kDegToRad > kTiltFeltDps &&
        std::abs(w_aircraft[i]) / kDegToRad < kStillDps)
      tilt_felt_s_ += dt;
}

double CueMetrics::aircraft_rms(int axis) const {
  const Axis& x = axes_[static_cast<std::size_t>(axis)];
  return x.n > 0 ? std::sqrt(x.saa / x.n) : 0;
}

double CueMetrics::strength(int axis) const {
  const Axis& x = axes_[static_cast<std::size_t>(axis)];
  if (!(x.saa > 0)) return 0;
  return std::sqrt(x.sss / x.saa);
}

double CueMetrics::correlation(int axis) const {
  const Axis& x = axes_[static_cast<std::size_t>(axis)];
  if (x.n < 2) return 0;
  const double va = x.saa - x.sa * x.sa / x.n, vs = x.sss - x.ss * x.ss / x.n;
  if (!(va > 0) || !(vs > 0)) return 0;
  return (x.sas - x.sa * x.ss / x.n) / std::sqrt(va * vs);
}

}  // namespace motioncue::offline
