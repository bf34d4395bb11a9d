#include <gtest/gtest.h>

#include "motioncue/math/frames.hpp"

namespace motioncue {
namespace {

TEST(Frames, RotationIsOrthonormalAndSecondRowIsEquation1a) {
  const Vec3 beta(0.3, -0.2, 1.1);
  const EulerTrig t(beta);
  const Mat3 L = rotation_is(t);
  EXPECT_LT((L * L.transpose() - Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(L.determinant(), 1.0, 1e-14);
  const double phi = beta[0], th = beta[1], psi = beta[2];
  // (1a): a_c^y = f^x cos th sin psi + f^y (sin phi sin th sin psi + cos phi cos psi)
  //              + f^z (cos phi sin th sin psi - sin phi cos psi)
  EXPECT_NEAR(L(1, 0), std::cos(th) * std::sin(psi), 1e-15);
  EXPECT_NEAR(L(1, 1), std::sin(phi) * std::sin(th) * std::sin(psi) + std::cos(phi) * std::cos(psi),
              1e-15);
  EXPECT_NEAR(L(1, 2), std::cos(phi) * std::sin(th) * std::sin(psi) - std::sin(phi) * std::cos(psi),
              1e-15);
}

TEST(Frames, RotationIsYawPitchRollInThatOrder) {
  const Vec3 beta(0.1, 0.2, 0.3);
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(beta[2], Vec3::UnitZ()) * Eigen::AngleAxisd(beta[1], Vec3::UnitY()) *
       Eigen::AngleAxisd(beta[0], Vec3::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((rotation_is(EulerTrig(beta)) - expected).norm(), 1e-14);
}

TEST(Frames, EulerRateTransformsInvertEachOtherAndFirstRowIsEquation1b) {
  const Vec3 beta(-0.4, 0.35, 2.0);
  const EulerTrig t(beta);
  const Vec3 w(0.1, -0.25, 0.4);
  const Vec3 bd = euler_rates_from_body_rates(t, w);
  EXPECT_NEAR(bd[0],
              w[0] + (w[1] * std::sin(beta[0]) + w[2] * std::cos(beta[0])) * std::tan(beta[1]),
              1e-15);
  EXPECT_LT((body_rates_from_euler_rates(t, bd) - w).norm(), 1e-15);
}

TEST(RateLimiter, Equation5TracksWithinTheLimitAndCatchesUpAfter) {
  double out = 0;
  // Within the limit: output is the input, exactly.
  EXPECT_DOUBLE_EQ(rate_limit_step(out, 0.001, 1.0, 0.01), 0.1);
  EXPECT_EQ(out, 0.001);
  // A step of 1 at 1/s with dt = 0.01 takes 100 steps, never faster.
  out = 0;
  int steps = 0;
  while (out != 1.0 && steps < 1000) {
    const double before = out;
    rate_limit_step(out, 1.0, 1.0, 0.01);
    EXPECT_LE(out - before, 0.01 + 1e-15);
    ++steps;
  }
  EXPECT_EQ(out, 1.0);
  EXPECT_NEAR(steps, 100, 1);
}

}  // namespace
}  // namespace motioncue
