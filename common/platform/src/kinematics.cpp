#include "motioncue/platform/kinematics.hpp"

#include <Eigen/LU>
#include <cmath>

namespace motioncue::platform {

Lengths inverse_kinematics(const Geometry& g, const Pose& pose) {
  const Mat3 L = rotation_is(EulerTrig(pose.beta));
  Lengths out;
  for (std::size_t i = 0; i < kNumActuators; ++i)
    out[i] = (pose.S + L * g.platform[i] - g.base[i]).norm();
  return out;
}

ForwardResult ForwardKinematics::solve(const Lengths& lengths) {
  ForwardResult r;
  Pose q = guess_;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  for (int it = 0; it <= kMaxIterations; ++it) {
    const EulerTrig t(q.beta);
    Mat3 Rx, Ry, Rz, dRx, dRy, dRz;
    Rx << 1, 0, 0, 0, t.cphi, -t.sphi, 0, t.sphi, t.cphi;
    Ry << t.cth, 0, t.sth, 0, 1, 0, -t.sth, 0, t.cth;
    Rz << t.cpsi, -t.spsi, 0, t.spsi, t.cpsi, 0, 0, 0, 1;
    dRx << 0, 0, 0, 0, -t.sphi, -t.cphi, 0, t.cphi, -t.sphi;
    dRy << -t.sth, 0, t.cth, 0, 0, 0, -t.cth, 0, -t.sth;
    dRz << -t.spsi, -t.cpsi, 0, t.cpsi, -t.spsi, 0, 0, 0, 0;
    const Mat3 L = Rz * Ry * Rx;
    const Mat3 dL[3] = {Rz * Ry * dRx, Rz * dRy * Rx, dRz * Ry * Rx};
    Mat6 J;
    Vec6 res;
    double worst = 0;
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      const Vec3 leg = q.S + L * g_.platform[i] - g_.base[i];
      const double len = leg.norm();
      const Vec3 n = leg / len;
      const auto row = static_cast<Eigen::Index>(i);
      res[row] = len - lengths[i];
      worst = std::max(worst, std::abs(res[row]));
      J.block<1, 3>(row, 0) = n.transpose();
      for (int k = 0; k < 3; ++k) J(row, 3 + k) = n.dot(dL[k] * g_.platform[i]);
    }
    r.iterations = it;
    r.residual = worst;
    if (!std::isfinite(worst)) break;
    if (worst < kTolerance) {
      r.converged = true;
      break;
    }
    if (it == kMaxIterations) break;
    const Vec6 dq = J.partialPivLu().solve(-res);
    q.S += dq.head<3>();
    q.beta += dq.tail<3>();
  }
  if (r.converged) guess_ = q;
  r.pose = r.converged ? q : guess_;
  return r;
}

}  // namespace motioncue::platform
