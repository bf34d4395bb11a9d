// Supervisory control over DDS: the instructor console in a real terminal (tmux), automatic set
// switching on the touchdown flag, and invalid requests refused without effect.
#include <gtest/gtest.h>

#include <functional>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "csv_table.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/dds/participant.hpp"
#include "motioncue/math/frames.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

const std::string kConfigs = MOTIONCUE_CONFIG_DIR;

std::string console(int domain, const std::string& words) {
  return bin("motioncue-console") + " --domain " + std::to_string(domain) + " " + words;
}

// Polls `console status` until its line shows `text`, for up to `timeout`.
bool status_shows(int domain, const std::string& text,
                  std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  do {
    if (run_command(console(domain, "status")).output.find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } while (std::chrono::steady_clock::now() < end);
  return false;
}

// A tmux server of the test's own (its own socket), killed at the end.
class Tmux {
 public:
  Tmux(const std::string& command, int cols = 200, int rows = 50)
      : sock_("motioncue_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++)) {
    const auto r = run_command(tmux("new-session -d -s s -x " + std::to_string(cols) + " -y " +
                                    std::to_string(rows) + " '" + command + "'"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  ~Tmux() { run_command(tmux("kill-server")); }
  std::string screen() { return run_command(tmux("capture-pane -p -t s")).output; }
  void keys(const std::string& k) { run_command(tmux("send-keys -t s " + k)); }
  void type(const std::string& text) { keys("-l '" + text + "'"), keys("Enter"); }
  bool wait_for(const std::string& text, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (screen().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  // tmux's record that the program rang the terminal bell.
  bool bell() {
    return run_command(tmux("display -p -t s '#{window_bell_flag}'")).output.find('1') !=
           std::string::npos;
  }
  std::string first_line() {
    const std::string s = screen();
    return s.substr(0, s.find('\n'));
  }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::string tmux(const std::string& args) { return "tmux -L " + sock_ + " " + args; }
  std::string sock_;
};

void start_running_suite(Suite& s, const std::vector<std::string>& supervisor_args) {
  s.start_ready("supervisor", supervisor_args);
  s.start_ready("platform", {"--engage"});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  s.start("flight", {"--scenario", s.short_scenario(), "--wait-subscribers", "1", "--repeat"});
}

TEST(Console, DrivenInATerminalChangesStoresLoadsAndStopsTheMotion) {
  Suite s(26, "console");
  start_running_suite(s, {"--params", washout_config("AW4G")});
  Tmux t(console(26, ""));
  ASSERT_TRUE(t.wait_for("MOTION ENGAGED", std::chrono::seconds(30))) << t.screen();
  EXPECT_NE(t.first_line().find("set AW4G"), std::string::npos)
      << "the status bar is the first line:\n"
      << t.screen();
  EXPECT_NE(t.screen().find("display/change a parameter"), std::string::npos);
  EXPECT_FALSE(t.bell()) << "no bell while nothing is being rate limited";

  // Change a parameter: its present value is shown, then the prompt for the new one.
  t.type("1");
  ASSERT_TRUE(t.wait_for("parameter (? lists, Enter: back):", std::chrono::seconds(5)))
      << t.screen();
  t.type("sway_roll.W3");
  ASSERT_TRUE(t.wait_for("present 50", std::chrono::seconds(5))) << t.screen();
  t.type("450");
  ASSERT_TRUE(t.wait_for("applied: sway_roll.W3 = 450", std::chrono::seconds(10))) << t.screen();
  // 50 -> 450 at 50/s: eight seconds of rate limiting, on the status bar.
  ASSERT_TRUE(t.wait_for("RATE LIMITING", std::chrono::seconds(5))) << t.screen();
  EXPECT_NE(t.first_line().find("sway_roll.W3"), std::string::npos) << t.first_line();
  const auto bell_by = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (!t.bell() && std::chrono::steady_clock::now() < bell_by)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(t.bell()) << "the auditory cue while a parameter is being rate limited";
  t.keys("Enter");  // back to the main menu

  // Store, load, store: the same values round trip.
  const std::string f1 = s.dir() + "/stored1.yaml", f2 = s.dir() + "/stored2.yaml";
  t.type("3");
  t.type(f1);
  ASSERT_TRUE(t.wait_for("stored: set AW4G", std::chrono::seconds(10))) << t.screen();
  t.type("2");
  t.type(f1);
  ASSERT_TRUE(t.wait_for("applied: set AW4G from " + f1, std::chrono::seconds(10))) << t.screen();
  t.type("3");
  t.type(f2);
  ASSERT_TRUE(t.wait_for("to " + f2, std::chrono::seconds(10))) << t.screen();
  const auto a = config::load_param_set(f1), b = config::load_param_set(f2);
  EXPECT_EQ(a.params, b.params);
  EXPECT_EQ(a.params[washout::Pair::kSwayRoll].W[3], 450);

  // Enter alone in a submenu returns to the main menu; Enter alone there stops the motion.
  t.type("1");
  ASSERT_TRUE(t.wait_for("parameter (? lists", std::chrono::seconds(5)));
  t.keys("Enter");
  t.keys("Enter");
  ASSERT_TRUE(t.wait_for("MOTION STOPPED", std::chrono::seconds(10))) << t.screen();
  ASSERT_TRUE(t.wait_for("MOTION PARKED", std::chrono::seconds(60))) << t.screen();
  // The rest of the simulation goes on: the flight model is still publishing.
  const auto st = run_command(console(26, "status"));
  EXPECT_NE(st.output.find("MOTION PARKED"), std::string::npos) << st.output;
}

TEST(Supervisor, TheTouchdownFlagSwitchesToTheGroundSetThroughTheRateLimiter) {
  Suite s(27, "touchdown");
  s.reliable_streams();
  s.start_ready("supervisor", {"--schedule", kConfigs + "/schedules/default.yaml"});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  Child& rec = s.start_ready("record", {"--out", s.dir() + "/rec", "--idle", "2"});
  Child& flight =
      s.start("flight", {"--scenario", s.short_scenario(8.0), "--wait-subscribers", "2"});
  ASSERT_TRUE(flight.wait_exit(std::chrono::seconds(60))) << flight.output();
  ASSERT_TRUE(rec.wait_exit(std::chrono::seconds(30)));
  s.stop_all();
  // The schedule chose GROUND at touchdown (t = 3 s in this track).
  const Table status = read_table(s.dir() + "/rec/param_status.csv");
  double first_limited_t = -1, last_limited_t = -1, max_rev = 0;
  for (std::size_t i = 0; i < status.rows; ++i) {
    max_rev = std::max(max_rev, status["target_revision"][i]);
    if (status["rate_limiting"][i] == 1) {
      if (first_limited_t < 0) first_limited_t = status["t"][i];
      last_limited_t = status["t"][i];
    }
  }
  EXPECT_EQ(max_rev, 2) << "one switch: in flight (revision 1), then ground (2)";
  EXPECT_NEAR(first_limited_t, 3.0, 0.1);
  // GROUND lowers surge K_A_t from 1 to 0.6 at 0.1/s: the ramp takes 4 s, not one step.
  EXPECT_GT(last_limited_t - first_limited_t, 3.0);
}

TEST(Supervisor, InvalidRequestsAreRefusedWithReasonsAndLeaveTheSetUnchanged) {
  Suite s(28, "invalid");
  start_running_suite(s, {"--params", washout_config("AW4G")});
  auto rc = [](const CommandResult& r) { return r.exit_code; };
  CommandResult r = run_command(console(28, "set sway_roll.G9 1"));
  EXPECT_EQ(rc(r), 1);
  EXPECT_NE(r.output.find("refused: unknown parameter 'sway_roll.G9'"), std::string::npos)
      << r.output;
  r = run_command(console(28, "set sway_roll.P10 5"));
  EXPECT_EQ(rc(r), 1);
  EXPECT_NE(r.output.find("is outside [0, 2]"), std::string::npos) << r.output;
  r = run_command(console(28, "set heave_yaw.W3 nan"));
  EXPECT_EQ(rc(r), 1);
  EXPECT_NE(r.output.find("not a finite number"), std::string::npos) << r.output;
  // One at a time these are fine, but with G3 > 0 the adaptive P3 may reach 20 x 100 = 2000 /s:
  // the translational filter would be unstable at 500 Hz. The set is refused as a whole.
  EXPECT_EQ(rc(run_command(console(28, "set surge_pitch.P30 20"))), 0);
  EXPECT_EQ(rc(run_command(console(28, "set surge_pitch.P23_band_hi 100"))), 0);
  r = run_command(console(28, "set surge_pitch.G3 1"));
  EXPECT_EQ(rc(r), 1);
  EXPECT_NE(r.output.find("unstable"), std::string::npos) << r.output;
  // Nothing of the refused requests took effect: target and effective G3 are still 0, P10 1.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  r = run_command(console(28, "get surge_pitch.G3"));
  EXPECT_NE(r.output.find("present 0            target 0"), std::string::npos) << r.output;
  r = run_command(console(28, "get sway_roll.P10"));
  EXPECT_NE(r.output.find("present 1            target 1"), std::string::npos) << r.output;
}

TEST(Console, TheEmergencyStopReachesThePlatformWithTheSupervisorDown) {
  Suite s(29, "estop");
  s.start_ready("platform", {"--engage"});  // no supervisor, no washout: only the base
  ASSERT_TRUE(status_shows(29, "MOTION ENGAGED")) << "the base did not engage";
  const auto r = run_command(console(29, "estop"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("MOTION STOPPED"), std::string::npos);
  const auto st = run_command(console(29, "status"));
  EXPECT_TRUE(st.output.find("SETTLING") != std::string::npos ||
              st.output.find("PARKED") != std::string::npos)
      << st.output;
}

// Freeze from the console: the flight holds, its cues fade to rest and level within the fade
// (1 s), sample time running on, the platform engaged and following; resume brings the track
// back.
TEST(Console, FreezeFadesTheCuesToRestAndResumeBringsThemBack) {
  Suite s(33, "freeze");
  start_running_suite(s, {"--params", washout_config("AW4G")});
  bus::ParticipantOptions o;
  o.domain = 33;
  o.qos_file = kConfigs + "/qos/motioncue.xml";
  o.name = "test-freeze";
  bus::Participant part(o);
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion(
      part, bus::topic::kAircraftMotion, part.stream_profile());
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state(
      part, bus::topic::kPlatformState, part.stream_profile());
  ASSERT_TRUE(status_shows(33, "MOTION ENGAGED")) << "the suite did not engage";

  auto at_rest = [](const msg::AircraftMotion& m) {
    return m.specific_force()[0] == 0 && m.specific_force()[1] == 0 &&
           m.specific_force()[2] == -kGravity && m.body_rate()[0] == 0 && m.body_rate()[1] == 0 &&
           m.body_rate()[2] == 0;
  };
  int engaged_states = 0, other_states = 0;
  double last_t = -1;
  bool time_ran_on = true;
  // Reads for up to `timeout` until `n` samples in a row satisfy `pred`.
  auto until_run_of = [&](int n, const std::function<bool(const msg::AircraftMotion&)>& pred,
                          std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int run = 0;
    msg::AircraftMotion m;
    msg::PlatformState ps;
    while (std::chrono::steady_clock::now() < end) {
      while (state.take(ps)) (ps.mode() == 2 ? engaged_states : other_states)++;
      while (motion.take(m)) {
        time_ran_on = time_ran_on && m.header().sample_time_s() > last_t;
        last_t = m.header().sample_time_s();
        run = pred(m) ? run + 1 : 0;
        if (run >= n) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  };

  auto r = run_command(console(33, "freeze"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("flight frozen"), std::string::npos) << r.output;
  EXPECT_NE(run_command(console(33, "status")).output.find("FLIGHT FROZEN"), std::string::npos);
  // Two seconds at rest, in a row (the fade is one).
  ASSERT_TRUE(until_run_of(1000, at_rest, std::chrono::seconds(15))) << "the cues did not rest";

  r = run_command(console(33, "resume"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("flight resumed"), std::string::npos) << r.output;
  EXPECT_EQ(run_command(console(33, "status")).output.find("FLIGHT FROZEN"), std::string::npos);
  // The track's pulses come back.
  ASSERT_TRUE(until_run_of(
      1, [](const msg::AircraftMotion& m) { return std::abs(m.specific_force()[0]) > 1.0; },
      std::chrono::seconds(15)))
      << "the track did not resume";
  EXPECT_TRUE(time_ran_on) << "sample time must run on while frozen";
  EXPECT_GT(engaged_states, 100);
  EXPECT_EQ(other_states, 0) << "the platform left ENGAGED";
}

TEST(Supervisor, APilotProfileChosenAtTheSessionStartIsInEffect) {
  Suite s(30, "pilot");
  s.start_ready("supervisor", {"--pilot", "classical"});
  const auto st = run_command(console(30, "status"));
  EXPECT_NE(st.output.find("set CW | pilot classical"), std::string::npos) << st.output;
  Child& bad = s.start("supervisor", {"--pilot", "nobody"});
  ASSERT_TRUE(bad.wait_exit(std::chrono::seconds(20)));
  EXPECT_EQ(bad.exit_code(), 1);
  EXPECT_NE(bad.output().find("pilots/nobody.yaml: cannot open file"), std::string::npos)
      << bad.output();
}

}  // namespace
}  // namespace motioncue::test
