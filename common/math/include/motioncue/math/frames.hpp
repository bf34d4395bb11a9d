// Frames and Euler-angle kinematics shared by the washout and the platform.
// Axes: x forward, y right, z down. Euler angles beta = [phi, theta, psi], 3-2-1 sequence.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace motioncue {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kGravity = 9.80665;  // m/s^2
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

// Sines and cosines of an attitude, computed once per pass and shared by L_IS, T_S and T_S^-1.
struct EulerTrig {
  double sphi, cphi, sth, cth, spsi, cpsi;
  explicit EulerTrig(const Vec3& beta)
      : sphi(std::sin(beta[0])),
        cphi(std::cos(beta[0])),
        sth(std::sin(beta[1])),
        cth(std::cos(beta[1])),
        spsi(std::sin(beta[2])),
        cpsi(std::cos(beta[2])) {}
};

// L_IS = Rz(psi) Ry(theta) Rx(phi): simulator (or body) components to inertial components.
// Its second row is the paper's eq. (1a). Its nine elements, with the products written out:
// no 3x3 matrix is built and no Eigen product loop is called in the hot paths.
struct RotationIS {
  double m00, m01, m02, m10, m11, m12, m20, m21, m22;
  explicit RotationIS(const EulerTrig& t)
      : m00(t.cth * t.cpsi),
        m01(t.sphi * t.sth * t.cpsi - t.cphi * t.spsi),
        m02(t.cphi * t.sth * t.cpsi + t.sphi * t.spsi),
        m10(t.cth * t.spsi),
        m11(t.sphi * t.sth * t.spsi + t.cphi * t.cpsi),
        m12(t.cphi * t.sth * t.spsi - t.sphi * t.cpsi),
        m20(-t.sth),
        m21(t.sphi * t.cth),
        m22(t.cphi * t.cth) {}
  // L_IS v and L_IS^T v, summed as Eigen 3.4 sums rotation_is(t) * v with SSE2 (so results
  // stay bit for bit): rows 0 and 1 of the product as one packet, (a0 + a1) + a2; row 2 by a
  // scalar reduction, a0 + (a1 + a2); the transposed product (a0 + a1) + a2 in every row.
  Vec3 operator*(const Vec3& v) const {
    return {m00 * v[0] + m01 * v[1] + m02 * v[2], m10 * v[0] + m11 * v[1] + m12 * v[2],
            m20 * v[0] + (m21 * v[1] + m22 * v[2])};
  }
  Vec3 transpose_times(const Vec3& v) const {
    return {m00 * v[0] + m10 * v[1] + m20 * v[2], m01 * v[0] + m11 * v[1] + m21 * v[2],
            m02 * v[0] + m12 * v[1] + m22 * v[2]};
  }
};

// L_IS as a matrix, for the code that is not a hot path.
inline Mat3 rotation_is(const EulerTrig& t) {
  const RotationIS r(t);
  Mat3 m;
  m << r.m00, r.m01, r.m02, r.m10, r.m11, r.m12, r.m20, r.m21, r.m22;
  return m;
}

// T_S: body rates to Euler-angle rates; its first row is eq. (1b).
inline Vec3 euler_rates_from_body_rates(const EulerTrig& t, const Vec3& w) {
  const double tth = t.sth / t.cth;
  return {w[0] + (w[1] * t.sphi + w[2] * t.cphi) * tth,  // (1b)
          w[1] * t.cphi - w[2] * t.sphi,                 //
          (w[1] * t.sphi + w[2] * t.cphi) / t.cth};
}

// T_S^-1: Euler-angle rates to body rates.
inline Vec3 body_rates_from_euler_rates(const EulerTrig& t, const Vec3& bd) {
  return {bd[0] - bd[2] * t.sth,                    //
          bd[1] * t.cphi + bd[2] * t.sphi * t.cth,  //
          -bd[1] * t.sphi + bd[2] * t.cphi * t.cth};
}

inline double clamp_abs(double v, double limit) {
  return v > limit ? limit : (v < -limit ? -limit : v);
}

// Eq. (5): X_out(i) = X_out(i-1) + dt * LIM((X_in(i) - X_out(i-1)) / dt). Returns the limited
// rate; `out` is advanced in place. The output equals the input while the limit is not reached.
inline double rate_limit_step(double& out, double in, double max_rate, double dt) {
  const double rate = clamp_abs((in - out) / dt, max_rate);  // (5a), (5b)
  const double next = out + dt * rate;                       // (5c)
  // Land exactly on the input when within reach, so "still limiting" ends bit for bit.
  out = (std::abs(in - out) <= max_rate * dt) ? in : next;
  return rate;
}

}  // namespace motioncue
