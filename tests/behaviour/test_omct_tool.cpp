// motioncue-omct from the command line: the CSV of the ten tests at the twelve frequencies, the
// Bode plots, and clear errors for bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "config_files.hpp"
#include "run_command.hpp"

namespace motioncue::test {
namespace {

const std::string kOmct = bin("offline/motioncue-omct");

std::vector<std::vector<std::string>> rows_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

long size_of(const std::string& path) {
  struct stat sb {};
  return ::stat(path.c_str(), &sb) == 0 ? static_cast<long>(sb.st_size) : -1;
}

TEST(OmctTool, WritesTenTestsAtTwelveFrequenciesAndTheirPlots) {
  const std::string dir = ::testing::TempDir() + "/omct_" + std::to_string(::getpid());
  const auto r = run_command(kOmct + " --params " + washout_config("AW4G") + " --output " + dir +
                             " --with-washout");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("AW4G, achieved motion: 120 points"), std::string::npos) << r.output;
  for (const char* file : {"/omct.csv", "/omct_washout.csv"}) {
    const auto rows = rows_of(dir + file);
    ASSERT_EQ(rows.size(), 121u) << file;
    EXPECT_EQ(rows[0],
              (std::vector<std::string>{"test", "input", "output", "frequency_rad_s", "gain",
                                        "phase_deg", "steady", "distortion", "limited"}));
    for (std::size_t i = 1; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].size(), 9u) << i;
      EXPECT_EQ(std::stoi(rows[i][0]), static_cast<int>((i - 1) / 12 + 1)) << i;
      EXPECT_GT(std::stod(rows[i][4]), 0.0) << i;  // a gain was measured
    }
    EXPECT_EQ(rows[1][3], "0.1");
    EXPECT_EQ(rows[12][3], "15.8489");
  }
  EXPECT_GT(size_of(dir + "/omct_direct.png"), 10000);
  EXPECT_GT(size_of(dir + "/omct_cross.png"), 10000);
  run_command("rm -rf " + dir);
}

TEST(OmctTool, BadInputIsRefusedWithFileLineAndField) {
  const std::string dir = ::testing::TempDir() + "/omct_bad_" + std::to_string(::getpid());
  ::mkdir(dir.c_str(), 0755);
  EXPECT_EQ(run_command(kOmct + " --output " + dir).exit_code, 2);
  const std::string amp = dir + "/amp.yaml";
  std::ofstream(amp) << "roll_rate_dps: 1\npitch_rate_dps: 1\nyaw_rate_dps: 500\nsurge_mps2: 0.3\n"
                        "sway_mps2: 0.3\nheave_mps2: 0.5\n";
  const auto r = run_command(kOmct + " --params " + washout_config("CW") + " --output " + dir +
                             " --no-plot --amplitudes " + amp);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(amp + ":3: yaw_rate_dps: must be in [0.01, 30] deg/s"), std::string::npos)
      << r.output;
  run_command("rm -rf " + dir);
}

// The time-history plot (the paper's Figures 6 and 7) from an offline run: one PNG.
TEST(HistoryPlot, DrawsAnOfflineRunWithItsLengthsAndReach) {
  const std::string dir = ::testing::TempDir() + "/history_" + std::to_string(::getpid());
  ::mkdir(dir.c_str(), 0755);
  const std::string geo = std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml";
  const std::string offline = bin("offline/motioncue-offline");
  ASSERT_EQ(
      run_command(offline + " --scenario long-double-pulse --params " + washout_config("AW4G") +
                  " --geometry " + geo + " --output " + dir + "/run.csv")
          .exit_code,
      0);
  const auto r = run_command("/usr/bin/python3 " + std::string(MOTIONCUE_SOURCE_DIR) +
                             "/services/offline/plot_history.py " + dir + "/run.csv --geometry " +
                             geo + " --offline " + offline);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("plot: " + dir + "/run.png"), std::string::npos) << r.output;
  EXPECT_GT(size_of(dir + "/run.png"), 50000);
  run_command("rm -rf " + dir);
}

}  // namespace
}  // namespace motioncue::test
