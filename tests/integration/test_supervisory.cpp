// Supervisory control over DDS: the instructor console in a real terminal (tmux), automatic set
// switching on the touchdown flag, and invalid requests refused without effect.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "console_calls.hpp"
#include "csv_table.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/dds/participant.hpp"
#include "motioncue/math/frames.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/washout/param_schema.hpp"
#include "suite_fixture.hpp"
#include "tmux.hpp"

namespace motioncue::test {
namespace {

const std::string kConfigs = MOTIONCUE_CONFIG_DIR;

// Runs a console subcommand; expects its exit code, and `text` in its output.
void expect_console(int domain, const std::string& words, int exit_code, const std::string& text) {
  const CommandResult r = run_command(console(domain, words));
  EXPECT_EQ(r.exit_code, exit_code) << words << ": " << r.output;
  EXPECT_NE(r.output.find(text), std::string::npos) << words << ": " << r.output;
}

void start_running_suite(Suite& s, const std::vector<std::string>& supervisor_args,
                         bool periodic = false) {
  s.start_ready("supervisor", supervisor_args);
  s.start_ready("platform", {"--engage"});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  s.start("flight", {"--scenario", periodic ? s.periodic_scenario() : s.short_scenario(),
                     "--wait-subscribers", "1", "--repeat"});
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
  ASSERT_TRUE(t.wait_for("present  50", std::chrono::seconds(5))) << t.screen();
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
  EXPECT_NE(r.output.find("5 is outside sway_roll.P10's bounds, 0 to 2 dimensionless: not sent"),
            std::string::npos)
      << r.output;
  r = run_command(console(28, "set heave_yaw.W3 nan"));
  EXPECT_EQ(rc(r), 1);
  EXPECT_NE(r.output.find("'nan' is not a number"), std::string::npos) << r.output;
  // One at a time these are fine, but with G3 > 0 the adaptive P3 may reach 20 x 100 = 2000 /s:
  // the translational filter would be unstable at 500 Hz. The set is refused as a whole.
  EXPECT_EQ(rc(run_command(console(28, "set surge_pitch.P30 20"))), 0);
  EXPECT_EQ(rc(run_command(console(28, "set surge_pitch.P23_band_hi 100"))), 0);
  r = run_command(console(28, "set surge_pitch.G3 1"));
  EXPECT_EQ(rc(r), 1);
  EXPECT_NE(r.output.find("unstable"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("with surge_pitch.G3 = 1, surge_pitch.P20"), std::string::npos)
      << "the refusal names the change that caused it: " << r.output;
  // Degrees on the console, radians on the wire (SI), degrees in the history: exactly.
  EXPECT_EQ(rc(run_command(console(28, "set surge_pitch.tilt_rate_limit_dps 2.5"))), 0);
  r = run_command(console(28, "history"));
  EXPECT_NE(r.output.find("surge_pitch.tilt_rate_limit_dps 3 -> 2.5 (deg/s)"), std::string::npos)
      << r.output;
  // Nothing of the refused requests took effect: target and effective G3 are still 0, P10 1.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  r = run_command(console(28, "get surge_pitch.tilt_rate_limit_dps"));
  EXPECT_NE(r.output.find("present  2.5    target  2.5"), std::string::npos) << r.output;
  r = run_command(console(28, "get surge_pitch.G3"));
  EXPECT_NE(r.output.find("present  0    target  0"), std::string::npos) << r.output;
  r = run_command(console(28, "get sway_roll.P10"));
  EXPECT_NE(r.output.find("present  1    target  1"), std::string::npos) << r.output;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The status bar's draws in a raw capture of the console's output: each one's text (from the
// line's clearing to the cursor's restore) and whether it rang the bell.
struct BarDraw {
  std::string text;
  bool bell = false;
};
std::vector<BarDraw> bar_draws(const std::string& raw) {
  std::vector<BarDraw> out;
  const std::string start = "\033[1;1H\033[2K", end = "\0338";
  for (std::size_t at = raw.find(start); at != std::string::npos; at = raw.find(start, at + 1)) {
    const std::size_t from = at + start.size(), to = raw.find(end, from);
    if (to == std::string::npos) break;  // cut off by the capture's end
    out.push_back({raw.substr(from, to - from), raw.compare(to + end.size(), 1, "\a") == 0});
  }
  return out;
}

// Lines of `text` (a capture), without trailing spaces.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    while (!l.empty() && l.back() == ' ') l.pop_back();
    out.push_back(l);
  }
  return out;
}

// The instructor station at 80x24, 50x16 and 200x50: the bar fits on line 1 and is not redrawn
// while nothing changes; what is printed below it, in the scrollback too, is whole (no piece of
// the bar anywhere else); a misspelt name gets suggestions and a value outside the bounds is
// not sent; Ctrl-C at the engage confirmation sends nothing.
TEST(Console, TheStatusBarFitsEveryTerminalAndNothingElseIsOverwritten) {
  Suite s(57, "bar_sizes");
  start_running_suite(s, {"--params", washout_config("AW4G")}, /*periodic=*/true);
  Child& platform = s.child("platform");
  for (const auto& [cols, rows] : {std::pair<int, int>{80, 24}, {50, 16}, {200, 50}}) {
    SCOPED_TRACE(std::to_string(cols) + "x" + std::to_string(rows));
    Tmux t(console(57, ""), cols, rows);
    ASSERT_TRUE(t.wait_for("MOTION ENGAGED", std::chrono::seconds(30))) << t.screen();
    ASSERT_TRUE(t.wait_for("Enter alone stops the motion", std::chrono::seconds(5))) << t.screen();
    const std::string raw = s.dir() + "/raw_" + std::to_string(cols) + ".txt";
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the first draws are done
    t.pipe_to(raw);
    std::this_thread::sleep_for(std::chrono::seconds(2));
    // A redraw is due to a change (under load a source may fall silent for 2 s and show its
    // age) or to a bell; one that repeats the bar drawn before it, without a bell, is a defect.
    const std::vector<BarDraw> draws = bar_draws(read_text(raw));
    std::size_t repeats = 0;
    for (std::size_t i = 1; i < draws.size(); ++i)
      repeats += !draws[i].bell && draws[i].text == draws[i - 1].text;
    EXPECT_EQ(repeats, 0u) << "the bar was redrawn while nothing changed (" << draws.size()
                           << " draws in 2 s), as: " << (draws.empty() ? "" : draws.back().text);
    const std::string bar = t.first_line();
    EXPECT_LE(bar.size(), static_cast<std::size_t>(cols)) << bar;
    EXPECT_EQ(bar.rfind(" MOTION ENGAGED", 0), 0u) << bar;

    t.type("1");
    ASSERT_TRUE(t.wait_in_history("parameter (? lists", std::chrono::seconds(5)));
    t.type("sway_rol.W3");  // misspelt
    ASSERT_TRUE(t.wait_in_history("did you mean", std::chrono::seconds(5))) << t.screen();
    t.type("SWAY_ROLL.w3");
    ASSERT_TRUE(t.wait_in_history("new value of sway_roll.W3", std::chrono::seconds(5)))
        << t.screen();
    t.type("4");  // a menu digit: a valid W3, so it is a value (4 is inside [0, 1e5])
    ASSERT_TRUE(t.wait_in_history("applied: sway_roll.W3 = 4", std::chrono::seconds(10)))
        << t.screen();
    t.type("sway_roll.P10");
    ASSERT_TRUE(
        t.wait_in_history("new value of sway_roll.P10 in dimensionless", std::chrono::seconds(5)));
    t.type("5");  // outside [0, 2]: not sent
    ASSERT_TRUE(t.wait_in_history("not sent", std::chrono::seconds(5))) << t.screen();
    t.type("sway_roll.W3");
    ASSERT_TRUE(t.wait_in_history("new value of sway_roll.W3", std::chrono::seconds(5)));
    t.type("50");
    ASSERT_TRUE(t.wait_in_history("applied: sway_roll.W3 = 50", std::chrono::seconds(10)))
        << t.screen();
    t.keys("Enter");
    // Ctrl-C at the engage confirmation: nothing is sent.
    const std::size_t before = platform.output().size();
    t.type("4");
    ASSERT_TRUE(t.wait_in_history("engage the motion base?", std::chrono::seconds(5)));
    t.keys("C-c");
    ASSERT_TRUE(t.wait_in_history("not engaged: nothing sent", std::chrono::seconds(5)))
        << t.screen();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(platform.output().substr(before).find("motion command"), std::string::npos)
        << platform.output().substr(before);
    // Everything printed is whole, in the scrollback as on the screen; the bar only on line 1.
    const std::vector<std::string> all = lines_of(t.history());
    const std::vector<std::string> screen = lines_of(t.screen());
    ASSERT_FALSE(screen.empty());
    EXPECT_EQ(screen[0].rfind(" MOTION ENGAGED", 0), 0u) << "line 1 is the bar: " << screen[0];
    EXPECT_LE(screen[0].size(), static_cast<std::size_t>(cols)) << screen[0];
    std::size_t bars = 0;
    for (const std::string& l : all) {
      EXPECT_LE(l.size(), static_cast<std::size_t>(cols)) << l;
      bars += l.find("MOTION ENGAGED") != std::string::npos;
      if (l.find(" MOTION ENGAGED") != 0) {  // no fragment of the bar anywhere else
        EXPECT_EQ(l.find("parameters in effect"), std::string::npos) << l;
      }
    }
    EXPECT_EQ(bars, 1u) << t.history();
    const std::string h = t.history();
    for (const char* whole : {"motioncue instructor station", "did you mean",
                              "applied: sway_roll.W3 = 4", "not engaged: nothing sent"})
      EXPECT_NE(h.find(whole), std::string::npos) << whole << "\n" << h;
    t.type("q");
  }
}

// Staleness and alarms: the supervisor killed, the bar shows its age within 2 s of its last
// heartbeat (it beats once a second); the platform killed, an alarm is raised (highlighted, a
// bell) until acknowledged.
TEST(Console, StaleSourcesShowTheirAgeAndALostPlatformRaisesAnAlarm) {
  Suite s(58, "stale");
  start_running_suite(s, {"--params", washout_config("AW4G")}, /*periodic=*/true);
  Tmux t(console(58, ""), 80, 24);
  ASSERT_TRUE(t.wait_for("MOTION ENGAGED", std::chrono::seconds(30))) << t.screen();
  ASSERT_TRUE(t.wait_for("set AW4G", std::chrono::seconds(10))) << t.screen();
  // A resize: the bar is fitted anew (here from 80 columns to 40, and back).
  EXPECT_GT(t.first_line().size(), 50u) << t.first_line();
  t.resize(40, 16);
  EXPECT_TRUE(t.wait_for_first_line_within(40, std::chrono::seconds(5))) << t.first_line();
  // Fitted anew, not cut by the terminal: the items that do not fit are gone whole.
  EXPECT_TRUE(t.wait_gone("parameters in", std::chrono::seconds(5))) << t.first_line();
  EXPECT_NE(t.first_line().find("MOTION ENGAGED | set AW4G"), std::string::npos) << t.first_line();
  t.resize(80, 24);
  EXPECT_TRUE(t.wait_for_first_line_within(80, std::chrono::seconds(5))) << t.first_line();
  s.child("supervisor").kill9();
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(t.wait_for("SUPERVISOR SILENT", std::chrono::seconds(10))) << t.screen();
  const double after =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("supervisor silent shown %.2f s after the kill (heartbeat 1 s, threshold 2 s)\n",
              after);
  EXPECT_LT(after, 3.5) << "the age came late";
  EXPECT_FALSE(t.bell());
  s.child("platform").kill9();
  ASSERT_TRUE(t.wait_for("PLATFORM SILENT", std::chrono::seconds(10))) << t.screen();
  ASSERT_TRUE(t.wait_for("ALARM", std::chrono::seconds(5))) << t.screen();
  const auto bell_by = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (!t.bell() && std::chrono::steady_clock::now() < bell_by)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(t.bell()) << "no bell for the alarm";
  t.type("a");
  ASSERT_TRUE(t.wait_for("alarm acknowledged", std::chrono::seconds(5))) << t.screen();
  EXPECT_TRUE(t.wait_gone("ALARM", std::chrono::seconds(3))) << t.first_line();
  EXPECT_NE(t.first_line().find("PLATFORM SILENT"), std::string::npos) << t.first_line();
}

// Who changed what: two consoles change a parameter, one loads a set; the supervisor's history
// names each change, its sender and time; a stored set records who stored it, when, its base
// set and the changes since, and is not replaced without --force. An emergency stop is shown as
// such until reset.
TEST(Console, TheHistoryNamesWhoChangedWhatAndStoredSetsSayWhereTheyCameFrom) {
  Suite s(59, "history");
  start_running_suite(s, {"--params", washout_config("AW4G")}, /*periodic=*/true);
  ASSERT_TRUE(status_shows(59, "MOTION ENGAGED"));
  EXPECT_EQ(run_command(console(59, "set sway_roll.W3 450")).exit_code, 0);
  EXPECT_EQ(run_command(console(59, "set HEAVE_YAW.w3 60")).exit_code, 0);
  ASSERT_TRUE(status_shows(59, "set AW4G* (modified)", std::chrono::seconds(10)));
  const std::string f = s.dir() + "/stored.yaml";
  const CommandResult st = run_command(console(59, "store " + f));
  ASSERT_EQ(st.exit_code, 0) << st.output;
  const std::string text = read_text(f);
  EXPECT_NE(text.find("# stored by "), std::string::npos) << text;
  EXPECT_NE(text.find("# base set AW4G, modified since"), std::string::npos) << text;
  // Each change with who made it by the supervisor's record (the authenticated identity: here
  // none) and what the sender said it was.
  EXPECT_NE(text.find("sway_roll.W3 50 -> 450 (-) by unauthenticated (says motioncue-console "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("heave_yaw.W3 "), std::string::npos) << text;
  const CommandResult again = run_command(console(59, "store " + f));
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find("exists"), std::string::npos) << again.output;
  EXPECT_EQ(run_command(console(59, "--force store " + f)).exit_code, 0);
  EXPECT_EQ(run_command(console(59, "load " + washout_config("AW2G"))).exit_code, 0);
  ASSERT_TRUE(status_shows(59, "set AW2G |", std::chrono::seconds(10)));
  const CommandResult h = run_command(console(59, "history"));
  ASSERT_EQ(h.exit_code, 0) << h.output;
  const std::size_t a =
      h.output.find("sway_roll.W3 50 -> 450 (-)  by unauthenticated (says motioncue-console ");
  const std::size_t b = h.output.find("heave_yaw.W3 ");
  const std::size_t c = h.output.find("set AW2G (whole)  by unauthenticated");
  EXPECT_NE(a, std::string::npos) << h.output;
  EXPECT_NE(b, std::string::npos) << h.output;
  EXPECT_NE(c, std::string::npos) << h.output;
  EXPECT_TRUE(a < b && b < c) << h.output;

  ASSERT_EQ(run_command(console(59, "estop")).exit_code, 0);
  ASSERT_TRUE(status_shows(59, "PARKED EMERGENCY STOP", std::chrono::seconds(30)));
  const CommandResult refused = run_command(console(59, "engage"));
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find("emergency stop latched: reset first"), std::string::npos)
      << refused.output;
  ASSERT_EQ(run_command(console(59, "reset")).exit_code, 0);
  ASSERT_TRUE(status_shows(59, "MOTION PARKED |", std::chrono::seconds(10)));
}

// Names from a foreign writer never spread: a 1 MB parameter name, a 100 kB set name or source
// in a request, and a 100 kB set name in targets are refused with reasons that quote at most 40
// bytes of them, and neither the supervisor's set nor the washout's changes.
TEST(Supervisor, HugeNamesFromAForeignWriterAreRefusedAndQuotedInPart) {
  Suite s(56, "huge_names");
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  bus::Participant foreign(test_participant(56, "foreign"));
  bus::Reader<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_in(
      foreign, bus::topic::kParamTargets, "state");
  bus::Reader<msg::SupervisorStatus, msg::SupervisorStatusPubSubType> sup_in(
      foreign, bus::topic::kSupervisorStatus, "state");
  bus::Reader<msg::ParamStatus, msg::ParamStatusPubSubType> status_in(
      foreign, bus::topic::kParamStatus, "state");
  bus::Writer<msg::ParamRequest, msg::ParamRequestPubSubType> requests(
      foreign, bus::topic::kParamRequest, "command");
  bus::Writer<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_out(
      foreign, bus::topic::kParamTargets, "state");
  msg::ParamTargets valid;
  ASSERT_TRUE(eventually([&] { return targets_in.take(valid); }))
      << "no targets from the supervisor";
  ASSERT_TRUE(eventually([&] { return requests.matched() >= 1 && targets_out.matched() >= 1; }));
  msg::SupervisorStatus sup;
  const auto answer = [&](unsigned long long id) {
    return eventually([&] { return sup_in.take(sup) && sup.ack().id() == id; });
  };
  msg::SetOne one;
  one.name(std::string(1'000'000, 'p'));
  one.value(1);
  msg::ParamRequest r;
  r.id(1);
  r.change().set_one(one);
  r.source("test");
  requests.write(r);
  ASSERT_TRUE(answer(1));
  EXPECT_FALSE(sup.ack().accepted());
  EXPECT_EQ(service::text_of(sup.ack().reason()),
            "unknown parameter 'pppppppppppppppppppppppppppppppppppppppp...' (1000000 bytes)");
  msg::SetAll all;
  all.set_name(std::string(100'000, 's'));
  all.cost_order(valid.cost_order());
  all.params(valid.params());
  r.id(2);
  r.change().set_all(all);
  requests.write(r);
  ASSERT_TRUE(answer(2));
  EXPECT_FALSE(sup.ack().accepted());
  EXPECT_EQ(service::text_of(sup.ack().reason()),
            "set name 'ssssssssssssssssssssssssssssssssssssssss...' (100000 bytes) is not 1 to 64 "
            "printable characters");
  r.id(3);
  r.change().set_all().set_name("AW4G-copy");
  r.source(std::string(100'000, 'x'));
  requests.write(r);
  ASSERT_TRUE(answer(3));
  EXPECT_FALSE(sup.ack().accepted());
  EXPECT_LT(service::text_of(sup.ack().reason()).size(), 120u)
      << service::text_of(sup.ack().reason()).size();
  EXPECT_EQ(sup.active_set(), "AW4G");
  r.id(4);
  r.source("test");
  requests.write(r);       // the same, well named: applied (the requests above were not refused for
  ASSERT_TRUE(answer(4));  // their content)
  EXPECT_TRUE(sup.ack().accepted()) << service::text_of(sup.ack().reason());

  msg::ParamTargets bad = valid;
  bad.revision(valid.revision() + 100);
  bad.set_name(std::string(100'000, 't'));
  bad.header().seq(1);
  targets_out.write(bad);
  msg::ParamStatus st;
  // While the supervisor's writer is there, targets from this one are not even read.
  ASSERT_TRUE(eventually([&] {
    return status_in.take(st) && st.rejected_reason().find(
                                     "refused: the targets are the "
                                     "supervisor's writer's") != std::string::npos;
  })) << "the washout took targets from a second writer";
  // Once the supervisor is gone (its lease ends), this writer's are read, and refused for what
  // they hold, quoted in part.
  s.child("supervisor").kill9();
  ASSERT_TRUE(eventually([&] {
    return status_in.take(st) && st.rejected_reason().find("set name") != std::string::npos;
  })) << "the washout did not refuse the targets";
  EXPECT_EQ(st.rejected_reason(),
            "revision " + std::to_string(bad.revision()) +
                " refused: set name 'tttttttttttttttttttttttttttttttttttttttt...' (100000 bytes) "
                "is not 1 to 64 printable characters");
  EXPECT_LT(st.set_name().size(), 65u);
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

// One-shot motion commands are not lost: with another reader of the motion-command topic
// present (the console's write could match it before the platform) and a foreign writer flooding
// the platform with commands (whose answers overwrite the console's), every engage and emergency
// stop from the console is carried out and its answer seen.
TEST(Console, MotionCommandsArriveAndAreAnsweredDespiteAnotherReaderAndAFlood) {
  Suite s(52, "command_flood");
  s.start_ready("platform", {});
  bus::Participant other(test_participant(52, "other"));
  bus::Reader<msg::MotionCommand, msg::MotionCommandPubSubType> bystander(
      other, bus::topic::kMotionCommand, "command");
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> flood(
      other, bus::topic::kMotionCommand, "command");
  std::atomic<bool> stop{false};
  std::thread flooder([&] {
    msg::MotionCommand c;
    c.kind(static_cast<msg::MotionCommandKind>(99));  // refused (unknown): changes nothing
    c.source("flood");
    for (unsigned long long id = 1; !stop; ++id) {
      c.id(id);
      flood.write(c);
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  int lost = 0;
  for (int k = 0; k < 6; ++k) {
    const CommandResult e = run_command(console(52, "engage"));
    lost += e.exit_code != 0;
    EXPECT_EQ(e.exit_code, 0) << e.output;
    const CommandResult x = run_command(console(52, "estop"));
    lost += x.exit_code != 0;
    EXPECT_EQ(x.exit_code, 0) << x.output;
    EXPECT_NE(x.output.find("MOTION STOPPED"), std::string::npos) << x.output;
    // Parked again, and the latched stop reset, before the next engage.
    status_shows(52, "EMERGENCY STOP", std::chrono::seconds(20));
    status_shows(52, "PARKED", std::chrono::seconds(20));
    const CommandResult reset = run_command(console(52, "reset"));
    lost += reset.exit_code != 0;
    EXPECT_EQ(reset.exit_code, 0) << reset.output;
  }
  stop = true;
  flooder.join();
  EXPECT_EQ(lost, 0);
}

// Discovery trouble on the status line: the console names the services it cannot see, and each
// service's status names the peers it cannot see, until they appear.
TEST(Console, ShowsWhoCannotSeeWhom) {
  Suite s(47, "unseen");
  s.start_ready("platform", {});
  EXPECT_TRUE(status_shows(47, "CANNOT SEE flight, washout, supervisor"));
  EXPECT_TRUE(status_shows(47, "| platform cannot see actuators")) << "the platform's own status";
  s.start_ready("actuators", {});
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  std::string line;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  do {
    line = run_command(console(47, "status")).output;
  } while (line.find("platform cannot see") != std::string::npos &&
           std::chrono::steady_clock::now() < end);
  EXPECT_EQ(line.find("platform cannot see"), std::string::npos) << line;
  EXPECT_NE(line.find("CANNOT SEE flight, washout"), std::string::npos) << line;
  EXPECT_EQ(line.find("supervisor"), std::string::npos) << line;
}

// What the flight publishes and what the platform does, every sample as it arrives (on the
// readers' threads: nothing is lost while the test waits for a console command).
class CueWatch {
 public:
  explicit CueWatch(int domain)
      : part_(test_participant(domain, "test-cues")),
        motion_(part_, bus::topic::kAircraftMotion, part_.stream_profile(),
                [this](const msg::AircraftMotion& m) {
                  std::lock_guard<std::mutex> lk(m_);
                  samples_.push_back(m);
                }),
        state_(part_, bus::topic::kPlatformState, part_.stream_profile(),
               [this](const msg::PlatformState& ps) {
                 std::lock_guard<std::mutex> lk(m_);
                 const bool engaged = ps.mode() == msg::PlatformMode::ENGAGED;
                 (engaged ? engaged_states_ : other_states_)++;
                 if (engaged) {
                   last_engaged_ = {ps.tick(), ps.header().seq()};
                 } else if (other_states_ == 1) {  // the first, described for the failure
                   first_other_ = "mode " + std::to_string(static_cast<int>(ps.mode())) +
                                  " at tick " + std::to_string(ps.tick()) + " (seq " +
                                  std::to_string(ps.header().seq()) + "), fault '" +
                                  service::text_of(ps.fault()) +
                                  "'; the last ENGAGED before it: " + "tick " +
                                  std::to_string(last_engaged_.first) + " (seq " +
                                  std::to_string(last_engaged_.second) + ")";
                 }
               }) {}

  static bool at_rest(const msg::AircraftMotion& m) {  // level, unaccelerated, not rotating
    return m.specific_force()[0] == 0 && m.specific_force()[1] == 0 &&
           m.specific_force()[2] == -kGravity && m.body_rate()[0] == 0 && m.body_rate()[1] == 0 &&
           m.body_rate()[2] == 0;
  }
  // Waits up to `timeout` until `n` samples in a row, after those already looked at, satisfy
  // `pred`.
  bool until_run_of(int n, const std::function<bool(const msg::AircraftMotion&)>& pred,
                    std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int run = 0;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> lk(m_);
        for (; cursor_ < samples_.size(); ++cursor_) {
          run = pred(samples_[cursor_]) ? run + 1 : 0;
          if (run >= n) return ++cursor_, true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  // Waits up to `timeout` for an ENGAGED platform state. The states are delivered in order, the
  // history of a late match (transient local) first: once one ENGAGED state has come, no older
  // state can follow it.
  bool until_engaged(std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> lk(m_);
        if (engaged_states_ > 0) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  // Forgets what came so far (before the suite was engaged, say).
  void restart() {
    std::lock_guard<std::mutex> lk(m_);
    samples_.clear();
    cursor_ = 0;
    engaged_states_ = other_states_ = 0;
    first_other_.clear();
  }

  struct Summary {
    bool time_ran_on = true, rest_seen = false;
    // The largest change between consecutive samples of the lateral specific force (m/s^2)
    // and of the body rates (rad/s): the periodic track's own are under 0.0051 and 0.0004.
    double max_step_fy = 0, max_step_rate = 0;
    int engaged_states = 0, other_states = 0;
    std::string first_other;  // the first state not ENGAGED, described
  };
  Summary summary() {
    std::lock_guard<std::mutex> lk(m_);
    Summary r;
    r.engaged_states = engaged_states_;
    r.other_states = other_states_;
    r.first_other = first_other_;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const msg::AircraftMotion& m = samples_[i];
      r.rest_seen = r.rest_seen || at_rest(m);
      if (i == 0) continue;
      const msg::AircraftMotion& p = samples_[i - 1];
      r.time_ran_on = r.time_ran_on && m.header().sample_time_s() > p.header().sample_time_s();
      if (m.header().seq() != p.header().seq() + 1) continue;  // consecutive only
      r.max_step_fy =
          std::max(r.max_step_fy, std::abs(m.specific_force()[1] - p.specific_force()[1]));
      for (std::size_t a = 0; a < 3; ++a)
        r.max_step_rate = std::max(r.max_step_rate, std::abs(m.body_rate()[a] - p.body_rate()[a]));
    }
    return r;
  }

 private:
  bus::Participant part_;
  std::mutex m_;
  std::vector<msg::AircraftMotion> samples_;
  std::size_t cursor_ = 0;
  int engaged_states_ = 0, other_states_ = 0;
  std::pair<std::uint64_t, std::uint64_t> last_engaged_{0, 0};  // tick, seq
  std::string first_other_;
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion_;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state_;
};

// The suite running the periodic track, engaged; the watch from then on.
void start_watched(Suite& s, CueWatch& cues) {
  start_running_suite(s, {"--params", washout_config("AW4G")}, /*periodic=*/true);
  ASSERT_TRUE(status_shows(s.domain(), "MOTION ENGAGED")) << "the suite did not engage";
  // Matched and live, not the engage's history arriving after the restart (discovery is slow on
  // a loaded machine).
  ASSERT_TRUE(cues.until_engaged(std::chrono::seconds(30))) << "no ENGAGED state reached the watch";
  cues.restart();
}

// Freeze from the console: the flight holds, its cues fade to rest and level within the fade
// (1 s), sample time running on, the platform engaged and following; resume brings the track
// back.
TEST(Console, FreezeFadesTheCuesToRestAndResumeBringsThemBack) {
  Suite s(33, "freeze");
  CueWatch cues(33);
  ASSERT_NO_FATAL_FAILURE(start_watched(s, cues));

  expect_console(33, "freeze", 0, "flight frozen");
  EXPECT_TRUE(status_shows(33, "flight periodic FROZEN", std::chrono::seconds(20)));
  // Two seconds at rest, in a row (the fade is one).
  ASSERT_TRUE(cues.until_run_of(1000, CueWatch::at_rest, std::chrono::seconds(15)))
      << "the cues did not rest";

  expect_console(33, "resume", 0, "flight resumed");
  EXPECT_EQ(run_command(console(33, "status")).output.find("FROZEN"), std::string::npos);
  // The track's pulses come back.
  ASSERT_TRUE(cues.until_run_of(
      1, [](const msg::AircraftMotion& m) { return std::abs(m.specific_force()[0]) > 1.0; },
      std::chrono::seconds(15)))
      << "the track did not resume";
  const CueWatch::Summary sum = cues.summary();
  EXPECT_TRUE(sum.time_ran_on) << "sample time must run on while frozen";
  EXPECT_LT(sum.max_step_fy, 0.02) << "a step on freezing or resuming";
  EXPECT_LT(sum.max_step_rate, 0.003) << "a step on freezing or resuming";
  EXPECT_GT(sum.engaged_states, 100);
  EXPECT_EQ(sum.other_states, 0) << "the platform left ENGAGED: " << sum.first_other;
}

// Another scenario from the console: a bad file is refused with its reason and changes nothing;
// a good one is flown after the cues faded to rest, time running on, the platform engaged.
TEST(Console, AnotherScenarioIsFlownAfterAFadeToRest) {
  Suite s(34, "scenario");
  CueWatch cues(34);
  ASSERT_NO_FATAL_FAILURE(start_watched(s, cues));

  expect_console(34, "scenario /nonexistent.yaml", 1,
                 "refused: /nonexistent.yaml: cannot open file");
  // Nothing that is not a bounded regular file: a device that never ends (it made the flight
  // allocate without end), a FIFO nobody writes (it blocked the loader for good).
  expect_console(34, "scenario /dev/zero", 1, "refused: /dev/zero: not a regular file");
  const std::string fifo = s.dir() + "/fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_console(34, "scenario " + fifo, 1, "refused: " + fifo + ": not a regular file");
  EXPECT_TRUE(status_shows(34, "flight periodic", std::chrono::seconds(20)));

  expect_console(34, "scenario yaw-ramp", 0, "scenario yaw-ramp loaded");
  // The paper's yaw ramp: no specific force but gravity, a yaw rate and nothing else.
  ASSERT_TRUE(cues.until_run_of(
      50,
      [](const msg::AircraftMotion& m) {
        return m.body_rate()[2] != 0 && m.body_rate()[0] == 0 && m.specific_force()[0] == 0;
      },
      std::chrono::seconds(20)))
      << "the new scenario was not flown";
  EXPECT_TRUE(status_shows(34, "flight yaw-ramp", std::chrono::seconds(20)));
  const CueWatch::Summary sum = cues.summary();
  EXPECT_TRUE(sum.rest_seen) << "the switch happens at rest";
  // Faded out and in: a switch without the fade would step fy by up to 0.8 m/s^2 and p by up
  // to 0.1 rad/s.
  EXPECT_LT(sum.max_step_fy, 0.02);
  EXPECT_LT(sum.max_step_rate, 0.003);
  EXPECT_TRUE(sum.time_ran_on) << "sample time must run on across the switch";
  EXPECT_EQ(sum.other_states, 0) << "the platform left ENGAGED: " << sum.first_other;
}

TEST(Supervisor, APilotProfileChosenAtTheSessionStartIsInEffect) {
  Suite s(30, "pilot");
  s.start_ready("supervisor", {"--pilot", "classical"});
  const auto st = run_command(console(30, "status"));
  EXPECT_NE(st.output.find("| set CW |"), std::string::npos) << st.output;
  EXPECT_NE(st.output.find("| pilot classical | phase (no schedule)"), std::string::npos)
      << st.output;
  Child& bad = s.start("supervisor", {"--pilot", "nobody"});
  ASSERT_TRUE(bad.wait_exit(std::chrono::seconds(20)));
  EXPECT_EQ(bad.exit_code(), 1);
  EXPECT_NE(bad.output().find("pilots/nobody.yaml: cannot open file"), std::string::npos)
      << bad.output();
  // Another pilot chosen from the console: the profile's set and schedule take effect; a name
  // that is no profile, or a path, is refused and changes nothing.
  const CommandResult other = run_command(console(30, "pilot default"));
  ASSERT_EQ(other.exit_code, 0) << other.output;
  ASSERT_TRUE(status_shows(30, "| pilot default | phase ", std::chrono::seconds(10)));
  const auto now = run_command(console(30, "status"));
  EXPECT_EQ(now.output.find("phase (no schedule)"), std::string::npos) << now.output;
  EXPECT_EQ(now.output.find("set CW"), std::string::npos) << now.output;
  const CommandResult none = run_command(console(30, "pilot nobody"));
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("pilots/nobody.yaml: cannot open file"), std::string::npos)
      << none.output;
  const CommandResult path = run_command(console(30, "pilot ../washout/CW"));
  EXPECT_EQ(path.exit_code, 1) << path.output;
  EXPECT_NE(path.output.find("is not a profile name"), std::string::npos) << path.output;
  const CommandResult h = run_command(console(30, "history"));
  EXPECT_NE(h.output.find("pilot default: set "), std::string::npos) << h.output;
}

// The main job (motioncue-suite) with an instructor: a freeze longer than the whole scenario
// does not end the session (its end-of-scenario clock stands still while frozen), and another
// scenario chosen from the console is flown to its own end before the session ends, parked.
TEST(Console, TheMainJobWaitsOutAFreezeAndFliesAnotherScenarioToItsEnd) {
  Suite s(60, "main_job");
  const std::string first = s.short_scenario(8.0), second = s.periodic_scenario(6.0);
  Child& job = s.start("suite", {"--scenario", first, "--out", s.dir() + "/out"});
  ASSERT_TRUE(job.wait_for("started flight", std::chrono::seconds(60))) << job.output();
  ASSERT_TRUE(status_shows(60, "MOTION ENGAGED", std::chrono::seconds(30))) << job.output();
  ASSERT_EQ(run_command(console(60, "freeze")).exit_code, 0);
  std::this_thread::sleep_for(std::chrono::seconds(7));  // longer than the scenario has left
  EXPECT_TRUE(job.running()) << "the session ended while frozen:\n" << job.output();
  EXPECT_TRUE(status_shows(60, "MOTION ENGAGED", std::chrono::seconds(20))) << job.output();
  ASSERT_EQ(run_command(console(60, "resume")).exit_code, 0);
  const CommandResult sc = run_command(console(60, "scenario " + second));
  ASSERT_EQ(sc.exit_code, 0) << sc.output;
  ASSERT_TRUE(status_shows(60, "flight periodic", std::chrono::seconds(20))) << job.output();
  const auto flying = std::chrono::steady_clock::now();
  ASSERT_TRUE(job.wait_exit(std::chrono::seconds(60))) << job.output();
  const double flown =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - flying).count();
  EXPECT_GT(flown, 4.0) << "the session ended before the second scenario's end";
  EXPECT_EQ(job.exit_code(), 0) << job.output();
  EXPECT_NE(job.output().find("PARKED"), std::string::npos) << job.output();
  // The summary's counts are the services' own, from their samples (not scraped from logs).
  EXPECT_NE(job.output().find("  washout: 0 samples rejected, 0 filter resets, "),
            std::string::npos)
      << job.output();
  EXPECT_NE(job.output().find(" deadline misses; platform: "), std::string::npos) << job.output();
}

}  // namespace
}  // namespace motioncue::test
