#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "config_files.hpp"
#include "motioncue/config/config_error.hpp"
#include "motioncue/config/supervisor_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/supervisor/supervisor.hpp"

namespace motioncue::supervisor {
namespace {

NamedSet load(const std::string& name) {
  auto f = config::load_param_set(test::washout_config(name));
  return {f.configuration, f.params};
}

TEST(Supervisor, AValidChangeIsAppliedInSIAndRaisesTheRevision) {
  Supervisor s(load("AW4G"), 0.002);
  EXPECT_EQ(s.revision(), 1u);
  Result r = s.set_one("sway_roll.G1", 40);
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(s.target().params[washout::Pair::kSwayRoll].G[0], 40);
  EXPECT_EQ(s.revision(), 2u);
  r = s.set_one("surge_pitch.tilt_rate_limit_dps", 2.5 * M_PI / 180);  // SI in: rad/s
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(s.target().params[washout::Pair::kSurgePitch].tilt_rate_limit, 2.5 * M_PI / 180);
  EXPECT_EQ(s.history().back().what, "surge_pitch.tilt_rate_limit_dps 3 -> 2.5 (deg/s)");
}

TEST(Supervisor, InvalidRequestsAreRefusedWithReasonsAndChangeNothing) {
  Supervisor s(load("AW4G"), 0.002);
  const auto before = s.target().params;
  struct Case {
    std::string name;
    double value;
    std::string reason;
  };
  const std::vector<Case> cases{
      {"sway_roll.G9", 1, "unknown parameter 'sway_roll.G9'"},
      {"sway_roll.P10", 5, "sway_roll.P10: 5 - is outside [0, 2]"},
      {"heave_yaw.W3", std::nan(""), "heave_yaw.W3: is not a finite number"},
      {"heave_yaw.K3", INFINITY, "heave_yaw.K3: is not a finite number"},
  };
  for (const auto& c : cases) {
    const Result r = s.set_one(c.name, c.value);
    EXPECT_FALSE(r.accepted) << c.name;
    EXPECT_EQ(r.reason, c.reason);
  }
  // Each value in bounds, but together an unstable filter at 500 Hz: refused as a set.
  NamedSet bad = load("AW4G");
  bad.params[washout::Pair::kSurgePitch].P0[2] = 60;
  bad.params[washout::Pair::kSurgePitch].band_hi = 50;
  bad.params[washout::Pair::kSurgePitch].G[2] = 1;
  const Result r = s.set_all(bad);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("surge_pitch.P20: translational high-pass (P2, P3) unstable"),
            std::string::npos)
      << r.reason;
  EXPECT_EQ(s.target().params, before);
  EXPECT_EQ(s.revision(), 1u);
}

TEST(Supervisor, TheScheduleSwitchesSetsOnFlightPhaseFlags) {
  const Schedule sched =
      config::load_schedule(std::string(MOTIONCUE_CONFIG_DIR) + "/schedules/default.yaml");
  Supervisor s(load("CW"), 0.002, sched);
  EXPECT_EQ(s.target().name, "AW4G");  // in flight by default
  EXPECT_EQ(s.phase(), "default");
  EXPECT_FALSE(s.on_phase({false, false, 0.5}));  // light turbulence: still in flight
  EXPECT_TRUE(s.on_phase({false, false, 2.0}));
  EXPECT_EQ(s.target().name, "TURBULENCE");
  EXPECT_TRUE(s.on_phase({true, true, 0}));
  EXPECT_EQ(s.target().name, "GROUND");
  EXPECT_EQ(s.phase(), "touchdown");
  // A manual change on the ground set stays while the phase keeps the same set...
  EXPECT_TRUE(s.set_one("heave_yaw.K_A_t", 0.9).accepted);
  EXPECT_FALSE(s.on_phase({true, false, 0}));
  EXPECT_EQ(s.phase(), "on-ground");
  EXPECT_EQ(s.target().params[washout::Pair::kHeaveYaw].K_t, 0.9);
  // ... and a new phase brings the scheduled set back.
  EXPECT_TRUE(s.on_phase({false, false, 0}));
  EXPECT_EQ(s.target().name, "AW4G");
}

TEST(SupervisorYaml, SchedulesAndPilotsAreCheckedOnLoad) {
  const auto p = config::load_pilot(std::string(MOTIONCUE_CONFIG_DIR) + "/pilots/default.yaml");
  EXPECT_EQ(p.pilot, "default");
  EXPECT_NE(p.schedule.find("schedules/default.yaml"), std::string::npos);
  const std::string bad = ::testing::TempDir() + "/sched_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(bad) << "sets:\n  a: " << test::washout_config("CW")
                     << "\nrules:\n  - {phase: x, set: a}\ndefault: a\n";
  try {
    config::load_schedule(bad);
    FAIL() << "a rule without a condition must be refused";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":4: rules[1]: names no condition"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(bad) << "sets:\n  a: " << test::washout_config("CW")
                     << "\nrules:\n  - {phase: x, on_ground: true, set: b}\ndefault: a\n";
  EXPECT_THROW(config::load_schedule(bad), config::ConfigError);
  std::remove(bad.c_str());
}

// The history: each applied change with its origin, the latest kHistory; a refused change is
// not in it; one parameter changed marks the set modified, a whole set clears it. A change that
// makes another parameter invalid says which change did it.
TEST(Supervisor, KeepsAHistoryOfAppliedChangesAndMarksAModifiedSet) {
  Supervisor s(load("AW4G"), 0.002);
  EXPECT_FALSE(s.modified());
  EXPECT_TRUE(s.history().empty());
  ASSERT_TRUE(s.set_one("sway_roll.W3", 450, {"instructor", "console a@b", 7}).accepted);
  EXPECT_TRUE(s.modified());
  ASSERT_EQ(s.history().size(), 1u);
  EXPECT_EQ(s.history()[0].what, "sway_roll.W3 50 -> 450 (-)");
  EXPECT_EQ(s.history()[0].origin.who, "instructor");
  EXPECT_EQ(s.history()[0].origin.source, "console a@b");
  EXPECT_EQ(s.history()[0].origin.wall_ns, 7);
  ASSERT_TRUE(s.set_one("surge_pitch.P30", 20).accepted);
  ASSERT_TRUE(s.set_one("surge_pitch.P23_band_hi", 100).accepted);
  const Result r = s.set_one("surge_pitch.G3", 1);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason.rfind("with surge_pitch.G3 = 1, surge_pitch.P20", 0), 0u) << r.reason;
  EXPECT_EQ(s.history().size(), 3u);  // the refused one is not there
  ASSERT_TRUE(s.set_all(load("AW2G"), {"instructor", "console c@d", 9}).accepted);
  EXPECT_FALSE(s.modified());
  EXPECT_EQ(s.history().back().what, "set AW2G (whole)");
  for (int k = 0; k < 40; ++k) ASSERT_TRUE(s.set_one("sway_roll.W3", 100 + k).accepted);
  EXPECT_EQ(s.history().size(), Supervisor::kHistory);
  EXPECT_EQ(s.changes(), 4u + 40u);  // every applied change counted, past the kept ones
  EXPECT_EQ(s.history().back().what, "sway_roll.W3 138 -> 139 (-)");
}

}  // namespace
}  // namespace motioncue::supervisor
