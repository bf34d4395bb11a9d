#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/math/frames.hpp"
#include "motioncue/washout/param_schema.hpp"

namespace motioncue::washout {
namespace {

TEST(Schema, DeclaresEveryFieldOnceWithBoundsAndRates) {
  const auto& schema = ParamSchema::instance();
  std::set<std::string> names;
  for (const auto& s : schema.specs()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name << " declared twice";
    EXPECT_LT(s.min, s.max) << s.name;
    EXPECT_GT(s.rate_limit, 0) << s.name;
    EXPECT_FALSE(s.unit.empty()) << s.name;
    EXPECT_EQ(schema.find(s.name), &s);
  }
  // Per pair: 2 scales, 2 limits, 4 references, 4 slopes, 10 weights, K3, band (2);
  // tilt (K1, K2, rate limit, acceleration limit) on surge/pitch and sway/roll; K4 and Kzb on
  // heave/yaw.
  EXPECT_EQ(schema.size(), 3u * 25u + 2u * 4u + 2u);
  EXPECT_NE(schema.find("sway_roll.tilt_rate_limit_dps"), nullptr);
  EXPECT_EQ(schema.find("heave_yaw.tilt_rate_limit_dps"), nullptr);
  EXPECT_NE(schema.find("heave_yaw.Kzb"), nullptr);
}

TEST(Schema, FlattenAndUnflattenAreInverse) {
  const WashoutParams p = config::load_param_set(test::washout_config("AW2GF")).params;
  WashoutParams q;
  q.cost_order = p.cost_order;
  ParamSchema::instance().unflatten(ParamSchema::instance().flatten(p), q);
  EXPECT_EQ(p, q);
}

TEST(Validate, RejectsOutOfRangeNonFiniteAndUnstableSets) {
  const WashoutParams good = config::load_param_set(test::washout_config("AW4G")).params;
  EXPECT_TRUE(validate(good, 0.002).empty());

  WashoutParams p = good;
  p[Pair::kSwayRoll].G[0] = -1;
  auto issues = validate(p, 0.002);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].name, "sway_roll.G1");

  p = good;
  p[Pair::kHeaveYaw].W[3] = std::nan("");
  issues = validate(p, 0.002);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].name, "heave_yaw.W3");
  EXPECT_NE(issues[0].message.find("finite"), std::string::npos);

  // In bounds one by one, but P3 may adapt up to 100 x 30 = 3000 1/s: unstable at 500 Hz.
  p = good;
  p[Pair::kSurgePitch].P0[2] = 30;
  p[Pair::kSurgePitch].band_hi = 100;
  p[Pair::kSurgePitch].G[2] = 1;
  issues = validate(p, 0.002);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].name, "surge_pitch.P20");
  EXPECT_NE(issues[0].message.find("unstable"), std::string::npos);
  // The same set is stable at a fine enough step.
  EXPECT_TRUE(validate(p, 1e-4).empty());
}

// In bounds one by one, but together able to tilt the simulator past 90 deg (T_S divides by
// cos pitch), or to freeze the tilt: refused, naming the parameters.
TEST(Validate, RefusesSetsThatCanTiltPastTheCeilingOrFreezeTheTilt) {
  const WashoutParams good = config::load_param_set(test::washout_config("AW4G")).params;
  WashoutParams p = good;
  p[Pair::kSurgePitch].f_limit = 20;  // 20 m/s^2 through tilt coordination: 117 deg
  p[Pair::kSurgePitch].K_t = 2;
  auto issues = validate(p, 0.002);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].name, "surge_pitch.f_limit_mps2");
  EXPECT_NE(issues[0].message.find("116.9 deg"), std::string::npos) << issues[0].message;
  EXPECT_NE(issues[0].message.find("K1, K2"), std::string::npos) << issues[0].message;
  EXPECT_NE(issues[0].message.find("ceiling of 35 deg"), std::string::npos) << issues[0].message;

  // The shipped 5 m/s^2 (29 deg), but through an underdamped low-pass that overshoots.
  p = good;
  p[Pair::kSwayRoll].K2 = 2;  // zeta 0.2: an input at its limit can ring up to 3.2 times
  issues = validate(p, 0.002);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].name, "sway_roll.f_limit_mps2");

  // The high-pass held by a sustained rate at its limit, on top of the tilt.
  p = good;
  p[Pair::kSwayRoll].P0[3] = 2;
  p[Pair::kSwayRoll].w_limit = 60 * kDegToRad;  // 2 x 60 / 1 = 120 deg held
  issues = validate(p, 0.002);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].name, "sway_roll.P40");
  EXPECT_NE(issues[0].message.find("w_limit_dps"), std::string::npos) << issues[0].message;

  p = good;
  p[Pair::kSurgePitch].tilt_rate_limit = 0;  // the tilt would freeze wherever it stands
  issues = validate(p, 0.002);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].name, "surge_pitch.tilt_rate_limit_dps");
}

// Every shipped set keeps within both ceilings.
TEST(Validate, EveryShippedSetIsWithinTheCeilings) {
  for (const char* name : {"CW", "AW2G", "AW2F", "AW2GF", "AW4G", "AW4F", "AW4GF", "AW6G", "AW6F",
                           "AW6GF", "AWPLG", "AWPLF", "AWPLGF", "GROUND", "TURBULENCE"}) {
    const WashoutParams p = config::load_param_set(test::washout_config(name)).params;
    EXPECT_TRUE(validate(p, 0.002).empty()) << name;
  }
}

}  // namespace
}  // namespace motioncue::washout
