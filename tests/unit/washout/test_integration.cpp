// The "ABC" semi-implicit Euler of ALGORITHM.md step 5, checked on the first passes from rest,
// where the exact numbers can be written down by hand.
#include <gtest/gtest.h>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

TEST(AbcIntegration, PositionUsesTheRateUpdatedInTheSamePass) {
  const WashoutParams p = config::load_param_set(test::washout_config("CW")).params;
  const ChannelParams& z = p[Pair::kHeaveYaw];
  WashoutFilter f(p);
  const double dt = 0.01, df = -1.0;  // upward specific-force step
  WashoutInput u;
  u.f_AA[2] += df;
  u.w_AA[2] = 0.1;
  ASSERT_TRUE(f.step(u, dt));
  const double ac = z.K_t * df;  // a_c^z at level attitude
  const double h = ac;           // xi = 0 before the first pass
  // Acceleration from current states, then rate, then position with the new rate:
  EXPECT_DOUBLE_EQ(f.output().S_ddot[2], z.P0[0] * h);
  EXPECT_DOUBLE_EQ(f.output().S_dot[2], dt * z.P0[0] * h);
  EXPECT_DOUBLE_EQ(f.output().S[2], dt * dt * z.P0[0] * h);  // explicit Euler would give 0
  const double bcd = z.K_r * 0.1;
  EXPECT_DOUBLE_EQ(f.channel(Pair::kHeaveYaw).bH, dt * z.P0[3] * bcd);
  EXPECT_DOUBLE_EQ(f.channel(Pair::kHeaveYaw).chi, dt * dt * z.P0[3] * bcd);
  EXPECT_DOUBLE_EQ(f.channel(Pair::kHeaveYaw).xi, dt * h);

  // Second pass: the heave pre-filter's h uses xi of the first pass.
  ASSERT_TRUE(f.step(u, dt));
  const double h2 = ac - z.Kzb * dt * h;
  const double sdd2 =
      z.P0[0] * h2 - z.P0[1] * (dt * dt * z.P0[0] * h) - z.P0[2] * (dt * z.P0[0] * h);
  EXPECT_DOUBLE_EQ(f.output().S_ddot[2], sdd2);
  EXPECT_DOUBLE_EQ(f.output().S_dot[2], dt * z.P0[0] * h + dt * sdd2);
}

}  // namespace
}  // namespace motioncue::washout
