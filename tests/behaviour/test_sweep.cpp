// The intensity sweep (services/offline/sweep.py): its headroom is where a limit first acts, to
// within its 2%, on a limit the test places on purpose (a base with a narrow stroke); a reduced
// sweep writes its table and figures.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "run_command.hpp"

namespace motioncue::test {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string offline() {
  return std::string(MOTIONCUE_BIN_DIR) + "/offline/motioncue-offline";
}

// Whether the base limits (the actuator block's limits, or the base's brake, clamp or a fault)
// when CW flies the vertical double pulse at intensity k on `geometry`.
bool base_limits(const std::string& geometry, double k) {
  const auto r = run_command(offline() + " --scenario vert-double-pulse --params " +
                             MOTIONCUE_CONFIG_DIR "/washout/CW.yaml --geometry " + geometry +
                             " --base --output /dev/null --intensity " + std::to_string(k));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.output.find("limiting acted in 0 steps") == std::string::npos ||
         r.output.find("brake overrides 0, setpoint clips 0, faults 0") == std::string::npos;
}

// The headroom column of the sweep's first row.
double headroom_of(const std::string& csv) {
  std::istringstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::istringstream cells(row);
  std::string input, set, headroom;
  std::getline(cells, input, ',');
  std::getline(cells, set, ',');
  std::getline(cells, headroom, ',');
  return std::stod(headroom);  // throws on "<0.25" or ">4": the test's limit must be inside
}

TEST(Sweep, TheHeadroomIsWhereALimitFirstActsToWithinTwoPercent) {
  // A base with a 12 cm stroke instead of 32: its soft map acts at a small intensity.
  std::string g = read(MOTIONCUE_CONFIG_DIR "/platform/default.yaml");
  g.replace(g.find("min_length_m: 0.722"), 19, "min_length_m: 0.822");
  g.replace(g.find("max_length_m: 1.042"), 19, "max_length_m: 0.942");
  const std::string dir = temp_path("sweep_narrow");
  run_command("mkdir -p " + dir);
  const std::string narrow = dir + "/narrow.yaml";
  std::ofstream(narrow) << g;
  const std::string sweep = "/usr/bin/python3 " + std::string(MOTIONCUE_SOURCE_DIR) +
                            "/services/offline/sweep.py --bin " + MOTIONCUE_BIN_DIR +
                            " --sets CW --inputs vert-double-pulse --points 5 --no-plot";
  auto r = run_command(sweep + " --geometry " + narrow + " --out " + dir + "/narrow");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double h = headroom_of(read(dir + "/narrow/headroom.csv"));
  r = run_command(sweep + " --out " + dir + "/default");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string wide = read(dir + "/default/headroom.csv");
  EXPECT_TRUE(base_limits(narrow, h)) << "at the headroom a limit acts";
  EXPECT_FALSE(base_limits(narrow, h / 1.02)) << "2% below it none does";
  // The shipped base's stroke is wider: it has more headroom (or none within the sweep).
  if (wide.find(">4") == std::string::npos) {
    EXPECT_GT(headroom_of(wide), h * 1.02) << wide;
  }
}

TEST(Sweep, AReducedSweepWritesItsTableAndFigures) {
  const std::string dir = temp_path("sweep_reduced");
  const auto r = run_command("/usr/bin/python3 " + std::string(MOTIONCUE_SOURCE_DIR) +
                             "/services/offline/sweep.py --bin " + MOTIONCUE_BIN_DIR +
                             " --sets CW,AW4G --inputs pushover-pullup,flightgear --points 5 "
                             "--flightgear " +
                             MOTIONCUE_SOURCE_DIR
                             "/tests/data/flightgear/c172p-in-air-60hz.fgrec "
                             "--out " +
                             dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = read(dir + "/sweep.md");
  for (const char* row : {"| pushover-pullup | CW |", "| pushover-pullup | AW4G |",
                          "| flightgear | CW |", "| flightgear | AW4G |"})
    EXPECT_NE(md.find(row), std::string::npos) << row << "\n" << md;
  for (const char* png : {"/sweep_pushover-pullup.png", "/sweep_flightgear.png"})
    EXPECT_FALSE(read(dir + png).empty()) << png;
}

}  // namespace
}  // namespace motioncue::test
