#include <gtest/gtest.h>

#include <regex>

#include "motioncue/config/config_error.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/yaml_util.hpp"

namespace motioncue::config {
namespace {

const std::string kDefault = std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml";

std::string error_of(const std::string& from, const std::string& to) {
  const std::string t = std::regex_replace(read_text_file(kDefault), std::regex(from), to,
                                           std::regex_constants::format_first_only);
  try {
    parse_geometry(t, "geo.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(GeometryYaml, DefaultLoadsWithItsNeutralInsideTheStroke) {
  const platform::Geometry g = load_geometry(kDefault);
  EXPECT_EQ(g.name, "default-hexapod");
  for (double l : g.neutral) {
    EXPECT_GT(l, g.min_length);
    EXPECT_LT(l, g.max_length);
  }
  EXPECT_EQ(g.pilot_head, Vec3(0, 0, -1));
  EXPECT_NEAR(g.servo.bandwidth, 2 * M_PI * 12, 1e-12);
}

TEST(GeometryYaml, ErrorsNameFileLineAndField) {
  EXPECT_EQ(
      error_of("  - \\[0.792214, 0.111338, 0.700000\\]", "  - [0.792214, -0.111338, 0.700000]"),
      "geo.yaml:15: base_joints_m: joints 1 and 2 coincide");
  EXPECT_EQ(
      error_of("  min_length_m: 0.722", "  min_length_m: 0.95"),
      "geo.yaml:29: actuator.min_length_m: neutral pose unreachable: actuator 1 length 0.881562 m "
      "outside [0.950000, 1.042000]");
  EXPECT_EQ(error_of("  max_length_m: 1.042", "  max_length_m: 0.7"),
            "geo.yaml:30: actuator.max_length_m: must be greater than min_length_m, at most 10 m");
  EXPECT_EQ(error_of("  damping: 0.9", "  damping: -1"),
            "geo.yaml:40: servo.damping: must be in (0, 5] (dimensionless)");
  EXPECT_EQ(error_of("  soft_zone_fraction: 0.2 ", "  soft_zone_fraction: 1.5 "),
            "geo.yaml:33: actuator.soft_zone_fraction: must be in (0, 1)");
  EXPECT_EQ(error_of("  bandwidth_hz: 12", "  bandwidth_hz: 12\n  gain: 3"),
            "geo.yaml:40: servo.gain: unknown key");
  EXPECT_NE(error_of("  - \\[0.366389, -0.436645, 0.000000\\]", "  - [0.366389, -0.436645]")
                .find("platform_joints_m[1]: must be a list [x, y, z] in metres"),
            std::string::npos);
  EXPECT_NE(error_of("command_timeout_s: 0.05 ", "").find("command_timeout_s: missing key"),
            std::string::npos);
  // A watchdog of seconds is a watchdog switched off; a margin that eats the stroke is no margin.
  EXPECT_EQ(error_of("command_timeout_s: 0.05 ", "command_timeout_s: 1e9 "),
            "geo.yaml:51: command_timeout_s: must be in [0.005, 0.5] s");
  EXPECT_EQ(error_of("  end_margin_m: 0.002 ", "  end_margin_m: 0.1 "),
            "geo.yaml:34: actuator.end_margin_m: must be in [0, a tenth of the stroke]");
  EXPECT_NE(
      error_of("first_command_timeout_s: 20 ", "").find("first_command_timeout_s: missing key"),
      std::string::npos);
  EXPECT_NE(error_of("  engage_fade_s: 1.0 ", "").find("profile.engage_fade_s: missing key"),
            std::string::npos);
  // Bounds of a base of this class: a servo of 1 GHz would not be simulated, only aliased.
  EXPECT_EQ(error_of("  bandwidth_hz: 12", "  bandwidth_hz: 1e9"),
            "geo.yaml:39: servo.bandwidth_hz: must be in (0, 50] Hz");
  EXPECT_EQ(error_of("  max_velocity_mps: 0.5 ", "  max_velocity_mps: 1e6 "),
            "geo.yaml:31: actuator.max_velocity_mps: must be in (0, 5] m/s");
  // A name that would spread into statuses and logs: refused, quoted in part only.
  const std::string long_name(100000, 'x');
  EXPECT_EQ(
      error_of("name: default-hexapod", "name: " + long_name),
      "geo.yaml:13: name: 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...' (100000 bytes) is not "
      "a name: 1 to 64 printable ASCII characters");
}

}  // namespace
}  // namespace motioncue::config
