#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>

#include "config_files.hpp"
#include "motioncue/config/config_error.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/config/yaml_util.hpp"

namespace motioncue::config {
namespace {

std::string text_of(const std::string& path) {
  return read_text_file(path);
}

// Replaces the first line matching `from` (a regex) in the AW4G file with `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string t = text_of(test::washout_config("AW4G"));
  return std::regex_replace(t, std::regex(from), to, std::regex_constants::format_first_only);
}

std::string error_of(const std::string& text) {
  try {
    parse_param_set(text, "set.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  return 1 +
         static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

TEST(ParamSetYaml, EveryShippedConfigurationLoadsAndIsNamedAfterItsFile) {
  for (const auto& name : test::all_configurations()) {
    const ParamSetFile f = load_param_set(test::washout_config(name));
    EXPECT_EQ(f.configuration, name);
  }
}

TEST(ParamSetYaml, Table2ValuesAreThere) {
  const auto aw6 = load_param_set(test::washout_config("AW6G")).params;
  const auto& y = aw6[washout::Pair::kSwayRoll];
  EXPECT_EQ(y.G, (std::array<double, 4>{750, 0, 0, 50}));
  EXPECT_EQ(y.W, (std::array<double, 10>{0, 0.5, 150, 450, 4, 40, 2, 0, 0, 5}));
  EXPECT_EQ(aw6.cost_order, washout::CostOrder::kSix);
  const auto cw = load_param_set(test::washout_config("CW")).params;
  EXPECT_EQ(cw[washout::Pair::kSwayRoll].K_t, 0.5);
  EXPECT_EQ(cw[washout::Pair::kSwayRoll].P0, (std::array<double, 4>{1, 16, 8, 1}));
  EXPECT_NEAR(cw[washout::Pair::kSurgePitch].tilt_rate_limit, 3 * M_PI / 180, 1e-15);
  EXPECT_NEAR(cw[washout::Pair::kSwayRoll].tilt_rate_limit, 2 * M_PI / 180, 1e-15);
  EXPECT_EQ(cw[washout::Pair::kHeaveYaw].K3, 2);
  EXPECT_EQ(cw[washout::Pair::kHeaveYaw].K4, 1);
}

TEST(ParamSetYaml, StoreThenLoadGivesIdenticalValues) {
  const std::string tmp = ::testing::TempDir() + "/roundtrip_" + std::to_string(getpid()) + ".yaml";
  for (const auto& name : test::all_configurations()) {
    ParamSetFile f = load_param_set(test::washout_config(name));
    f.params[washout::Pair::kSwayRoll].tilt_rate_limit = 1.7 * M_PI / 180 + 1e-17;  // awkward value
    store_param_set(tmp, f);
    const ParamSetFile g = load_param_set(tmp);
    EXPECT_EQ(g.params, f.params) << name;
    EXPECT_EQ(g.configuration, f.configuration);
  }
  // Values read as written where that is exact (30, not 29.999999999999996), and the notes
  // (who stored it, when, from which set) as comments at the top.
  ParamSetFile f = load_param_set(test::washout_config("AW4G"));
  f.notes = {"stored by a@b at noon", "base set AW4G, unmodified"};
  const std::string text = dump_param_set(f);
  EXPECT_NE(text.find("  w_limit_dps: 30  #"), std::string::npos) << text;
  EXPECT_NE(text.find("\n# stored by a@b at noon\n# base set AW4G, unmodified\n"),
            std::string::npos)
      << text;
  std::remove(tmp.c_str());
}

TEST(ParamSetYaml, UnknownKeyNamesFileLineAndKey) {
  const std::string t = edited("  W9: 2\\n", "  W9: 2\n  W10: 1\n");
  EXPECT_EQ(error_of(t),
            "set.yaml:" + std::to_string(line_of(t, "W10")) + ": surge_pitch.W10: unknown key");
}

TEST(ParamSetYaml, MissingKeyNamesItsSection) {
  const std::string t = edited("  G3: 0\\n", "");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("set.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("surge_pitch.G3: missing key"), std::string::npos) << e;
}

TEST(ParamSetYaml, OutOfRangeValueNamesLineAndBounds) {
  const std::string t = edited("  P10: 1\\n", "  P10: 7\n");
  EXPECT_EQ(error_of(t), "set.yaml:" + std::to_string(line_of(t, "P10: 7")) +
                             ": surge_pitch.P10: 7 - is outside [0, 2]");
}

TEST(ParamSetYaml, NonNumbersAndNonFiniteValuesAreRejected) {
  EXPECT_NE(error_of(edited("  K1: 25\\n", "  K1: fast\n"))
                .find("surge_pitch.K1: 'fast' is not a number"),
            std::string::npos);
  std::string e = error_of(edited("  K2: 10\\n", "  K2: .nan\n"));
  EXPECT_NE(e.find("surge_pitch.K2: '.nan' is not a finite number"), std::string::npos) << e;
}

TEST(ParamSetYaml, UnstableSetIsRejectedAtItsLine) {
  std::string t = edited("  P30: 8\\n", "  P30: 99\n");
  t = std::regex_replace(t, std::regex("  G3: 0\\n"), "  G3: 1\n",
                         std::regex_constants::format_first_only);
  t = std::regex_replace(t, std::regex("  P23_band_hi: 4\\n"), "  P23_band_hi: 100\n",
                         std::regex_constants::format_first_only);
  const std::string e = error_of(t);
  EXPECT_NE(e.find("surge_pitch.P20: translational high-pass (P2, P3) unstable"), std::string::npos)
      << e;
}

TEST(ParamSetYaml, BadCostOrderSyntaxAndMissingFileAreErrors) {
  EXPECT_NE(error_of(edited("cost_order: 4", "cost_order: 3"))
                .find("set.yaml:7: cost_order: '3' is not 2, 4, 6 or PL"),
            std::string::npos);
  EXPECT_NE(error_of(edited("  W1: 0.5\\n", "  W1: [0.5\n")).find("set.yaml:"), std::string::npos);
  EXPECT_THROW(load_param_set("/nonexistent/set.yaml"), ConfigError);
  const std::string e = error_of(edited("heave_yaw:", "heave_yaw_typo:"));
  EXPECT_NE(e.find("heave_yaw_typo: unknown key"), std::string::npos) << e;
}

}  // namespace
}  // namespace motioncue::config
