#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "motioncue/config/config_error.hpp"
#include "motioncue/config/scenario_yaml.hpp"
#include "motioncue/offline/flight_scenarios.hpp"

namespace motioncue::offline {
namespace {

double rms(const std::vector<Vec3>& g, int axis) {
  double s = 0;
  for (const auto& v : g) s += v[axis] * v[axis];
  return std::sqrt(s / static_cast<double>(g.size()));
}

TEST(Dryden, GustsHaveTheSpecifiedIntensityAtLowAltitude) {
  TurbulenceSpec t;
  t.intensity = 2.0;
  t.altitude = 150;
  t.airspeed = 75;
  const auto g = dryden_gusts(t, 400'000, 0.01);  // 4000 s, some 2000 correlation times
  // MIL-F-8785C low altitude: sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h_ft)^0.4.
  const double h_ft = 150 / 0.3048, su = 2.0 / std::pow(0.177 + 0.000823 * h_ft, 0.4);
  EXPECT_NEAR(rms(g, 2), 2.0, 0.1);
  EXPECT_NEAR(rms(g, 0), su, 0.1 * su);
  EXPECT_NEAR(rms(g, 1), su, 0.1 * su);
}

TEST(Dryden, TheSeedMakesItRepeatable) {
  TurbulenceSpec a, b;
  b.seed = 2;
  const auto g1 = dryden_gusts(a, 1000, 0.002), g2 = dryden_gusts(a, 1000, 0.002),
             g3 = dryden_gusts(b, 1000, 0.002);
  EXPECT_EQ(g1, g2);
  EXPECT_NE(g1, g3);
}

TEST(TouchAndGo, FlagsAndTheBumpAreWhereTheScenarioPutsThem) {
  TouchAndGoSpec s;
  const FlightTrack f = make_touch_and_go(s, 500);
  const double t_td = s.approach_time + s.flare_time, t_lo = t_td + s.ground_time;
  double peak_g = 0;
  for (const auto& x : f.track.samples) {
    EXPECT_EQ(x.on_ground, x.t >= t_td && x.t < t_lo) << x.t;
    EXPECT_EQ(x.touchdown, x.t >= t_td && x.t < t_td + 0.5) << x.t;
    if (x.touchdown) peak_g = std::max(peak_g, -x.f[2] / kGravity);
  }
  EXPECT_NEAR(peak_g, 1 + s.bump, 0.15);  // the bump, give or take the runway rumble
  EXPECT_TRUE(f.track.has_flags);
  EXPECT_EQ(f.info.size(), f.track.samples.size());
}

TEST(TurnEntries, AreCoordinated) {
  ManoeuvreSpec m;
  m.kind = "turn-entries";
  const FlightTrack f = make_manoeuvre(m, 60, 100);
  double max_bank = 0;
  for (std::size_t k = 0; k < f.track.samples.size(); ++k) {
    const double phi = f.info[k].attitude[0];
    max_bank = std::max(max_bank, std::abs(phi));
    EXPECT_EQ(f.track.samples[k].f[1], 0.0);  // no side force in a coordinated turn
    EXPECT_NEAR(f.track.samples[k].f[2], -kGravity / std::cos(phi), 1e-9);
  }
  EXPECT_NEAR(max_bank, m.bank, 1e-6);
}

TEST(ScenarioYaml, EveryShippedScenarioLoadsAndBadFilesNameTheLine) {
  const std::string dir = std::string(MOTIONCUE_CONFIG_DIR) + "/scenarios/";
  for (const char* n :
       {"touch-and-go", "approach-turbulence", "turn-entries", "pushover-pullup",
        "long-double-pulse", "vert-double-pulse", "uncoordinated-roll", "yaw-ramp"}) {
    const auto sc = config::load_flight_scenario(dir + n + ".yaml", 500);
    EXPECT_EQ(sc.name, n);
    EXPECT_GT(sc.flight.track.samples.size(), 5000u) << n;
  }
  const std::string bad = ::testing::TempDir() + "/scenario_" + std::to_string(getpid()) + ".yaml";
  auto error_of = [&](const std::string& text) {
    std::ofstream(bad) << text;
    try {
      config::load_flight_scenario(bad, 500);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("name: x\ntype: glider\n"),
            bad + ":2: type: 'glider' is not builtin, manoeuvre, approach, touch-and-go or csv");
  EXPECT_EQ(error_of("name: x\ntype: approach\nduration_s: 10\nwind: 3\n"),
            bad + ":4: wind: unknown key");
  EXPECT_EQ(error_of("name: x\ntype: approach\nduration_s: 10\nturbulence: {seed: -1}\n"),
            bad + ":4: turbulence.seed: must be in [0, 9007199254740992]");
  EXPECT_EQ(error_of("name: x\ntype: approach\nduration_s: 10\nturbulence: {seed: 1.5}\n"),
            bad + ":4: turbulence.seed: must be a whole number");
  // Every number within its declared bounds: no bad_alloc, no hang, no 1e298 m/s^2.
  EXPECT_EQ(error_of("name: x\ntype: approach\nduration_s: 1e12\n"),
            bad + ":3: duration_s: must be in [1, 1800] s");
  EXPECT_EQ(error_of("name: x\ntype: approach\nduration_s: -5\n"),
            bad + ":3: duration_s: must be in [1, 1800] s");
  EXPECT_EQ(error_of("name: x\ntype: manoeuvre\nmanoeuvre: turn-entries\nduration_s: 2e5\n"),
            bad + ":4: duration_s: must be in [1, 1800] s");
  EXPECT_EQ(error_of("name: x\ntype: manoeuvre\nmanoeuvre: turn-entries\n"),
            bad + ":1: duration_s: missing key");
  EXPECT_EQ(error_of("name: x\ntype: touch-and-go\nturbulence: {intensity_mps: 1e300}\n"),
            bad + ":3: turbulence.intensity_mps: must be in [0, 10] m/s");
  EXPECT_EQ(error_of("name: x\ntype: touch-and-go\nground_s: 2\n"),
            bad + ":3: ground_s: must be in [5, 300] s");
  EXPECT_EQ(error_of("name: " + std::string(100000, 'n') + "\ntype: approach\n"),
            bad +
                ":1: name: 'nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn...' (100000 bytes) is not a "
                "name: 1 to 64 printable ASCII characters");
  EXPECT_NE(
      error_of("name: x\ntype: csv\nfile: missing.csv\n").find("missing.csv: cannot open file"),
      std::string::npos);
  std::remove(bad.c_str());
}

}  // namespace
}  // namespace motioncue::offline
