#include "motioncue/platform/kinematics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace motioncue::platform {

Lengths inverse_kinematics(const Geometry& g, const Vec3& S, const RotationIS& L) {
  Lengths out;
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    const Vec3 a = L * g.platform[i];
    const Vec3& b = g.base[i];
    const double x = (S[0] + a[0]) - b[0], y = (S[1] + a[1]) - b[1], z = (S[2] + a[2]) - b[2];
    out[i] = (x * x + y * y) + z * z;  // |S + L A_i - B_i|^2, summed as Eigen's squaredNorm
  }
  // The square roots in a loop of their own, two to an SSE2 instruction (-fno-math-errno).
  for (double& l : out) l = std::sqrt(l);
  return out;
}

Lengths inverse_kinematics(const Geometry& g, const Pose& pose) {
  return inverse_kinematics(g, pose.S, RotationIS(EulerTrig(pose.beta)));
}

namespace {

// Solves A x = b in place (x in b) by Gaussian elimination with partial pivoting, for the 6x6
// Jacobian of the forward kinematics: fixed sizes, no allocation, no dynamic strides. A zero
// pivot (a singular pose) leaves non-finite values, which the caller's residual then shows.
void solve6(std::array<std::array<double, 6>, 6>& A, std::array<double, 6>& b) {
  for (std::size_t k = 0; k < 6; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < 6; ++i)
      if (std::abs(A[i][k]) > std::abs(A[p][k])) p = i;
    std::swap(A[k], A[p]);
    std::swap(b[k], b[p]);
    const double inv = 1.0 / A[k][k];
    for (std::size_t i = k + 1; i < 6; ++i) {
      const double f = A[i][k] * inv;
      for (std::size_t j = k + 1; j < 6; ++j) A[i][j] -= f * A[k][j];
      b[i] -= f * b[k];
    }
  }
  for (std::size_t k = 6; k-- > 0;) {
    double v = b[k];
    for (std::size_t j = k + 1; j < 6; ++j) v -= A[k][j] * b[j];
    b[k] = v / A[k][k];
  }
}

}  // namespace

void ForwardKinematics::reset(const Pose& p) {
  guess_ = p;
  previous_ = p;
  moving_ = false;
}

ForwardResult ForwardKinematics::solve(const Lengths& lengths) {
  ForwardResult r;
  // Start from the last solution moved on by its last change: at loop rate the pose is smooth,
  // so the start is within a second-order error and Newton needs one update, not two.
  Pose q = guess_;
  if (moving_) {
    q.S += guess_.S - previous_.S;
    q.beta += guess_.beta - previous_.beta;
  }
  for (int it = 0; it <= kMaxIterations; ++it) {
    const EulerTrig t(q.beta);
    const RotationIS L(t);
    std::array<Vec3, kNumActuators> arm, unit;  // L A_i, and the leg's unit vector
    std::array<double, 6> res;
    double worst = 0;
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      arm[i] = L * g_.platform[i];
      const Vec3 leg = q.S + arm[i] - g_.base[i];
      const double len = leg.norm();
      unit[i] = leg * (1.0 / len);
      res[i] = len - lengths[i];
      worst = std::max(worst, std::abs(res[i]));
    }
    r.iterations = it;
    r.residual = worst;
    if (!std::isfinite(worst)) break;
    if (worst < kTolerance) {  // converged: no Jacobian is built on this pass
      r.converged = true;
      break;
    }
    if (it == kMaxIterations) break;
    // Jacobian of the lengths: d l_i / dS = n_i; d l_i / d beta_k = n_i . (e_k x L A_i)
    // = e_k . (L A_i x n_i), e_k the axis of Euler angle k in inertial axes (L = Rz Ry Rx):
    // roll about Rz Ry x (L's first column), pitch about Rz y, yaw about z.
    const Vec3 e_roll(L.m00, L.m10, L.m20), e_pitch(-t.spsi, t.cpsi, 0);
    std::array<std::array<double, 6>, 6> J;
    std::array<double, 6> dq;
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      const Vec3 m = arm[i].cross(unit[i]);
      J[i] = {unit[i][0], unit[i][1], unit[i][2], m.dot(e_roll), m.dot(e_pitch), m[2]};
      dq[i] = -res[i];
    }
    solve6(J, dq);
    q.S += Vec3(dq[0], dq[1], dq[2]);
    q.beta += Vec3(dq[3], dq[4], dq[5]);
  }
  if (r.converged) {
    previous_ = guess_;
    guess_ = q;
    moving_ = true;
  }
  r.pose = r.converged ? q : guess_;
  return r;
}

}  // namespace motioncue::platform
