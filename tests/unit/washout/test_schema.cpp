#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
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
  // tilt (3) on surge/pitch and sway/roll; K4 and Kzb on heave/yaw.
  EXPECT_EQ(schema.size(), 3u * 25u + 2u * 3u + 2u);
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

}  // namespace
}  // namespace motioncue::washout
