// The whole suite on the real motion-base drivers against motioncue-base-emulator, on loopback.
// The MOOG 6DOF2000E over UDP: engage, fly and park with every frame the emulator received
// inside the envelope at the base's rate; a fault the base finds settles it and the console
// names it; a killed base faults the platform within the silence bound; the emergency stop
// parks the base. The template driver on a pty pair: the frames read back between the start and
// the stop string, at the park lengths within the quantisation where the base rests, and a
// device that is missing or busy refused at once, by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "console_calls.hpp"
#include "motioncue/dds/participant.hpp"
#include "motioncue/platform/moog6dof2000e.hpp"
#include "motioncue/runtime/runtime.hpp"
#include "motioncue/service/convert.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

namespace moog = platform::moog;

std::string port_of(int port) {
  return "127.0.0.1:" + std::to_string(port);
}

// The emulator, quick to engage and park, recording every frame; and the suite flying the
// periodic track with the platform on the MOOG driver.
Child& start_base(Suite& s, int port, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{bin("motioncue-base-emulator"),
                                "--listen",
                                port_of(port),
                                "--engage-s",
                                "3",
                                "--park-s",
                                "1",
                                "--record",
                                s.dir() + "/base.csv"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Child& c = s.start_program(argv, "base");
  EXPECT_TRUE(c.wait_for("listening on", std::chrono::seconds(20))) << c.output();
  return c;
}
void start_suite(Suite& s, int port) {
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  s.start_ready("platform",
                {"--geometry", std::string(MOTIONCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml",
                 "--base", port_of(port)});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  s.start("flight", {"--scenario", s.periodic_scenario(), "--wait-subscribers", "1", "--repeat"});
}

// One frame the emulator received, and what it answered.
struct Frame {
  double t = 0;
  int word = 0;  // 0: invalid
  std::array<float, 6> v{};
  std::string state;
  std::uint32_t faults = 0;
};
std::vector<Frame> read_record(const std::string& path) {
  std::ifstream in(path);
  std::vector<Frame> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (f.size() < 10) continue;
    Frame fr;
    fr.t = std::stod(f[0]);
    fr.word = f[1] == "invalid" ? 0 : std::stoi(f[1]);
    for (std::size_t i = 0; i < 6 && fr.word != 0; ++i) fr.v[i] = std::stof(f[2 + i]);
    fr.state = f[8];
    fr.faults = static_cast<std::uint32_t>(std::stoul(f[9]));
    out.push_back(fr);
  }
  return out;
}

// Every platform state: its mode, servo tick and fault text.
class StateWatch {
 public:
  explicit StateWatch(int domain)
      : part_(test_participant(domain, "test-states")),
        in_(part_, bus::topic::kPlatformState, part_.stream_profile(),
            [this](const msg::PlatformState& s) {
              std::lock_guard<std::mutex> lk(m_);
              if (s.mode() == msg::PlatformMode::FAULT && fault_ns_ == 0) {
                fault_ns_ = s.header().stamp_ns();
                fault_ = service::text_of(s.fault());
              }
            }) {}
  // When the first FAULT state was published (monotonic ns, this computer's clock), and why.
  std::int64_t fault_ns(std::string* why) {
    std::lock_guard<std::mutex> lk(m_);
    *why = fault_;
    return fault_ns_;
  }

 private:
  bus::Participant part_;
  std::mutex m_;
  std::int64_t fault_ns_ = 0;
  std::string fault_;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> in_;
};

TEST(MoogBase, EngagesFliesAndParksWithEveryFrameInsideTheEnvelopeAtItsRate) {
  Suite s(74, "moog_fly");
  Child& base = start_base(s, 6740);
  start_suite(s, 6740);
  ASSERT_EQ(run_command(console(74, "engage")).exit_code, 0);
  ASSERT_TRUE(status_shows(74, "MOTION ENGAGED")) << s.child("platform").output();
  std::this_thread::sleep_for(std::chrono::seconds(6));  // flying the track
  EXPECT_TRUE(status_shows(74, "MOTION ENGAGED", std::chrono::seconds(5)));
  ASSERT_EQ(run_command(console(74, "park")).exit_code, 0);
  ASSERT_TRUE(status_shows(74, "PARKED")) << s.child("platform").output();
  base.stop();
  const std::vector<Frame> rec = read_record(s.dir() + "/base.csv");
  ASSERT_GT(rec.size(), 300u);
  std::size_t flying = 0;
  double first_t = -1, last_t = 0;
  const moog::Envelope env;
  for (const Frame& f : rec) {
    EXPECT_NE(f.word, 0) << "an invalid frame at " << f.t;
    EXPECT_EQ(f.faults, 0u) << moog::fault_names(f.faults) << " at " << f.t;
    if (f.word == static_cast<int>(moog::Command::kNewPosition) && f.state == "ENGAGED") {
      ++flying;
      EXPECT_TRUE(env.inside(f.v)) << "outside the envelope at " << f.t;
      if (first_t < 0) first_t = f.t;
      last_t = f.t;
    }
  }
  EXPECT_GT(flying, 300u) << "about 60 frames a second for about 7 s";
  const double rate = static_cast<double>(flying - 1) / (last_t - first_t);
  EXPECT_GT(rate, 55) << "frames per second, engaged";
  EXPECT_LT(rate, 65);
  EXPECT_EQ(rec.back().state, "IDLE") << "parked by the base itself";
  s.child("platform").stop();
  const std::string out = s.child("platform").output();
  EXPECT_NE(out.find("0 frames held inside the envelope"), std::string::npos) << out;
}

TEST(MoogBase, AFaultTheBaseFindsSettlesItTheConsoleNamesItAndTheEmergencyStopParks) {
  Suite s(75, "moog_fault");
  start_base(s, 6750, {"--fault", "ESTOP@engaged+2"});  // 2 s after it is engaged
  start_suite(s, 6750);
  ASSERT_EQ(run_command(console(75, "engage")).exit_code, 0);
  ASSERT_TRUE(status_shows(75, "MOTION ENGAGED")) << s.child("platform").output();
  ASSERT_TRUE(status_shows(75, "base fault: ESTOP")) << s.child("platform").output();
  EXPECT_TRUE(status_shows(75, "FAULT", std::chrono::seconds(5)));
  // Settled: the base parked itself; the fault reset clears the base's own latch too.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  CommandResult reset;
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    reset = run_command(console(75, "reset"));
  } while (reset.exit_code != 0 && std::chrono::steady_clock::now() < end);
  ASSERT_EQ(reset.exit_code, 0) << reset.output;
  // Engaged again, then the emergency stop: PARK at once, the base parked.
  CommandResult engage;
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    engage = run_command(console(75, "engage"));
  } while (engage.exit_code != 0 &&
           std::chrono::steady_clock::now() < end + std::chrono::seconds(30));
  ASSERT_EQ(engage.exit_code, 0) << engage.output;
  ASSERT_TRUE(status_shows(75, "MOTION ENGAGED")) << s.child("platform").output();
  const CommandResult stop = run_command(console(75, "estop"));
  EXPECT_EQ(stop.exit_code, 0) << stop.output;
  ASSERT_TRUE(status_shows(75, "PARKED")) << s.child("platform").output();
  s.child("base").stop();
  const std::vector<Frame> rec = read_record(s.dir() + "/base.csv");
  // After the last ENGAGED answer to a NEW_POSITION, only PARK until the base is IDLE.
  std::size_t last_engaged = 0;
  for (std::size_t i = 0; i < rec.size(); ++i)
    if (rec[i].state == "ENGAGED" && rec[i].word == static_cast<int>(moog::Command::kNewPosition))
      last_engaged = i;
  ASSERT_GT(last_engaged, 0u);
  std::size_t parks = 0;
  for (std::size_t i = last_engaged + 1; i < rec.size() && rec[i - 1].state != "IDLE"; ++i) {
    EXPECT_EQ(rec[i].word, static_cast<int>(moog::Command::kPark)) << "frame " << i;
    ++parks;
  }
  EXPECT_GT(parks, 10u);
  EXPECT_EQ(rec.back().state, "IDLE");
}

TEST(MoogBase, AKilledBaseFaultsThePlatformWithinTheSilenceBound) {
  Suite s(79, "moog_killed");
  StateWatch states(79);
  Child& base = start_base(s, 6790);
  start_suite(s, 6790);
  ASSERT_EQ(run_command(console(79, "engage")).exit_code, 0);
  ASSERT_TRUE(status_shows(79, "MOTION ENGAGED")) << s.child("platform").output();
  const std::int64_t killed = runtime::monotonic_ns();
  base.kill9();
  ASSERT_TRUE(status_shows(79, "base silent")) << s.child("platform").output();
  std::string why;
  const double after = static_cast<double>(states.fault_ns(&why) - killed) * 1e-9;
  EXPECT_EQ(why, "base silent: no valid response for 0.25 s");
  // The bound (0.25 s) and a frame (the unit tests hold it to the tick), with room for a loaded
  // machine: without the bound the platform would not fault at all (its commands still come).
  EXPECT_GT(after, 0.2);
  EXPECT_LT(after, 0.25 + 1.0 / 60 + 0.5) << "s from the kill to the FAULT state";
  EXPECT_TRUE(status_shows(79, "FAULT", std::chrono::seconds(5)));
}

// What the controller read, as motioncue-base-emulator --template recorded it.
struct Read {
  std::string kind;
  std::array<double, 6> v{};
};
std::vector<Read> read_controller(const std::string& path) {
  std::ifstream in(path);
  std::vector<Read> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (f.size() != 8) continue;
    Read r;
    r.kind = f[1];
    for (std::size_t i = 0; i < 6; ++i) r.v[i] = std::stod(f[2 + i]);
    out.push_back(r);
  }
  return out;
}

TEST(TemplateBase, FramesOnAPtyReadBackBetweenStartAndStopAtTheParkLengths) {
  Suite s(80, "template");
  const std::string geometry =
      std::string(MOTIONCUE_CONFIG_DIR) + "/platform/template-arduino-binary.yaml";
  const std::string pty = s.dir() + "/controller", rec = s.dir() + "/controller.csv";
  Child& ctl = s.start_program(
      {bin("motioncue-base-emulator"), "--template", geometry, "--pty", pty, "--record", rec},
      "controller");
  ASSERT_TRUE(ctl.wait_for("a controller reading", std::chrono::seconds(20))) << ctl.output();
  // A missing device and a busy one are refused at once, by name.
  const CommandResult missing = run_command(bin("motioncue-platform") + " --domain 80 --geometry " +
                                            geometry + " --output serial:" + s.dir() + "/nothing");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find(s.dir() + "/nothing: cannot open: No such file or directory"),
            std::string::npos)
      << missing.output;
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  s.start_ready("platform", {"--geometry", geometry, "--output", "serial:" + pty});
  const CommandResult busy = run_command(bin("motioncue-platform") + " --domain 80 --geometry " +
                                         geometry + " --output serial:" + pty);
  EXPECT_EQ(busy.exit_code, 1);
  EXPECT_NE(busy.output.find(" is busy: another program holds"), std::string::npos) << busy.output;
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  s.start("flight", {"--scenario", s.periodic_scenario(), "--wait-subscribers", "1", "--repeat"});
  ASSERT_EQ(run_command(console(80, "engage")).exit_code, 0);
  ASSERT_TRUE(status_shows(80, "MOTION ENGAGED")) << s.child("platform").output();
  std::this_thread::sleep_for(std::chrono::seconds(4));  // flying the track
  ASSERT_EQ(run_command(console(80, "park")).exit_code, 0);
  ASSERT_TRUE(status_shows(80, "PARKED")) << s.child("platform").output();
  s.child("platform").stop();
  ctl.stop();
  const std::vector<Read> r = read_controller(rec);
  ASSERT_GT(r.size(), 500u) << "100 frames a second";
  EXPECT_EQ(r.front().kind, "start");
  EXPECT_EQ(r.back().kind, "stop");
  const double lo = 0.722, hi = 1.042, q = (hi - lo) / 65535;
  const double park = lo + 0.005;  // the geometry's park margin
  double farthest = 0, largest_step = 0;
  for (std::size_t k = 1; k + 1 < r.size(); ++k) {
    ASSERT_EQ(r[k].kind, "frame") << k;
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_GE(r[k].v[i], lo);
      EXPECT_LE(r[k].v[i], hi);
      farthest = std::max(farthest, std::abs(r[k].v[i] - park));
      if (k > 1) largest_step = std::max(largest_step, std::abs(r[k].v[i] - r[k - 1].v[i]));
    }
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(r[1].v[i], park, q) << "the first frame: the park lengths, within a step of 2^-16";
    EXPECT_NEAR(r[r.size() - 2].v[i], park, q) << "the last frame";
  }
  EXPECT_GT(farthest, 0.1) << "it rose to neutral and flew";
  EXPECT_LT(largest_step, 0.5 / 100 + q) << "m a frame: never faster than the base moves";
  EXPECT_NE(ctl.output().find(" 0 bytes skipped"), std::string::npos) << ctl.output();
}

}  // namespace
}  // namespace motioncue::test
