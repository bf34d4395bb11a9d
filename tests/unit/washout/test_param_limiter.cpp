#include <gtest/gtest.h>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/param_limiter.hpp"

namespace motioncue::washout {
namespace {

TEST(ParamRateLimiter, MovesEveryParameterAtItsDeclaredRateAndArrivesExactly) {
  const WashoutParams cw = config::load_param_set(test::washout_config("CW")).params;
  const WashoutParams aw = config::load_param_set(test::washout_config("AW6G")).params;
  ParamRateLimiter lim(cw);
  EXPECT_FALSE(lim.limiting());
  lim.set_target(aw);
  EXPECT_TRUE(lim.limiting());
  const auto& schema = ParamSchema::instance();
  const double dt = 0.002;
  auto prev = schema.flatten(lim.effective());
  int steps = 0;
  while (lim.step(dt) && steps < 100000) {
    const auto now = schema.flatten(lim.effective());
    for (std::size_t i = 0; i < now.size(); ++i) {
      const auto& s = schema.specs()[i];
      ASSERT_LE(std::abs(now[i] - prev[i]), s.rate_limit * s.to_si * dt * (1 + 1e-12))
          << s.name << " moved faster than its rate limit";
    }
    prev = now;
    ++steps;
  }
  EXPECT_EQ(lim.effective(), aw);
  EXPECT_FALSE(lim.limiting());
  // The slowest parameter (AW6G's W3 = 450 at 50/s) sets the duration: 9 s.
  EXPECT_NEAR(steps * dt, 9.0, 0.01);
}

TEST(ParamRateLimiter, ReportsWhichParametersAreStillLimited) {
  WashoutParams p = config::load_param_set(test::washout_config("CW")).params;
  ParamRateLimiter lim(p);
  p[Pair::kSwayRoll].P0[0] = 0.5;  // 0.5 at 0.1/s: 5 s
  lim.set_target(p);
  ASSERT_EQ(lim.limited().size(), 1u);
  EXPECT_EQ(ParamSchema::instance().specs()[lim.limited()[0]].name, "sway_roll.P10");
  int steps = 1;
  while (lim.step(0.002)) ++steps;
  EXPECT_GE(steps, 2500);  // never faster than 0.1/s
  EXPECT_LE(steps, 2501);  // and no slower, but for rounding of the last step
  EXPECT_EQ(lim.effective()[Pair::kSwayRoll].P0[0], 0.5);
}

}  // namespace
}  // namespace motioncue::washout
