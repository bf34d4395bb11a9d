// --check validates everything a service would load at its start, with the same loaders: a file
// that the service refuses at start, --check refuses too (exit 1, naming file, line and field),
// whether the path is given on the command line or by --config. And error messages quote at most
// 40 bytes of what they read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "run_command.hpp"

namespace motioncue::test {
namespace {

const std::string kConfigs = MOTIONCUE_CONFIG_DIR;

class Check : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/motioncue_check_" + std::to_string(::getpid());
    run_command("rm -rf " + dir_ + " && mkdir -p " + dir_);
  }
  void TearDown() override { run_command("rm -rf " + dir_); }

  // A copy of a shipped file with the line starting `key:` replaced by `line`.
  std::string variant(const std::string& shipped, const std::string& key, const std::string& line,
                      const std::string& name) {
    std::ifstream in(kConfigs + "/" + shipped);
    std::ostringstream out;
    std::string l;
    bool replaced = false;
    while (std::getline(in, l)) {
      const std::size_t indent = l.find_first_not_of(' ');
      if (!replaced && indent != std::string::npos &&
          l.compare(indent, key.size() + 1, key + ":") == 0)
        l = l.substr(0, indent) + line, replaced = true;
      out << l << "\n";
    }
    EXPECT_TRUE(replaced) << key << " not in " << shipped;
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << out.str();
    return path;
  }
  std::string file(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  // Runs `motioncue-SERVICE OPTION PATH --check`, and the same through --config; both must exit 1
  // naming `expect` (FILE:LINE: field).
  void refused(const std::string& service, const std::string& option, const std::string& path,
               const std::string& expect) {
    const std::string exe = bin("motioncue-" + service);
    const CommandResult direct = run_command(exe + " " + option + " " + path + " --check");
    EXPECT_EQ(direct.exit_code, 1)
        << service << " " << option << " " << path << ": " << direct.output;
    EXPECT_TRUE(std::regex_search(direct.output, std::regex(expect)))
        << expect << " not in: " << direct.output;
    const std::string cfg = file(service + "_config.yaml", option.substr(2) + ": " + path + "\n");
    const CommandResult via = run_command(exe + " --config " + cfg + " --check");
    EXPECT_EQ(via.exit_code, 1) << "through --config: " << via.output;
    EXPECT_TRUE(std::regex_search(via.output, std::regex(expect)))
        << expect << " not in: " << via.output;
  }
  std::string dir_;
};

TEST_F(Check, TheShippedFilesPass) {
  for (const char* svc :
       {"platform", "flight", "flightgear", "washout", "actuators", "supervisor"}) {
    const CommandResult r = run_command(bin(std::string("motioncue-") + svc) + " --check");
    EXPECT_EQ(r.exit_code, 0) << svc << ": " << r.output;
    EXPECT_NE(r.output.find("options valid"), std::string::npos) << r.output;
  }
  const CommandResult p = run_command(bin("motioncue-supervisor") + " --pilot classical --check");
  EXPECT_EQ(p.exit_code, 0) << p.output;
}

TEST_F(Check, RefusesTheGeometriesThePlatformRefusesAtStart) {
  const std::string g = "platform/default.yaml";
  refused("platform", "--geometry", variant(g, "bandwidth_hz", "bandwidth_hz: 1e9", "bw.yaml"),
          "bw.yaml:[0-9]+: .*bandwidth_hz");
  refused("platform", "--geometry",
          variant(g, "command_timeout_s", "command_timeout_s: 1e9", "timeout.yaml"),
          "timeout.yaml:[0-9]+: .*command_timeout_s");
  refused("platform", "--geometry",
          variant(g, "command_timeout_s", "command_timeout_s: 0.05\ncommand_timeout_s: 0.05",
                  "dup.yaml"),
          "dup.yaml:[0-9]+: .*command_timeout_s.*duplicate key");
  // The actuators and the washout read the same geometry with the same loader.
  refused("actuators", "--geometry", dir_ + "/bw.yaml", "bw.yaml:[0-9]+: .*bandwidth_hz");
  refused("washout", "--geometry", dir_ + "/bw.yaml", "bw.yaml:[0-9]+: .*bandwidth_hz");
}

TEST_F(Check, RefusesTheScenariosTheFlightModelRefusesAtStart) {
  const std::string sc = "scenarios/touch-and-go.yaml";
  refused("flight", "--scenario", variant(sc, "approach_s", "approach_s: 1e12", "long.yaml"),
          "long.yaml:[0-9]+: .*approach_s");
  refused("flight", "--scenario", variant(sc, "approach_s", "approach_s: -5", "negative.yaml"),
          "negative.yaml:[0-9]+: .*approach_s");
  refused("flight", "--scenario", variant(sc, "approach_s", "approach_s: 2e5", "past.yaml"),
          "past.yaml:[0-9]+: .*approach_s");
  refused("flight", "--scenario",
          variant(sc, "turbulence",
                  "turbulence: {intensity_mps: 1e300, altitude_m: 60, airspeed_mps: 72, seed: 7}",
                  "rough.yaml"),
          "rough.yaml:[0-9]+: .*intensity_mps");
  refused("flight", "--scenario",
          variant(sc, "turbulence",
                  "turbulence: {intensity_mps: .nan, altitude_m: 60, airspeed_mps: 72, seed: 7}",
                  "nan.yaml"),
          "nan.yaml:[0-9]+: .*intensity_mps");
}

TEST_F(Check, RefusesTheSetsAndSchedulesTheWashoutAndSupervisorRefuseAtStart) {
  const std::string bad = file("empty.yaml", "configuration: X\n");
  refused("washout", "--params", bad, "empty.yaml:[0-9]+: ");
  refused("supervisor", "--params", bad, "empty.yaml:[0-9]+: ");
  refused("supervisor", "--schedule", file("sched.yaml", "rules: 5\n"), "sched.yaml:[0-9]+: ");
}

TEST_F(Check, RefusesABadQosFileAndASecurityDirectoryWithoutTheRolesFiles) {
  const CommandResult q =
      run_command(bin("motioncue-platform") + " --qos " + file("bad.xml", "<dds><") + " --check");
  EXPECT_EQ(q.exit_code, 1) << q.output;
  EXPECT_NE(q.output.find("bad.xml: cannot load the QoS profiles"), std::string::npos) << q.output;
  const CommandResult s =
      run_command(bin("motioncue-platform") + " --security " + dir_ + " --check");
  EXPECT_EQ(s.exit_code, 1) << s.output;
  EXPECT_NE(s.output.find(dir_), std::string::npos) << s.output;
}

// A --config file that is no configuration: its unknown key is quoted in part, never whole, and
// it is bad configuration (exit 1), not bad usage.
TEST_F(Check, ABadConfigFileExitsOneAndQuotesAtMostFortyBytes) {
  const std::string secret = "root:$6$saltsaltsalt$hashhashhashhashhashhashhash:19000:0:99999:7:::";
  const std::string cfg = file("shadow", secret + "\n");
  const CommandResult r = run_command(bin("motioncue-platform") + " --config " + cfg + " --check");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(r.output.find(secret), std::string::npos) << "quoted whole: " << r.output;
  EXPECT_NE(r.output.find("shadow:1: '" + secret.substr(0, 40) + "...' ("), std::string::npos)
      << r.output;
  const std::string value(53, 'v');
  const CommandResult v = run_command(bin("motioncue-platform") + " --config " +
                                      file("rate.yaml", "rate: " + value + "\n") + " --check");
  EXPECT_EQ(v.exit_code, 1) << v.output;
  EXPECT_EQ(v.output.find(value), std::string::npos) << "quoted whole: " << v.output;
  EXPECT_NE(v.output.find("rate.yaml:1: rate: '" + value.substr(0, 40) + "...' (53 bytes)"),
            std::string::npos)
      << v.output;
  // A bad value on the command line is bad usage.
  EXPECT_EQ(run_command(bin("motioncue-platform") + " --rate 5 --check").exit_code, 2);
  // A value out of range from the file is bad configuration, named by file and line.
  const CommandResult o = run_command(bin("motioncue-platform") + " --config " +
                                      file("slow.yaml", "rate: 5\n") + " --check");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("slow.yaml:1: rate: must be in [100, 10000] Hz"), std::string::npos)
      << o.output;
}

// Fast DDS 2.9.1 has no secure discovery server: a secured client of one aborts on an assertion.
// Every executable refuses the combination before it makes a participant, naming --peers.
TEST_F(Check, EveryExecutableRefusesADiscoveryServerWithSecurity) {
  const std::string opts =
      " --transport lan --discovery-server 127.0.0.1:11811 --security " + dir_ + " ";
  for (const char* exe : {"flight", "flightgear", "washout", "actuators", "platform", "supervisor",
                          "record", "console", "suite", "bench"}) {
    for (const char* how : {"--check", ""}) {
      const CommandResult r =
          run_command("timeout 20 " + bin(std::string("motioncue-") + exe) + opts + how);
      EXPECT_EQ(r.exit_code, 2) << exe << " " << how << ": " << r.output;
      EXPECT_NE(r.output.find("cannot be used with --security"), std::string::npos)
          << exe << ": " << r.output;
      EXPECT_NE(r.output.find("--peers"), std::string::npos) << exe << ": " << r.output;
      EXPECT_EQ(r.output.find("Assertion"), std::string::npos) << exe << ": " << r.output;
    }
  }
  // From --config's file it is bad configuration (exit 1), named by file and line.
  const std::string cfg = file(
      "secure.yaml", "transport: lan\ndiscovery-server: 127.0.0.1:11811\nsecurity: " + dir_ + "\n");
  const CommandResult r = run_command(bin("motioncue-platform") + " --config " + cfg + " --check");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("secure.yaml:2: discovery-server: cannot be used with --security"),
            std::string::npos)
      << r.output;
}

// A deployment can require security: with --require-security (or its YAML key), or with
// MOTIONCUE_REQUIRE_SECURITY=1 (the systemd unit's default), every executable without --security
// refuses to start, at --check and at start alike; =0 lets it run unsecured.
TEST_F(Check, EveryExecutableRefusesToRunUnsecuredWhereSecurityIsRequired) {
  for (const char* exe : {"flight", "flightgear", "washout", "actuators", "platform", "supervisor",
                          "record", "console", "suite", "bench"}) {
    for (const char* how : {" --require-security --check", " --require-security"}) {
      const CommandResult r = run_command("timeout 20 " + bin(std::string("motioncue-") + exe) +
                                          " --domain 99" + std::string(how));
      EXPECT_EQ(r.exit_code, 2) << exe << how << ": " << r.output;
      EXPECT_NE(r.output.find("security is required here"), std::string::npos)
          << exe << how << ": " << r.output;
    }
  }
  const std::string platform = bin("motioncue-platform") + " --domain 99 --check";
  const CommandResult env = run_command("MOTIONCUE_REQUIRE_SECURITY=1 " + platform);
  EXPECT_EQ(env.exit_code, 2) << env.output;
  EXPECT_NE(env.output.find("MOTIONCUE_REQUIRE_SECURITY=1, the unit's default"), std::string::npos)
      << env.output;
  EXPECT_EQ(run_command("MOTIONCUE_REQUIRE_SECURITY=0 " + platform).exit_code, 0);
  const std::string cfg = file("required.yaml", "require-security: true\n");
  EXPECT_EQ(run_command(bin("motioncue-platform") + " --config " + cfg + " --check").exit_code, 2);
}

// A site's one list of computers: --peers-file, an address a line with comments; a bad line is
// named by file and line (bad configuration: exit 1), and the list is for --transport lan.
TEST_F(Check, APeersFileIsReadAndABadLineIsNamed) {
  const std::string good =
      file("peers", "# the simulator's computers\n192.168.10.1\n\n  192.168.10.2  # motion\n");
  const std::string exe = bin("motioncue-platform") + " --transport lan --peers-file ";
  const CommandResult ok = run_command(exe + good + " --check");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const std::string bad = file("bad-peers", "192.168.10.1\nmotion-computer\n");
  const CommandResult r = run_command(exe + bad + " --check");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("bad-peers:2: 'motion-computer' is not an IPv4 address"),
            std::string::npos)
      << r.output;
  const CommandResult empty = run_command(exe + file("no-peers", "# none yet\n") + " --check");
  EXPECT_EQ(empty.exit_code, 1) << empty.output;
  EXPECT_EQ(run_command(bin("motioncue-platform") + " --peers-file " + good + " --check").exit_code,
            2)
      << "a peers file is for --transport lan";
}

}  // namespace
}  // namespace motioncue::test
