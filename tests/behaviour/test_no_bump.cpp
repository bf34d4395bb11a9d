// Through the parameter interface: a set switched at touchdown reaches the motion through the
// eq. (5) limiter, and the pose's acceleration does not jump where an instant switch would.
#include <gtest/gtest.h>

#include <cmath>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/offline/flight_scenarios.hpp"
#include "motioncue/washout/param_limiter.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

enum class Switch { kNone, kRateLimited, kInstant };

// Heave acceleration over a touch-and-go, the set switched to GROUND at touchdown.
std::vector<double> heave_acceleration(Switch how, std::size_t* touchdown_step) {
  const WashoutParams flight = config::load_param_set(test::washout_config("AW4G")).params;
  WashoutParams ground =
      config::load_param_set(std::string(MOTIONCUE_CONFIG_DIR) + "/washout/GROUND.yaml").params;
  const offline::FlightTrack tg = offline::make_touch_and_go(offline::TouchAndGoSpec{}, 500);
  WashoutFilter f(flight);
  ParamRateLimiter lim(flight);
  std::vector<double> acc;
  for (std::size_t k = 0; k < tg.track.samples.size(); ++k) {
    const auto& s = tg.track.samples[k];
    if (s.touchdown && *touchdown_step == 0) {
      *touchdown_step = k;
      if (how == Switch::kRateLimited) lim.set_target(ground);
      if (how == Switch::kInstant) f.set_params(ground);
    }
    if (how == Switch::kRateLimited && lim.limiting()) {
      lim.step(tg.track.dt);
      f.set_params(lim.effective());
    }
    f.step({s.f, s.w}, tg.track.dt);
    acc.push_back(f.output().S_ddot[2]);
  }
  return acc;
}

TEST(NoBump, ASetSwitchedAtTouchdownRampsInstead) {
  std::size_t k0 = 0, k1 = 0, k2 = 0;
  const auto none = heave_acceleration(Switch::kNone, &k0);
  const auto limited = heave_acceleration(Switch::kRateLimited, &k1);
  const auto instant = heave_acceleration(Switch::kInstant, &k2);
  ASSERT_GT(k0, 0u);
  ASSERT_EQ(k0, k1);
  // The switch's own contribution to the heave acceleration in the first 10 ms.
  double jump_limited = 0, jump_instant = 0;
  for (std::size_t k = k0; k < k0 + 5; ++k) {
    jump_limited = std::max(jump_limited, std::abs(limited[k] - none[k]));
    jump_instant = std::max(jump_instant, std::abs(instant[k] - none[k]));
  }
  EXPECT_GT(jump_instant, 0.05) << "the instant switch should be felt (m/s^2)";
  EXPECT_LT(jump_limited, 0.02 * jump_instant)
      << "limited " << jump_limited << ", instant " << jump_instant;
  // And the rate-limited switch does take effect: later the two motions differ.
  double later = 0;
  for (std::size_t k = k0 + 2000; k < k0 + 3000 && k < none.size(); ++k)
    later = std::max(later, std::abs(limited[k] - none[k]));
  EXPECT_GT(later, 1e-3);
}

}  // namespace
}  // namespace motioncue::washout
