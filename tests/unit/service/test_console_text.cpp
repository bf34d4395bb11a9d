#include "motioncue/service/console_text.hpp"

#include <gtest/gtest.h>

namespace motioncue::service {
namespace {

std::vector<BarItem> bar() {
  return {{"MOTION ENGAGED", "ENGAGED", 0},
          {"flight touch-and-go", "", 5},
          {"set AW4G* (modified)", "AW4G*", 1},
          {"pilot default", "", 6},
          {"phase approach", "", 7},
          {"RATE LIMITING 3, 12 s left", "RAMP 12s", 0}};
}

TEST(StatusBar, FitsAnyWidthDroppingTheLeastImportantFirst) {
  const std::string wide = fit_bar(bar(), 200);
  EXPECT_EQ(wide,
            "MOTION ENGAGED | flight touch-and-go | set AW4G* (modified) | pilot default | phase "
            "approach | RATE LIMITING 3, 12 s left");
  for (std::size_t w = 10; w <= 200; ++w) EXPECT_LE(fit_bar(bar(), w).size(), w) << w;
  // The least important goes first (each shortened before it is dropped): phase, pilot, flight,
  // then the set; the rank 0 items are only shortened.
  EXPECT_EQ(fit_bar(bar(), 104),
            "MOTION ENGAGED | flight touch-and-go | set AW4G* (modified) | pilot default | RATE "
            "LIMITING 3, 12 s left");
  EXPECT_EQ(fit_bar(bar(), 79),
            "MOTION ENGAGED | set AW4G* (modified) | RATE LIMITING 3, 12 s left");
  EXPECT_EQ(fit_bar(bar(), 60), "MOTION ENGAGED | AW4G* | RATE LIMITING 3, 12 s left");
  EXPECT_EQ(fit_bar(bar(), 49), "MOTION ENGAGED | RATE LIMITING 3, 12 s left");
  EXPECT_EQ(fit_bar(bar(), 30), "MOTION ENGAGED | RAMP 12s");
  EXPECT_EQ(fit_bar(bar(), 12), "ENGAGED |...");  // last resort: cut
}

TEST(ConsoleText, UnitsAreLabelledAndValuesReadAsApplied) {
  EXPECT_EQ(unit_label("-"), "dimensionless");
  EXPECT_EQ(unit_label("deg/s"), "deg/s");
  EXPECT_EQ(format_value(29.999999999999996), "30");
  EXPECT_EQ(format_value(0.1), "0.1");
  EXPECT_EQ(format_value(1.0 / 3), "0.333333333333333");
  EXPECT_EQ(format_value(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(format_value(50), "50");
  EXPECT_EQ(format_value(100000), "100000");
  EXPECT_EQ(format_value(1e20), "1e+20");
}

TEST(ConsoleText, WrapsAtSpacesWithinTheWidth) {
  EXPECT_EQ(wrap("short\n", 20), "short\n");
  EXPECT_EQ(wrap("applied: sway_roll.W3 = 450 (was 50)\n", 20),
            "applied:\n    sway_roll.W3 =\n    450 (was 50)\n");
  const std::string long_one(100, 'x');
  for (std::size_t w : {20u, 50u, 79u}) {
    const std::string out = wrap(long_one + " " + long_one, w);
    std::size_t start = 0;
    for (std::size_t nl = out.find('\n'); nl != std::string::npos; nl = out.find('\n', start)) {
      EXPECT_LE(nl - start, w);
      start = nl + 1;
    }
    EXPECT_LE(out.size() - start, w);
  }
}

TEST(ConsoleText, NamesMatchInAnyCaseCompleteAndSuggest) {
  ASSERT_NE(match_param("sway_roll.G1").spec, nullptr);
  EXPECT_EQ(match_param("SWAY_ROLL.g1").spec->name, "sway_roll.G1");
  EXPECT_EQ(match_param("sway_roll.W_cy").spec, nullptr);
  // A unique beginning completes; several are suggested.
  const NameMatch several = match_param("sway_roll.G");
  EXPECT_EQ(several.spec, nullptr);
  EXPECT_EQ(several.suggestions, (std::vector<std::string>{"sway_roll.G1", "sway_roll.G2",
                                                           "sway_roll.G3", "sway_roll.G4"}));
  const NameMatch tail = match_param("G1");
  EXPECT_EQ(tail.suggestions,
            (std::vector<std::string>{"surge_pitch.G1", "sway_roll.G1", "heave_yaw.G1"}));
  const NameMatch typo = match_param("sway_rol.G1");
  ASSERT_EQ(typo.spec, nullptr);
  EXPECT_EQ(typo.suggestions.front(), "sway_roll.G1");
  EXPECT_TRUE(match_param("nothing-like-it").suggestions.empty());
}

TEST(ConsoleText, ValuesAreCheckedBeforeTheyAreSent) {
  const auto* p10 = washout::ParamSchema::instance().find("sway_roll.P10");
  ASSERT_NE(p10, nullptr);
  std::string why;
  EXPECT_EQ(parse_value("0.5", *p10, &why), 0.5);
  EXPECT_EQ(parse_value("5e-1", *p10, &why), 0.5);
  EXPECT_EQ(parse_value("0", *p10, &why), 0.0);
  EXPECT_FALSE(parse_value("0x1", *p10, &why));
  EXPECT_EQ(why, "'0x1' is not a number");
  EXPECT_FALSE(parse_value("1e-400", *p10, &why));
  EXPECT_EQ(why, "'1e-400' cannot be represented");
  EXPECT_FALSE(parse_value("nan", *p10, &why));
  EXPECT_FALSE(parse_value("", *p10, &why));
  EXPECT_FALSE(parse_value(" 1", *p10, &why));
  // A menu digit typed at the value prompt is a value only if it is one for this parameter.
  EXPECT_FALSE(parse_value("4", *p10, &why));
  EXPECT_EQ(why, "4 is outside sway_roll.P10's bounds, " + format_value(p10->min) + " to " +
                     format_value(p10->max) + " dimensionless: not sent");
}

TEST(ConsoleText, EveryParameterScreenFitsEightyColumns) {
  for (const auto& s : washout::ParamSchema::instance().specs()) {
    const std::string d = describe_param(s, 1.0, 2.0);
    std::size_t start = 0;
    for (std::size_t nl = d.find('\n'); nl != std::string::npos; nl = d.find('\n', start)) {
      EXPECT_LE(nl - start, 79u) << d;
      start = nl + 1;
    }
    EXPECT_NE(d.find("  unit     " + unit_label(s.unit)), std::string::npos);
    EXPECT_NE(d.find("present  1    target  2"), std::string::npos) << d;
    EXPECT_LE(list_line(s, 79).size(), 79u);
  }
}

}  // namespace
}  // namespace motioncue::service
