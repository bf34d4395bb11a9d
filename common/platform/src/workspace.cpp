#include "motioncue/platform/workspace.hpp"

#include "motioncue/platform/kinematics.hpp"

namespace motioncue::platform {

namespace {

bool reachable(const Geometry& g, const Pose& p) {
  for (double l : inverse_kinematics(g, p))
    if (!(l >= g.min_length && l <= g.max_length)) return false;
  return true;
}

double reach(const Geometry& g, int axis, double sign) {
  double lo = 0, hi = axis < 3 ? 2.0 : 1.5;  // m, rad: beyond any base of this class
  while (hi - lo > 1e-7) {
    const double mid = (lo + hi) / 2;
    Pose p;
    (axis < 3 ? p.S[axis] : p.beta[axis - 3]) = sign * mid;
    (reachable(g, p) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

std::array<AxisReach, 6> workspace_reach(const Geometry& g) {
  std::array<AxisReach, 6> r;
  for (int a = 0; a < 6; ++a)
    r[static_cast<std::size_t>(a)] = {reach(g, a, 1.0), reach(g, a, -1.0)};
  return r;
}

}  // namespace motioncue::platform
