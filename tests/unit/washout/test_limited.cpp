// The washout says which of its own limiters acted in a pass (WashoutOutput::limited): the
// limit of the scaled specific-force increment, of the scaled angular rate, and the tilt-rate
// limit of (2d). What the intensity sweep counts as "a limit acts".
#include <gtest/gtest.h>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/offline/track.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

constexpr double kDt = 0.002;

// The bits seen over 10 s of a surge step of `f` m/s^2 and a roll rate of `p` rad/s.
std::uint8_t bits_for(double f, double p) {
  const WashoutParams params = config::load_param_set(test::washout_config("AW4G")).params;
  WashoutFilter filter(params);
  std::uint8_t seen = 0;
  for (int k = 0; k < 5000; ++k) {
    WashoutInput in;
    in.f_AA[0] = f;
    in.w_AA[0] = k < 250 ? p : 0;
    EXPECT_TRUE(filter.step(in, kDt));
    seen |= filter.output().limited;
  }
  return seen;
}

TEST(WashoutLimited, EachLimiterSaysWhenItActs) {
  const WashoutParams params = config::load_param_set(test::washout_config("AW4G")).params;
  const ChannelParams& x = params[Pair::kSurgePitch];
  const ChannelParams& y = params[Pair::kSwayRoll];
  // Below every limit, nothing; the smallest step past LIM_f, the force bit; a roll rate past
  // LIM_w, the rate bit.
  EXPECT_EQ(bits_for(0.01, 0) & (kLimitedForce | kLimitedRate), 0);
  EXPECT_NE(bits_for(1.01 * x.f_limit / x.K_t, 0) & kLimitedForce, 0);
  EXPECT_EQ(bits_for(0.99 * x.f_limit / x.K_t, 0) & kLimitedForce, 0);
  EXPECT_NE(bits_for(0, 1.01 * y.w_limit / y.K_r) & kLimitedRate, 0);
  EXPECT_EQ(bits_for(0, 0.99 * y.w_limit / y.K_r) & kLimitedRate, 0);
  // A small sustained surge tilts slower than LIM; a large one rides it.
  EXPECT_EQ(bits_for(0.05, 0) & kLimitedTilt, 0);
  EXPECT_NE(bits_for(2.0, 0) & kLimitedTilt, 0);
}

TEST(Intensity, ScalesTheDepartureFromRestOnly) {
  offline::Track t;
  t.dt = 0.01;
  offline::AircraftSample s;
  s.f = Vec3(1, -2, -kGravity + 3);
  s.w = Vec3(0.1, 0, -0.2);
  s.on_ground = true;
  t.samples.push_back(s);
  const offline::Track u = offline::with_intensity(t, 2.5);
  EXPECT_EQ(u.samples[0].f, Vec3(2.5, -5, -kGravity + 7.5));
  EXPECT_EQ(u.samples[0].w, Vec3(0.25, 0, -0.5));
  EXPECT_TRUE(u.samples[0].on_ground);
  EXPECT_EQ(offline::with_intensity(t, 0).samples[0].f, Vec3(0, 0, -kGravity));
}

}  // namespace
}  // namespace motioncue::washout
