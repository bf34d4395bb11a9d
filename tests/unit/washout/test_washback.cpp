// What washes out and what stays (ALGORITHM.md): every channel returns to neutral after a step.
#include <gtest/gtest.h>

#include <cmath>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

constexpr double kDt = 1.0 / 500;

class Washback : public ::testing::TestWithParam<std::string> {
 protected:
  WashoutParams p = config::load_param_set(test::washout_config(GetParam())).params;

  WashoutFilter settle(const std::function<WashoutInput(double)>& in, double seconds) {
    WashoutFilter f(p);
    for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) {
      EXPECT_TRUE(f.step(in(k * kDt), kDt));
    }
    return f;
  }
};

TEST_P(Washback, SustainedSurgeAndSwayForceTiltsAndWashesPositionOut) {
  for (int a : {0, 1}) {
    const WashoutFilter f = settle(
        [a](double t) {
          WashoutInput u;
          if (t > 0.5) u.f_AA[a] = 1.0;
          return u;
        },
        90.0);
    const double K = p.ch[static_cast<std::size_t>(a)].K_t;
    // Tilt settles at K df / g: pitch up for +x, roll left for +y.
    const double tilt = a == 0 ? f.output().beta[1] : -f.output().beta[0];
    EXPECT_NEAR(tilt, K * 1.0 / kGravity, 1e-6) << "axis " << a;
    if (GetParam() == "CW") {
      EXPECT_NEAR(tilt / kDegToRad, 2.92, 0.005);
    }
    // Linear tilt coordination (2b) cancels a_c only to first order in the tilt: the residual
    // a = f_1 cos(tilt) - g sin(tilt) stands, and the second-order high-pass (2a) holds the
    // static position P1 a / P2 (27 um for CW at 1 m/s^2). Everything else washes out.
    const double P1 = f.output().P[static_cast<std::size_t>(a)][0];
    const double P2 = f.output().P[static_cast<std::size_t>(a)][1];
    const double residual = K * std::cos(tilt) - kGravity * std::sin(tilt);
    EXPECT_NEAR(f.output().S[a], P1 * residual / P2, 1e-9) << "axis " << a;
    EXPECT_LT(std::abs(f.output().S[a]), 5e-4);
    EXPECT_LT(std::abs(f.output().S[2]), 1e-9);  // the heave channel's share washes out fully
    EXPECT_LT(f.output().S_dot.norm(), 1e-9);
  }
}

TEST_P(Washback, SustainedHeaveForceWashesOut) {
  const WashoutFilter f = settle(
      [](double t) {
        WashoutInput u;
        if (t > 0.5) u.f_AA[2] -= 1.0;
        return u;
      },
      60.0);
  EXPECT_LT(std::abs(f.output().S[2]), 1e-5);
  EXPECT_LT(std::abs(f.output().S_dot[2]), 1e-5);
}

TEST_P(Washback, RollAndPitchRatePulsesReturnToNeutral) {
  for (int r : {0, 1}) {
    const WashoutFilter f = settle(
        [r](double t) {
          WashoutInput u;
          if (t > 1 && t < 2) u.w_AA[r] = 0.1;  // a step of 0.1 rad in angle
          return u;
        },
        40.0);
    EXPECT_LT(std::abs(f.output().beta[r]), 1e-6) << "axis " << r;
  }
}

TEST_P(Washback, SustainedRollRateLeavesTheFirstOrderOffset) {
  const WashoutFilter f = settle(
      [](double t) {
        WashoutInput u;
        if (t > 1) u.w_AA[0] = 0.02;
        return u;
      },
      40.0);
  const ChannelParams& c = p[Pair::kSwayRoll];
  const double K = c.K_r;
  // beta_H = P4 rate / K3 (P4 may have adapted below its reference in adaptive sets).
  const double P4 = f.output().P[1][3];
  EXPECT_NEAR(f.channel(Pair::kSwayRoll).bH, P4 * K * 0.02 / c.K3, 1e-4);
}

TEST_P(Washback, SustainedYawRateReturnsToNeutral) {
  const WashoutFilter f = settle(
      [](double t) {
        WashoutInput u;
        if (t > 1) u.w_AA[2] = 5 * kDegToRad;
        return u;
      },
      60.0);
  EXPECT_LT(std::abs(f.output().beta[2]), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Sets, Washback, ::testing::Values("CW", "AW2G", "AW4G", "AW6G", "AWPLG"));

}  // namespace
}  // namespace motioncue::washout
