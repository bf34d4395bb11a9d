// The suite on three "computers": network namespaces joined by a bridge (in a fourth), each
// with a private /dev/shm shared by its own processes only, so that nothing between computers
// goes through shared memory. host: flight and supervisor; motion: washout, actuators, platform;
// instructor: the recorder. With multicast; with multicast off, through --peers and through
// --discovery-server; and, with multicast off and neither, the silence that those options cure.
// Needs root (ip netns); says so and skips elsewhere. Only addresses inside the namespaces this
// test creates (198.18.7.0/24, the range RFC 2544 sets aside for tests) are ever used.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "config_files.hpp"
#include "csv_table.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

const std::string kConfigs = MOTIONCUE_CONFIG_DIR;

// The namespaces and the bridge, removed again whatever happens.
class Computers {
 public:
  static constexpr const char* kAddress[3] = {"198.18.7.1", "198.18.7.2", "198.18.7.3"};
  static constexpr const char* kRole[3] = {"host", "motion", "instructor"};

  explicit Computers(bool multicast) : tag_(std::to_string(::getpid() % 100000)) {
    // Without multicast: the switch floods no multicast to any port (and does no snooping that
    // would forward it to listeners). Switching multicast off on the interfaces is not enough:
    // Fast DDS sends on the interface it names, and the kernel lets it.
    ok_ = sh("ip netns add " + ns("sw")) &&
          sh("ip -n " + ns("sw") + " link add br0 type bridge" +
             (multicast ? "" : " mcast_snooping 0")) &&
          sh("ip -n " + ns("sw") + " link set br0 up");
    for (int c = 0; c < 3 && ok_; ++c) {
      const std::string n = ns(kRole[c]), v = "mc" + tag_ + "v" + std::to_string(c),
                        p = "mc" + tag_ + "p" + std::to_string(c);
      ok_ =
          sh("ip netns add " + n) &&
          sh("ip link add " + v + " netns " + n + " type veth peer name " + p + " netns " +
             ns("sw")) &&
          sh("ip -n " + ns("sw") + " link set " + p + " master br0 up") &&
          (multicast || sh("bridge -n " + ns("sw") + " link set dev " + p + " mcast_flood off")) &&
          sh("ip -n " + n + " link set lo up") &&
          sh("ip -n " + n + " addr add " + kAddress[c] + "/24 dev " + v) &&
          sh("ip -n " + n + " link set " + v + " up") &&
          (multicast || sh("ip -n " + n + " link set " + v + " multicast off"));
    }
  }
  ~Computers() {
    for (const char* r : {"host", "motion", "instructor", "sw"}) sh("ip netns del " + ns(r));
  }
  bool ok() const { return ok_; }
  // Computer c's cable to the switch, unplugged (false) or plugged back.
  bool link(int c, bool up) {
    return sh("ip -n " + ns("sw") + " link set mc" + tag_ + "p" + std::to_string(c) +
              (up ? " up" : " down"));
  }
  // A command line that runs `script` on computer c as shell() does, for run_command.
  std::string command(int c, const std::string& script) const {
    std::string line;
    for (const std::string& w : shell(c, script))
      line += (line.empty() ? "" : " ") + ("'" + w + "'");
    return line;
  }
  const std::string& error() const { return error_; }
  std::string ns(const std::string& role) const { return "mc" + tag_ + role; }

  // A shell on computer c, in its own mount namespace with a private /dev/shm, running
  // `script` (its programs are its children: stopped with it).
  std::vector<std::string> shell(int c, const std::string& script) const {
    return {"/usr/sbin/ip",
            "netns",
            "exec",
            ns(kRole[c]),
            "unshare",
            "-m",
            "--propagation",
            "private",
            "/bin/sh",
            "-c",
            "mount -t tmpfs -o size=64m tmpfs /dev/shm && " + script};
  }

 private:
  bool sh(const std::string& cmd) {
    const auto r = run_command(cmd);
    if (r.exit_code != 0 && error_.empty()) error_ = cmd + ": " + r.output;
    return r.exit_code == 0;
  }
  std::string tag_;
  bool ok_ = false;
  std::string error_;
};

#define REQUIRE_ROOT() \
  if (::geteuid() != 0) GTEST_SKIP() << "needs root: network namespaces stand for the computers"

// A service on a computer, as deployed: the loop services real-time (the tests run as root),
// without which a busy CI machine starves them and the base faults.
std::string program(const std::string& svc, const std::string& discovery, const std::string& extra,
                    const std::string& log) {
  const bool loop = svc == "flight" || svc == "washout" || svc == "actuators" || svc == "platform";
  return bin("motioncue-" + svc) + " --transport lan --domain 43 " + discovery + " " +
         (loop ? "--realtime " : "") + extra + " > " + log + " 2>&1";
}

struct Recorded {
  std::size_t motion = 0, pose = 0, command = 0, engaged_states = 0;
};

// Flies the periodic track across the three computers for `seconds`, the recorder on the
// instructor's, and returns what it recorded. With `console`, the console on the instructor's
// computer engages the base (retried while discovery is young) and, at the end, stops it;
// without, the base engages itself (for a network on which nothing is to be seen).
Recorded fly(Suite& s, Computers& pcs, const std::string& discovery, double seconds,
             const std::string& server_script = "", bool console = true, bool park = false) {
  const std::string d = s.dir() + "/";
  const std::string scenario = s.periodic_scenario();
  Child& host = s.start_program(
      pcs.shell(
          0, server_script +
                 program("supervisor", discovery, "--params " + washout_config("AW4G"),
                         d + "supervisor.log") +
                 " & " +
                 program("flight", discovery, "--repeat --scenario " + scenario, d + "flight.log") +
                 " & wait"),
      "host");
  Child& motion = s.start_program(
      pcs.shell(1, program("platform", discovery, console ? "" : "--engage", d + "platform.log") +
                       " & " + program("actuators", discovery, "", d + "actuators.log") + " & " +
                       program("washout", discovery, "--params " + washout_config("AW4G"),
                               d + "washout.log") +
                       " & wait"),
      "motion");
  const std::string console_cmd =
      bin("motioncue-console") + " --transport lan --domain 43 " + discovery + " ";
  // Engaged from the instructor's computer: up to 20 tries (each waits up to 5 s for the
  // platform), then the recording.
  Child& rec = s.start_program(
      pcs.shell(2, (console ? "for i in $(seq 20); do " + console_cmd + "engage && break; done; "
                            : std::string()) +
                       "exec " + bin("motioncue-record") + " --transport lan --domain 43 " +
                       discovery + " --out " + d + "rec --duration " + std::to_string(seconds)),
      "instructor");
  EXPECT_TRUE(rec.wait_exit(std::chrono::seconds(static_cast<int>(seconds) + 60))) << rec.output();
  if (console) {
    const CommandResult stop = run_command(pcs.command(2, console_cmd + "estop"));
    EXPECT_EQ(stop.exit_code, 0) << stop.output;
    EXPECT_NE(stop.output.find("MOTION STOPPED"), std::string::npos) << stop.output;
    if (park) {  // and parked, confirmed by the platform's state across the network
      const CommandResult parked = run_command(pcs.command(2, console_cmd + "park"));
      EXPECT_EQ(parked.exit_code, 0) << parked.output;
    }
    EXPECT_NE(rec.output().find("engaging"), std::string::npos)
        << "the console did not engage the base:\n"
        << rec.output();
  }
  host.kill9();
  motion.kill9();
  Recorded r;
  const Table motion_t = read_table(d + "rec/aircraft_motion.csv");
  const Table pose_t = read_table(d + "rec/platform_pose.csv");
  const Table cmd_t = read_table(d + "rec/actuator_command.csv");
  const Table state_t = read_table(d + "rec/platform_state.csv");
  r.motion = motion_t.rows;
  r.pose = pose_t.rows;
  r.command = cmd_t.rows;
  for (std::size_t i = 0; i < state_t.rows; ++i) r.engaged_states += state_t["mode"][i] == 2;
  return r;
}

// 14 s at 500 Hz, less discovery and start-up; engaged for the last 10 s or so.
constexpr std::size_t kFlowingSamples = 3000, kEngagedStates = 500;

bool flowing(const Recorded& r) {
  return r.motion > kFlowingSamples && r.pose > kFlowingSamples && r.command > kFlowingSamples &&
         r.engaged_states > kEngagedStates;
}

// Three new computers (with or without multicast), the track flown across them for 14 s, and
// what reached the instructor's recorder. `server_script` (of the run's directory) starts before
// the host's services. A run that did not flow while the machine itself stalled is flown again.
void expect_flowing(bool multicast, const std::string& name, const std::string& discovery,
                    const std::function<std::string(const std::string&)>& server_script = {},
                    bool park = false) {
  Recorded r;
  std::string dir;
  run_unless_machine_stalled([&](int run) {
    Computers pcs(multicast);
    if (!pcs.ok()) {
      ADD_FAILURE() << pcs.error();
      return true;
    }
    Suite s(43, name + std::to_string(run));
    dir = s.dir();
    r = fly(s, pcs, discovery, 14, server_script ? server_script(s.dir()) : std::string(), true,
            park);
    return flowing(r);
  });
  EXPECT_GT(r.motion, kFlowingSamples)
      << "aircraft motion did not reach the instructor; logs in " << dir;
  EXPECT_GT(r.pose, kFlowingSamples) << "the washout's poses did not";
  EXPECT_GT(r.command, kFlowingSamples) << "the actuator commands did not";
  EXPECT_GT(r.engaged_states, kEngagedStates) << "the base did not engage and follow";
}

TEST(Computers, TheSuiteRunsAcrossThreeComputersWithMulticast) {
  REQUIRE_ROOT();
  expect_flowing(true, "computers_multicast", "");
}

TEST(Computers, WithoutMulticastNothingFlowsUnlessDiscoveryIsConfigured) {
  REQUIRE_ROOT();
  Computers pcs(false);
  ASSERT_TRUE(pcs.ok()) << pcs.error();
  Suite s(43, "computers_silent");
  const Recorded r = fly(s, pcs, "", 6, "", /*console=*/false);
  EXPECT_EQ(r.motion, 0u) << "multicast was not off: this test would prove nothing";
  EXPECT_EQ(r.engaged_states, 0u);
  // And the services say so, rather than run on talking to nobody.
  std::ifstream f(s.dir() + "/flight.log");
  const std::string flight((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(flight.find("motioncue-flight: cannot see aircraft-motion readers"), std::string::npos)
      << flight;
}

TEST(Computers, WithoutMulticastThePeersOptionConnectsThem) {
  REQUIRE_ROOT();
  const std::string peers = std::string("--peers ") + Computers::kAddress[0] + "," +
                            Computers::kAddress[1] + "," + Computers::kAddress[2];
  expect_flowing(false, "computers_peers", peers);
}

// Secured as deployed, without multicast: every process with DDS Security (each its own role)
// and the site's one --peers-file. Engaged from the instructor's computer, recorded there,
// stopped and parked. (A discovery server cannot be combined with security in Fast DDS 2.9.1.)
TEST(Computers, SecuredWithoutMulticastThePeersFileConnectsThem) {
  REQUIRE_ROOT();
  Suite keys(43, "computers_keys");
  const std::string pki = keys.dir() + "/pki", peers = keys.dir() + "/peers";
  const CommandResult made =
      run_command(std::string(MOTIONCUE_SOURCE_DIR) + "/deploy/security/make-pki.sh " + pki);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  std::ofstream(peers) << "# host, motion, instructor\n"
                       << Computers::kAddress[0] << "\n"
                       << Computers::kAddress[1] << "\n"
                       << Computers::kAddress[2] << "\n";
  expect_flowing(false, "computers_secure", "--security " + pki + " --peers-file " + peers, {},
                 true);
}

TEST(Computers, WithoutMulticastADiscoveryServerConnectsThem) {
  REQUIRE_ROOT();
  const std::string server = std::string(Computers::kAddress[0]) + ":11811";
  expect_flowing(false, "computers_server", "--discovery-server " + server,
                 [](const std::string& dir) {
                   return "fast-discovery-server -i 0 -l " + std::string(Computers::kAddress[0]) +
                          " -p 11811 > " + dir + "/server.log 2>&1 & ";
                 });
}

// The motion computer's cable pulled for 3 s while the base is engaged: the base faults and
// settles; once it is back, the instructor's console (on its own computer) resets the fault,
// engages again and the base follows; its emergency stop, across the network, is obeyed.
TEST(Computers, ALinkCutFaultsTheBaseAndTheInstructorResumesAfterIt) {
  REQUIRE_ROOT();
  Computers pcs(true);
  ASSERT_TRUE(pcs.ok()) << pcs.error();
  Suite s(43, "computers_linkcut");
  const std::string d = s.dir() + "/";
  s.start_program(
      pcs.shell(
          0, program("supervisor", "", "--params " + washout_config("AW4G"), d + "supervisor.log") +
                 " & " +
                 program("flight", "", "--repeat --scenario " + s.periodic_scenario(),
                         d + "flight.log") +
                 " & wait"),
      "host");
  s.start_program(pcs.shell(1, program("platform", "", "", d + "platform.log") + " & " +
                                   program("actuators", "", "", d + "actuators.log") + " & " +
                                   program("washout", "", "--params " + washout_config("AW4G"),
                                           d + "washout.log") +
                                   " & wait"),
                  "motion");
  const auto console = [&](const std::string& words) {
    return run_command(
        pcs.command(2, bin("motioncue-console") + " --transport lan --domain 43 " + words));
  };
  const auto status_shows = [&](const std::string& text, int seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    std::string line;
    do {
      line = console("status").output;
      if (line.find(text) != std::string::npos) return std::string();
    } while (std::chrono::steady_clock::now() < end);
    return "never '" + text + "'; last: " + line;
  };

  // The chain flowing (the platform has seen the actuators), then engaged from the instructor's.
  ASSERT_EQ(status_shows("parameters in effect", 60), "");
  const CommandResult engage = console("engage");
  ASSERT_EQ(engage.exit_code, 0) << engage.output;
  ASSERT_EQ(status_shows("MOTION ENGAGED", 30), "");

  ASSERT_TRUE(pcs.link(1, false)) << pcs.error();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the cut itself
  ASSERT_TRUE(pcs.link(1, true)) << pcs.error();
  EXPECT_EQ(status_shows("MOTION FAULT (actuator commands stopped)", 30), "")
      << "the base did not fault on the cut";
  // Settled to park before the fault can be reset.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  CommandResult reset;
  do {
    reset = console("reset");
  } while (reset.exit_code != 0 && std::chrono::steady_clock::now() < end);
  ASSERT_EQ(reset.exit_code, 0) << reset.output;
  const CommandResult again = console("engage");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  ASSERT_EQ(status_shows("MOTION ENGAGED", 30), "") << "did not resume";
  std::this_thread::sleep_for(std::chrono::seconds(2));  // following: no new fault
  EXPECT_EQ(status_shows("MOTION ENGAGED", 1), "") << "faulted again after resuming";

  const CommandResult stop = console("estop");
  EXPECT_EQ(stop.exit_code, 0) << stop.output;
  EXPECT_NE(stop.output.find("MOTION STOPPED"), std::string::npos) << stop.output;
}

// motioncue-bench across two computers: the chain on the motion computer, the bench (the flight
// model) on the host, the round trip timed on the host's clock alone. (A figure, not a bound:
// the test asserts only that it was measured on most samples.)
TEST(Computers, TheBenchMeasuresASplitDeploymentByItsRoundTrip) {
  REQUIRE_ROOT();
  Computers pcs(true);
  ASSERT_TRUE(pcs.ok()) << pcs.error();
  Suite s(43, "computers_bench");
  const std::string d = s.dir() + "/";
  s.start_program(
      pcs.shell(1, program("platform", "", "--engage --state-rate 1000", d + "platform.log") +
                       " & " + program("actuators", "", "", d + "actuators.log") + " & " +
                       program("washout", "", "", d + "washout.log") + " & wait"),
      "motion");
  const CommandResult r = run_command(
      pcs.command(0, bin("motioncue-bench") + " --remote --domain 43 --seconds 6 --rate 500"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  unsigned long samples = 0, seen = 0;
  const auto at = r.output.find("best-effort streams: ");
  ASSERT_NE(at, std::string::npos) << r.output;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at, "best-effort streams: %lu samples at 500 Hz, %lu",
                        &samples, &seen),
            2)
      << r.output;
  EXPECT_EQ(samples, 3000u);
  EXPECT_GT(seen, 2700u) << r.output;
  EXPECT_NE(r.output.find("round trip p50"), std::string::npos) << r.output;
  std::printf("%s", r.output.c_str());  // the figure, in the test log
  EXPECT_EQ(r.output.find("  latency"), std::string::npos) << "no one-way figure across clocks";
}

}  // namespace
}  // namespace motioncue::test
