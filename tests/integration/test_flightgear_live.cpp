// A real FlightGear flight through the whole chain (fgfs 2020.3, headless under Xvfb with its
// drawing off, the c172p in the air with a little aileron: it rolls and climbs). FlightGear sends
// motioncue's protocol to the bridge and, through a second generic output, writes the same
// properties to a file of its own. The test then checks:
//  - the bridge's AircraftMotion, back in FlightGear's units, matches FlightGear's own log at the
//    same sim times (source_time_s) within the resampling's stated error: between the values the
//    log has within one frame interval of that time;
//  - the instructor's FREEZE and RESUME pause and resume FlightGear itself (its property server),
//    are answered once FlightGear shows them, and fade the cues to rest and back;
//  - the base follows and never leaves its limits; every stall fgfs makes fades to rest;
//  - it says what packet rate fgfs reached.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "motioncue/flightgear/protocol.hpp"
#include "motioncue/math/frames.hpp"
#include "motioncue/service/convert.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

constexpr double kFoot = 0.3048;

struct Seen {
  double t, source_t;  // the stream's time, FlightGear's
  Vec3 f, w;
  bool rest;  // exactly the rest cues
};
struct PhaseSeen {
  double t;  // the stream's time of the tick it was published in (its header's)
  std::string scenario;
};

// The chain as the test sees it, on the readers' threads.
struct Watch {
  explicit Watch(int domain)
      : part(test_participant(domain, "fg-live-watch")),
        motion(part, bus::topic::kAircraftMotion, part.stream_profile(),
               [this](const msg::AircraftMotion& m) { on_motion(m); }),
        state(part, bus::topic::kPlatformState, part.stream_profile(),
              [this](const msg::PlatformState& s) { on_state(s); }),
        phase(part, bus::topic::kFlightPhase, "state",
              [this](const msg::FlightPhase& p) { on_phase(p); }),
        commands(part, bus::topic::kFlightCommand, "command"),
        motion_commands(part, bus::topic::kMotionCommand, "command") {}

  static bool at_rest(const msg::AircraftMotion& m) {
    return m.specific_force()[0] == 0 && m.specific_force()[1] == 0 &&
           m.specific_force()[2] == -kGravity && m.body_rate()[0] == 0 && m.body_rate()[1] == 0 &&
           m.body_rate()[2] == 0;
  }
  void on_motion(const msg::AircraftMotion& m) {
    std::lock_guard<std::mutex> lk(mu);
    seen.push_back({m.header().sample_time_s(), m.source_time_s(),
                    Vec3(m.specific_force()[0], m.specific_force()[1], m.specific_force()[2]),
                    Vec3(m.body_rate()[0], m.body_rate()[1], m.body_rate()[2]), at_rest(m)});
  }
  void on_state(const msg::PlatformState& s) {
    std::lock_guard<std::mutex> lk(mu);
    if (s.mode() == msg::PlatformMode::ENGAGED && s.commands_received() > 0)
      for (int i = 0; i < 6; ++i) {
        lo[i] = std::min(lo[i], s.measured()[i]);
        hi[i] = std::max(hi[i], s.measured()[i]);
      }
    mode = s.mode();
    faults = s.faults();
    clips = s.setpoint_clips();
  }
  void on_phase(const msg::FlightPhase& p) {
    std::lock_guard<std::mutex> lk(mu);
    const std::string sc = p.scenario();
    if (phases.empty() || phases.back().scenario != sc) {
      phases.push_back({p.header().sample_time_s(), sc});
      if (sc == "flightgear (stalled)") ++stalls;
    }
    live = sc == "flightgear (live)";
    frozen = p.frozen();
    ack = p.ack();
  }
  // The state the bridge was in at stream time t, and since when.
  const PhaseSeen* phase_at(double t) const {
    const PhaseSeen* found = nullptr;
    for (const auto& ph : phases)
      if (ph.t <= t) found = &ph;
    return found;
  }
  template <typename P>
  bool wait(P pred, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      {
        std::lock_guard<std::mutex> lk(mu);
        if (pred()) return true;
      }
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  void command(unsigned long long id, msg::FlightCommandKind kind) {
    wait([this] { return commands.matched() > 0; }, std::chrono::seconds(10));
    msg::FlightCommand c;
    c.id(id);
    c.kind(kind);
    c.source("test");
    commands.write(c);
  }

  bus::Participant part;
  std::mutex mu;
  std::vector<Seen> seen;
  std::vector<PhaseSeen> phases;
  bool live = false, frozen = false;
  int stalls = 0;
  msg::Ack ack;
  msg::PlatformMode mode = msg::PlatformMode::PARKED;
  std::array<double, 6> lo{{1e9, 1e9, 1e9, 1e9, 1e9, 1e9}},
      hi{{-1e9, -1e9, -1e9, -1e9, -1e9, -1e9}};
  unsigned long long faults = 0, clips = 0;
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state;
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phase;
  bus::Writer<msg::FlightCommand, msg::FlightCommandPubSubType> commands;
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> motion_commands;
};

// FlightGear's own log: its second generic output, 132-byte records of the same protocol.
std::vector<flightgear::Packet> read_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  std::vector<flightgear::Packet> out;
  for (std::size_t at = 0; at + flightgear::kDatagramBytes <= bytes.size();
       at += flightgear::kDatagramBytes) {
    flightgear::Packet p;
    if (flightgear::decode(bytes.data() + at, flightgear::kDatagramBytes, p) ==
        flightgear::Refusal::kNone)
      out.push_back(p);
  }
  return out;
}

TEST(FlightGearLive, ARealFlightMatchesFlightGearsOwnLogAndTheInstructorPausesIt) {
  const std::string protocol = "/usr/share/games/flightgear/Protocol/motioncue.xml";
  ASSERT_EQ(::access("/usr/games/fgfs", X_OK), 0)
      << "FlightGear is not installed: run deploy/install-flightgear.sh (deploy/run-tests.sh does)";
  ASSERT_EQ(run_command("cmp " + protocol + " " + MOTIONCUE_CONFIG_DIR "/flightgear/motioncue.xml")
                .exit_code,
            0)
      << "fgfs has another protocol file: run deploy/install-flightgear.sh";
  constexpr int kDomain = 78;
  const int port = 6000 + 10 * kDomain, props = port + 1;
  Suite s(kDomain, "fg_live");
  Watch w(kDomain);
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  s.start_ready("platform", {"--engage"});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  Child& bridge = s.start_ready("flightgear", {"--listen", "127.0.0.1:" + std::to_string(port),
                                               "--fg-props", "127.0.0.1:" + std::to_string(props)});
  const std::string log = s.dir() + "/fgfs-own-log.bin";
  std::vector<std::string> fg{
      "/usr/bin/dbus-run-session",
      "--",
      "xvfb-run",
      "-a",
      "-s",
      "-screen 0 800x600x24",
      "/usr/games/fgfs",
      "--aircraft=c172p",
      "--airport=KSFO",
      "--in-air",
      "--altitude=3000",
      "--vc=100",
      "--disable-sound",
      "--disable-terrasync",
      "--disable-ai-models",
      "--geometry=320x240",
      "--prop:/controls/flight/aileron=0.05",
      "--prop:/controls/engines/engine/throttle=0.8",
      "--generic=socket,out,120,127.0.0.1," + std::to_string(port) + ",udp,motioncue",
      "--generic=file,out,120," + log + ",motioncue",
      "--props=" + std::to_string(props)};
  for (const char* m : {"terrain", "models", "aircraft", "clouds"})
    fg.push_back(std::string("--prop:/sim/rendering/draw-mask/") + m + "=false");
  MachineStallWatch machine;  // a stall of the machine itself faults the base: not the bridge's
  Child& fgfs = s.start_program(fg, "fgfs");
  ASSERT_TRUE(w.wait([&] { return w.live; }, std::chrono::seconds(150)))
      << "FlightGear never flew:\n"
      << fgfs.output().substr(0, 4000) << bridge.output();
  std::this_thread::sleep_for(std::chrono::seconds(20));

  // The instructor's freeze pauses FlightGear; answered once FlightGear's frames show it.
  w.command(1, msg::FlightCommandKind::FREEZE);
  EXPECT_TRUE(w.wait([&] { return w.ack.id() == 1; }, std::chrono::seconds(10)));
  EXPECT_TRUE(w.ack.accepted()) << service::text_of(w.ack.reason());
  EXPECT_TRUE(w.wait([&] { return w.frozen; }, std::chrono::seconds(5)))
      << "FlightGear did not pause";
  std::this_thread::sleep_for(std::chrono::seconds(3));
  w.command(2, msg::FlightCommandKind::RESUME);
  EXPECT_TRUE(w.wait([&] { return w.ack.id() == 2 && w.ack.accepted(); }, std::chrono::seconds(10)))
      << service::text_of(w.ack.reason());
  EXPECT_TRUE(w.wait([&] { return w.live; }, std::chrono::seconds(10)))
      << "the flight did not resume";
  std::this_thread::sleep_for(std::chrono::seconds(15));
  fgfs.stop(std::chrono::seconds(10));  // the frames stop: a stall, faded to rest
  std::this_thread::sleep_for(std::chrono::seconds(2));
  msg::MotionCommand park;
  park.id(1);
  park.kind(msg::MotionCommandKind::PARK);
  park.source("test");
  w.motion_commands.write(park);
  const bool parked =
      w.wait([&] { return w.mode == msg::PlatformMode::PARKED; }, std::chrono::seconds(20));
  bridge.stop();

  const std::vector<flightgear::Packet> own = read_log(log);
  ASSERT_GT(own.size(), 1000u) << "FlightGear's own log is short";
  std::lock_guard<std::mutex> lk(w.mu);
  // Every sample the bridge published while live (past the fade in), against FlightGear's log at
  // its sim time; and every sample a fade's length into a stall or a pause, at rest.
  constexpr double kFade = 1.0 + 0.01;
  std::size_t compared = 0, outside = 0, resting = 0, not_at_rest = 0;
  double worst = -HUGE_VAL;  // the largest miss (negative: inside the log's values by that)
  std::size_t j = 0;
  for (const Seen& x : w.seen) {
    const PhaseSeen* ph = w.phase_at(x.t);
    if (ph == nullptr || x.t - ph->t < kFade) continue;
    if (ph->scenario == "flightgear (stalled)" || ph->scenario == "flightgear (paused)") {
      ++resting;
      not_at_rest += !x.rest;
      continue;
    }
    if (ph->scenario != "flightgear (live)") continue;
    while (j + 1 < own.size() && own[j + 1].sim_time_s <= x.source_t) ++j;
    if (j == 0 || j + 2 >= own.size() || own[j].sim_time_s > x.source_t) continue;
    // Between the log's values within one frame interval of that time (frames either side).
    const Vec3 f_ft = x.f / kFoot;
    for (int a = 0; a < 3; ++a) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (std::size_t k = j - 1; k <= j + 2; ++k) {
        lo = std::min(lo, own[k].accel_fps2[a]);
        hi = std::max(hi, own[k].accel_fps2[a]);
      }
      const double miss = std::max(lo - f_ft[a], f_ft[a] - hi);
      worst = std::max(worst, miss);
      if (miss > 1e-6) ++outside;
    }
    ++compared;
  }
  const double flown = own.back().sim_time_s - own.front().sim_time_s;
  std::printf(
      "fgfs wrote %zu frames over %.1f s of sim time (%.0f a second); the bridge published "
      "%zu samples, %zu compared with the log, %zu values outside it (largest miss %.3g ft/s^2); "
      "%d stalls\n",
      own.size(), flown, static_cast<double>(own.size()) / flown, w.seen.size(), compared, outside,
      worst, w.stalls);
  std::printf(
      "%s\n",
      bridge.output().substr(bridge.output().rfind("motioncue-flightgear: published")).c_str());
  EXPECT_GT(compared, 5000u) << "too little live flight to compare";
  EXPECT_EQ(outside, 0u) << "worst by " << worst << " ft/s^2";
  EXPECT_GT(resting, 500u) << "no pause or stall was seen at rest (the freeze makes one)";
  EXPECT_EQ(not_at_rest, 0u) << "a stall or pause did not fade the cues to rest";
  // The base parks and never faults, unless the machine itself stalled past the base's
  // watchdog (MachineStallWatch: a SCHED_FIFO thread above every motioncue one held up 40 ms or
  // more): then its fault is the machine's, and it is said, not counted.
  if (machine.stalled() && w.faults > 0) {
    std::printf("the machine stalled %lld ms: the base's fault is not the bridge's\n",
                static_cast<long long>(machine.longest().count()));
  } else {
    EXPECT_TRUE(parked) << "the base did not park";
    EXPECT_EQ(w.faults, 0u);
  }
  EXPECT_EQ(w.clips, 0u) << "the base left its stroke";
  double moved = 0;
  for (int i = 0; i < 6; ++i) moved = std::max(moved, w.hi[i] - w.lo[i]);
  EXPECT_GT(moved, 0.005) << "the base did not follow FlightGear";
}

}  // namespace
}  // namespace motioncue::test
