#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "config_files.hpp"
#include "csv_table.hpp"
#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/runner.hpp"
#include "run_command.hpp"

namespace motioncue::test {
namespace {

const std::string kOffline = bin("offline/motioncue-offline");

std::string header_of(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(OfflineRunner, ListsTheBuiltInScenarios) {
  const auto r = run_command(kOffline + " --list-scenarios");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"long-double-pulse", "vert-double-pulse", "uncoordinated-roll", "yaw-ramp"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

TEST(OfflineRunner, RunsAScenarioAndWritesEveryPromisedColumn) {
  const std::string out = temp_path("scenario") + ".csv";
  const auto r = run_command(kOffline + " --scenario long-double-pulse --params " +
                             washout_config("AW4G") + " --rate 250 --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("steps 5001"), std::string::npos) << r.output;
  std::string expected;
  for (const auto& c : offline::output_columns(false))
    expected += (expected.empty() ? "" : ",") + c;
  EXPECT_EQ(header_of(out), expected);
  EXPECT_NE(expected.find("fpx,fpy,fpz,wx,wy,wz,P_x1"), std::string::npos);
  std::remove(out.c_str());
}

TEST(OfflineRunner, ReplaysACsvAndResamplesIt) {
  const std::string in = temp_path("input") + ".csv", out = temp_path("replay") + ".csv";
  {
    std::ofstream f(in);
    f << "t,fx,fy,fz,p,q,r,on_ground,touchdown,turbulence\n";
    for (int k = 0; k <= 100; ++k)
      f << k * 0.01 << "," << (k > 10 ? 1.0 : 0.0) << ",0,-9.80665,0,0,0,0,0,0\n";
  }
  const auto r = run_command(kOffline + " --input " + in + " --params " + washout_config("CW") +
                             " --rate 500 --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("steps 501"), std::string::npos) << r.output;
  const Table t = read_table(out);
  ASSERT_EQ(t.rows, 501u);
  EXPECT_NEAR(t["t"][1] - t["t"][0], 0.002, 1e-12);
  EXPECT_NEAR(t["fx"][55], 1.0, 1e-12);  // t = 0.110 s: the first input row at 1
  EXPECT_NEAR(t["fx"][51], 0.2, 1e-9);   // t = 0.102 s: interpolated between 0 (0.10) and 1 (0.11)
  EXPECT_GT(t["sx"][500], 0.0);          // the base moved forward with the onset
  EXPECT_GT(t["pitch"][500], 0.0);       // and started to tilt nose up
  std::remove(in.c_str());
  std::remove(out.c_str());
}

TEST(OfflineRunner, BadInputsExitNonZeroNamingFileLineAndField) {
  const std::string in = temp_path("bad") + ".csv", out = temp_path("never") + ".csv";
  {
    std::ofstream f(in);
    f << "t,fx,fy,fz,p,q,r\n0,0,0,-9.8,0,0,0\n0.01,0,zero,-9.8,0,0,0\n";
  }
  auto r = run_command(kOffline + " --input " + in + " --params " + washout_config("CW") +
                       " --output " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(in + ":3: column 'fy': 'zero' is not a finite number"), std::string::npos)
      << r.output;
  EXPECT_NE(::access(out.c_str(), F_OK), 0) << "no output may be written from bad input";

  const std::string yaml = temp_path("bad") + ".yaml";
  {
    std::ofstream f(yaml);
    std::ifstream src(washout_config("CW"));
    std::string line;
    while (std::getline(src, line)) f << (line == "  K2: 10" ? "  K2: -3" : line) << "\n";
  }
  r = run_command(kOffline + " --scenario yaw-ramp --params " + yaml + " --output " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(yaml + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("surge_pitch.K2: -3 1/s is outside [0.01, 100]"), std::string::npos)
      << r.output;

  r = run_command(kOffline + " --scenario nosuch --params " + washout_config("CW") + " --output " +
                  out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown scenario 'nosuch'"), std::string::npos);
  r = run_command(kOffline + " --params " + washout_config("CW") + " --output " + out);
  EXPECT_EQ(r.exit_code, 2);
  r = run_command(kOffline + " --bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown option '--bogus'"), std::string::npos);
  std::remove(in.c_str());
  std::remove(yaml.c_str());
}

TEST(OfflineRunner, HelpAndVersion) {
  EXPECT_EQ(run_command(kOffline + " --help").exit_code, 0);
  const auto v = run_command(kOffline + " --version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("motioncue-offline 0."), std::string::npos);
}

}  // namespace
}  // namespace motioncue::test

namespace motioncue::test {
namespace {

const std::string kGeometry = std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml";

// The runner on a built-in scenario with a set and the default geometry, `extra` options added.
CommandResult fly(const std::string& scenario, const std::string& set, const std::string& out,
                  const std::string& extra = "") {
  return run_command(kOffline + " --scenario " + scenario + " --params " + washout_config(set) +
                     " --geometry " + kGeometry + " " + extra + " --output " + out);
}

TEST(OfflineRunnerGeometry, AddsActuatorLengthsAndLimitFlags) {
  const std::string out = temp_path("geometry") + ".csv";
  const auto r = fly("uncoordinated-roll", "AW4G", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("hard clips 0"), std::string::npos) << r.output;
  const Table t = read_table(out);
  for (int i = 1; i <= 6; ++i) {
    const auto& l = t["l" + std::to_string(i)];
    for (double x : l) {
      ASSERT_GE(x, 0.722);
      ASSERT_LE(x, 1.042);
    }
    EXPECT_NEAR(l.front(), 0.8816, 1e-4);  // starts at neutral
  }
  double limited_rows = 0;
  for (double f : t["limited"]) limited_rows += f != 0 ? 1 : 0;
  EXPECT_GT(limited_rows, 0);  // the 10 deg roll reaches the soft zone
  std::remove(out.c_str());
}

// --base: the platform's servo over the simulated base, as deployed, engaged before the track.
// A gentle input is followed within 3 mm, the 10 deg roll within 7 mm, and the roll at five times
// its intensity, its actuators driven to the soft zone at both ends, within 15 mm inside the
// stroke: ENGAGED throughout, and the brake never overrides the tracking. (Before the tracking's
// bandwidth was set against its jerk bound, the 10 deg roll's tracking limit-cycled mid-stroke,
// the brake overriding it 1999 ticks: this test counted that as the soft zone at work.)
TEST(OfflineRunnerGeometry, TheBaseFollowsAsDeployedWithoutItsBrake) {
  const std::string out = temp_path("base") + ".csv";
  const auto gentle = fly("vert-double-pulse", "CW", out, "--base");
  ASSERT_EQ(gentle.exit_code, 0) << gentle.output;
  EXPECT_NE(gentle.output.find("brake overrides 0,"), std::string::npos) << gentle.output;
  std::string expected;
  for (const auto& c : offline::output_columns(true, true))
    expected += (expected.empty() ? "" : ",") + c;
  EXPECT_EQ(header_of(out), expected);
  Table t = read_table(out);
  for (int i = 1; i <= 6; ++i)
    for (std::size_t k = 0; k < t.rows; ++k)
      ASSERT_NEAR(t["m" + std::to_string(i)][k], t["l" + std::to_string(i)][k], 0.003) << k;

  for (const auto& [intensity, within] : {std::pair<double, double>{1, 0.007}, {5, 0.015}}) {
    const auto roll =
        fly("uncoordinated-roll", "AW4G", out, "--base --intensity " + std::to_string(intensity));
    ASSERT_EQ(roll.exit_code, 0) << roll.output;
    EXPECT_NE(roll.output.find("brake overrides 0,"), std::string::npos) << roll.output;
    EXPECT_NE(roll.output.find("faults 0, final mode ENGAGED"), std::string::npos) << roll.output;
    t = read_table(out);
    double lo = 1, hi = 0;
    for (std::size_t k = 0; k < t.rows; ++k) {
      ASSERT_EQ(t["mode"][k], 2) << "row " << k << " not ENGAGED";
      for (int i = 1; i <= 6; ++i) {
        const double m = t["m" + std::to_string(i)][k];
        ASSERT_GE(m, 0.722);
        ASSERT_LE(m, 1.042);
        ASSERT_NEAR(m, t["l" + std::to_string(i)][k], within) << intensity << " row " << k;
        lo = std::min(lo, m), hi = std::max(hi, m);
      }
    }
    if (intensity > 1) {
      EXPECT_LT(lo, 0.76) << "the five-fold roll did not reach the soft zone";
      EXPECT_GT(hi, 1.02) << "the five-fold roll did not reach the soft zone";
    }
  }
  std::remove(out.c_str());
  EXPECT_EQ(run_command(kOffline + " --scenario yaw-ramp --params " + washout_config("CW") +
                        " --base --output " + out)
                .exit_code,
            2)
      << "--base needs a geometry";
  const auto rate =
      run_command(kOffline + " --scenario yaw-ramp --params " + washout_config("CW") +
                  " --geometry " + kGeometry + " --base --base-rate 700 --output " + out);
  EXPECT_EQ(rate.exit_code, 2) << rate.output;
  EXPECT_NE(rate.output.find("--base-rate"), std::string::npos) << rate.output;
}

TEST(OfflineRunnerGeometry, WorkspacePrintsTheReachOfEachAxis) {
  const auto r = run_command(kOffline + " --geometry " + kGeometry + " --workspace");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("surge  +0.249 / -0.274 m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("yaw    +24.124 / -24.124 deg"), std::string::npos) << r.output;
  EXPECT_EQ(run_command(kOffline + " --workspace").exit_code, 2);
}

TEST(OfflineRunnerGeometry, BadGeometryNamesFileLineAndField) {
  const std::string bad = temp_path("geo") + ".yaml";
  {
    std::ofstream f(bad);
    std::ifstream src(kGeometry);
    std::string line;
    while (std::getline(src, line)) f << (line == "  damping: 0.9" ? "  damping: 0" : line) << "\n";
  }
  const auto r = run_command(kOffline + " --geometry " + bad + " --workspace");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(bad + ":40: servo.damping: must be in (0, 5] (dimensionless)"),
            std::string::npos)
      << r.output;
  std::remove(bad.c_str());
}

}  // namespace
}  // namespace motioncue::test
