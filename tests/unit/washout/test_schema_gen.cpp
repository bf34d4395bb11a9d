// The schema generator (motioncue-schema-gen): the shipped declaration makes the table the
// library has, and a mistake in a declaration fails with the file, the line and the field.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "motioncue/washout/param_schema.hpp"
#include "run_command.hpp"

namespace motioncue::test {
namespace {

std::string generator() {
  return std::string(MOTIONCUE_SCHEMA_GEN);
}

// The shipped declaration with the first `from` replaced by `to`, in a file of its own.
std::string altered(const std::string& stem, const std::string& from, const std::string& to) {
  std::ifstream in(std::string(MOTIONCUE_CONFIG_DIR) + "/schema/washout.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = temp_path(stem) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// The number of the last line holding `needle`.
int line_of(const std::string& path, const std::string& needle) {
  std::ifstream in(path);
  std::string line;
  int found = -1;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) found = n;
  return found;
}

TEST(SchemaGen, TheShippedDeclarationGivesTheLibrarysTable) {
  const std::string out = temp_path("schema_table") + ".inc";
  const auto r =
      run_command(generator() + " " + MOTIONCUE_CONFIG_DIR "/schema/washout.yaml " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Every parameter the library has is a row of the table, with its symbol and unit.
  const auto& schema = washout::ParamSchema::instance();
  std::size_t rows = 0;
  for (std::size_t at = text.find("place("); at != std::string::npos;
       at = text.find("place(", at + 1))
    ++rows;
  EXPECT_EQ(rows, schema.size());
  for (const auto& s : schema.specs())
    EXPECT_NE(text.find("\"" + s.key + "\", \"" + s.symbol + "\", \"" + s.unit + "\""),
              std::string::npos)
        << s.name;
  EXPECT_EQ(schema.find("heave_yaw.K4")->symbol, "K_z4");
  EXPECT_EQ(schema.find("sway_roll.K_A_r")->symbol, "K_A^phi");
  EXPECT_EQ(schema.find("surge_pitch.W9")->description, "cost weight of error e9");
  EXPECT_EQ(schema.find("heave_yaw.K1"), nullptr);  // tilt only: surge/pitch, sway/roll
}

struct Mistake {
  const char* name;
  const char* from;
  const char* to;
  const char* field;
  const char* says;
  const char* line;  // text on the line the message must name ("": a missing field's parameter)
};

TEST(SchemaGen, AMistakeNamesTheFileTheLineAndTheField) {
  const Mistake mistakes[] = {
      {"bad_max", "    max: 120\n", "    max: fast\n", "parameters[3].max", "finite number",
       "max: fast"},
      {"below_min", "    max: 120\n", "    max: -1\n", "parameters[3].max", "below min", "max: -1"},
      {"no_rate", "    rate: 10\n    description: limit of the scaled angular rate",
       "    description: limit of the scaled angular rate", "parameters[3].rate", "missing", ""},
      {"unknown_field", "    rate: 10\n", "    rate: 10\n    sclae: 2\n", "parameters[3].sclae",
       "not a field", "sclae"},
      {"twice", "  - key: K_A_r\n", "  - key: K_A_t\n", "parameters[1].key", "twice",
       "- key: K_A_t"},
      {"bad_pair", "    pairs: [heave_yaw]\n    description: heave",
       "    pairs: [heave_roll]\n    description: heave", "parameters[16].pairs", "names no pair",
       "heave_roll"},
      {"bad_member", "    member: P0[1]\n", "    member: P0[x]\n", "parameters[5].member",
       "NAME[INDEX]", "P0[x]"},
  };
  for (const auto& m : mistakes) {
    const std::string path = altered(m.name, m.from, m.to);
    const auto r = run_command(generator() + " " + path + " " + path + ".inc");
    EXPECT_EQ(r.exit_code, 1) << m.name << ": " << r.output;
    EXPECT_NE(r.output.find(path + ":"), std::string::npos) << m.name << ": " << r.output;
    EXPECT_NE(r.output.find(std::string(m.field) + ":"), std::string::npos)
        << m.name << ": " << r.output;
    EXPECT_NE(r.output.find(m.says), std::string::npos) << m.name << ": " << r.output;
    // The line is the mistake's own (or, for a missing field, its parameter's).
    if (*m.line != '\0') {
      const int line = line_of(path, m.line);
      EXPECT_NE(r.output.find(":" + std::to_string(line) + ": "), std::string::npos)
          << m.name << ": " << r.output;
    }
  }
}

}  // namespace
}  // namespace motioncue::test
