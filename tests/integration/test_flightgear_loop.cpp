// FlightGear in the loop, on loopback: a recording of real fgfs datagrams (tests/data/flightgear,
// captured here from fgfs 2020.3 flying the c172p in the air, with their timing) replayed into
// the bridge with the whole chain. Every stage gets samples, the base follows, a replayed stall
// fades the cues to rest and the base settles engaged, the flight comes back without a new
// engage, and the base parks at the end; nothing leaves its limits.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "motioncue/math/frames.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

std::string replay_tool() {
  return std::string(MOTIONCUE_SOURCE_DIR) + "/services/flightgear/fg_replay.py";
}
std::string recording() {
  return std::string(MOTIONCUE_SOURCE_DIR) + "/tests/data/flightgear/c172p-in-air-60hz.fgrec";
}

// What the test sees of the chain, on the readers' threads.
struct Watch {
  explicit Watch(int domain)
      : part(test_participant(domain, "fg-watch")),
        motion(part, bus::topic::kAircraftMotion, part.stream_profile(),
               [this](const msg::AircraftMotion& m) { on_motion(m); }),
        state(part, bus::topic::kPlatformState, part.stream_profile(),
              [this](const msg::PlatformState& s) { on_state(s); }),
        phase(part, bus::topic::kFlightPhase, "state",
              [this](const msg::FlightPhase& p) { on_phase(p); }),
        cmd(part, bus::topic::kMotionCommand, "command") {}

  void on_motion(const msg::AircraftMotion& m) {
    ++motions;
    const bool rest = m.specific_force()[0] == 0 && m.specific_force()[1] == 0 &&
                      m.specific_force()[2] == -kGravity && m.body_rate()[0] == 0 &&
                      m.body_rate()[1] == 0 && m.body_rate()[2] == 0;
    if (stalled && rest) rest_in_stall = true;
    if (!rest && rest_in_stall && !stalled) moving_after_stall = true;
    if (!std::isfinite(m.specific_force()[0] + m.specific_force()[1] + m.specific_force()[2]))
      non_finite = true;
  }
  void on_state(const msg::PlatformState& s) {
    std::lock_guard<std::mutex> lk(mu);
    mode = s.mode();
    if (s.mode() == msg::PlatformMode::ENGAGED && s.commands_received() > 0) {
      for (int i = 0; i < 6; ++i) {
        lo[i] = std::min(lo[i], s.measured()[i]);
        hi[i] = std::max(hi[i], s.measured()[i]);
      }
      if (stalled) engaged_in_stall = true;
    }
    faults = s.faults();
    clips = s.setpoint_clips();
  }
  void on_phase(const msg::FlightPhase& p) {
    const std::string sc = p.scenario();
    if (sc == "flightgear (stalled)") stalled = true, stalls_seen = true;
    if (sc == "flightgear (live)") stalled = false, live_seen = true;
  }
  msg::PlatformMode mode_now() {
    std::lock_guard<std::mutex> lk(mu);
    return mode;
  }
  bool wait_mode(msg::PlatformMode want, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (mode_now() != want && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return mode_now() == want;
  }
  void park() {
    msg::MotionCommand c;
    c.id(1);
    c.kind(msg::MotionCommandKind::PARK);
    c.source("test");
    cmd.write(c);
  }

  bus::Participant part;
  std::atomic<unsigned long long> motions{0};
  std::atomic<bool> stalled{false}, stalls_seen{false}, live_seen{false}, rest_in_stall{false},
      moving_after_stall{false}, engaged_in_stall{false}, non_finite{false};
  std::mutex mu;
  msg::PlatformMode mode = msg::PlatformMode::PARKED;
  std::array<double, 6> lo{{1e9, 1e9, 1e9, 1e9, 1e9, 1e9}},
      hi{{-1e9, -1e9, -1e9, -1e9, -1e9, -1e9}};
  unsigned long long faults = 0, clips = 0;
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state;
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phase;
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> cmd;
};

// The base's largest excursion over the flight, in any actuator (m).
double moved(Watch& w) {
  std::lock_guard<std::mutex> lk(w.mu);
  double m = 0;
  for (int i = 0; i < 6; ++i) m = std::max(m, w.hi[i] - w.lo[i]);
  return m;
}

// The flight is a timed run: one that faulted the base while the machine itself stalled past
// the base's watchdog (MachineStallWatch) is flown again, as the load tests' runs are (seen
// once at a ctest -j2 run's start, beside fgfs loading: 'servo loop stalled', 60 overruns).
TEST(FlightGear, ARecordedFlightDrivesTheChainAndAStallSettlesTheBase) {
  constexpr int kDomain = 76;
  const std::string port = std::to_string(6000 + 10 * kDomain);
  std::unique_ptr<Watch> w;
  std::string bridge_log;
  bool parked = false;
  const auto stall = run_unless_machine_stalled([&](int run) {
    Suite s(kDomain, "fg_replay" + std::to_string(run));
    w = std::make_unique<Watch>(kDomain);
    s.start_ready("supervisor", {"--params", washout_config("AW4G")});
    s.start_ready("platform", {"--engage"});
    s.start_ready("actuators", {});
    s.start_ready("washout", {"--params", washout_config("AW4G")});
    Child& bridge = s.start_ready("flightgear", {"--listen", "127.0.0.1:" + port});
    if (!w->wait_mode(msg::PlatformMode::ENGAGED, std::chrono::seconds(40))) {
      ADD_FAILURE() << "the base did not engage on the bridge's rest cues";
      return true;
    }
    // 4 s of FlightGear loading (sim time standing), then flight; a 3 s stall 12 s in.
    const CommandResult r =
        run_command("python3 " + replay_tool() + " " + recording() + " 127.0.0.1:" + port +
                    " --seconds 20 --stall-at 12 --stall-for 3");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    w->park();
    parked = w->wait_mode(msg::PlatformMode::PARKED, std::chrono::seconds(20));
    bridge.stop();
    bridge_log = bridge.output();
    std::lock_guard<std::mutex> lk(w->mu);
    return w->faults == 0;
  });
  std::printf("the machine itself at most %lld ms late\n", static_cast<long long>(stall.count()));
  EXPECT_TRUE(w->live_seen) << bridge_log;
  EXPECT_TRUE(w->stalls_seen) << bridge_log;
  EXPECT_TRUE(w->rest_in_stall) << "the cues did not reach rest in the stall";
  EXPECT_TRUE(w->engaged_in_stall) << "the base did not stay engaged through the stall";
  EXPECT_TRUE(w->moving_after_stall) << "the flight did not come back after the stall";
  EXPECT_FALSE(w->non_finite);
  EXPECT_GT(w->motions.load(), 8000u) << "the bridge publishes at the loop rate";
  {
    std::lock_guard<std::mutex> lk(w->mu);
    EXPECT_EQ(w->faults, 0u);
    EXPECT_EQ(w->clips, 0u) << "the base left its stroke";
  }
  EXPECT_GT(moved(*w), 0.005) << "the base did not follow FlightGear's motion";
  EXPECT_TRUE(parked);
  EXPECT_NE(bridge_log.find("datagrams taken "), std::string::npos) << bridge_log;
  EXPECT_NE(bridge_log.find("refused 0 "), std::string::npos) << bridge_log;
}

// Bad datagrams at the bridge (every size, random bytes, a wrong version): each refused and
// counted, one line a kind (the 1st, 2nd, 4th, ...), and the stream it publishes stays finite.
TEST(FlightGear, AFloodOfBadDatagramsIsRefusedAndCounted) {
  constexpr int kDomain = 77;
  const std::string port = std::to_string(6000 + 10 * kDomain);
  Suite s(kDomain, "fg_flood");
  Watch w(kDomain);
  Child& bridge = s.start_ready("flightgear", {"--listen", "127.0.0.1:" + port});
  const std::string flood =
      "import os, socket, struct, random\n"
      "s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)\n"
      "random.seed(5)\n"
      "for k in range(3000):\n"
      "    n = random.choice([0, 1, 131, 132, 133, 1000, 65507])\n"
      "    d = bytearray(os.urandom(n))\n"
      "    if n == 132 and k % 2: d[-4:] = struct.pack('>I', 0x4d430002)\n"
      "    s.sendto(bytes(d), ('127.0.0.1', " +
      port + "))\n";
  std::ofstream(s.dir() + "/flood.py") << flood;
  ASSERT_EQ(run_command("python3 " + s.dir() + "/flood.py").exit_code, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  bridge.stop();
  const std::string out = bridge.output();
  EXPECT_NE(out.find("datagram refused (length; 1 so far"), std::string::npos) << out;
  EXPECT_NE(out.find("datagram refused (version; 1 so far"), std::string::npos) << out;
  EXPECT_EQ(out.find("datagram refused (length; 3 so far"), std::string::npos) << "not a flood";
  EXPECT_NE(out.find("refused "), std::string::npos) << out;
  EXPECT_FALSE(w.non_finite);
}

}  // namespace
}  // namespace motioncue::test
