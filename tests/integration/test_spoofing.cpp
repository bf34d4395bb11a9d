// The instructor's commands against a foreign participant on the domain (no --security): an ack
// spoofer that answers every motion command at once as if it were the platform, an extra reader
// of the command topic, a PlatformState spoofer beside a platform that is then killed, and
// parameter targets from a second writer. No command is reported done that the platform did not
// do, and a spoofed state never hides a dead platform.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <regex>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "motioncue/dds/participant.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/service/convert.hpp"
#include "suite_fixture.hpp"
#include "tmux.hpp"

namespace motioncue::test {
namespace {

using platform::Mode;

std::string console(int domain, const std::string& words) {
  return bin("motioncue-console") + " --domain " + std::to_string(domain) + " " + words;
}

// A foreign participant: reads every motion command and at once writes a PlatformState that
// answers it (on motioncue/platform_status, the copy of the state the instructor's tools follow),
// accepted, with the emergency stop latched and the base settling, as the real platform would if it
// had carried it out. Optionally it also writes such states on its own, at 250 Hz, ENGAGED, its
// tick restarting at 1.
class Spoofer {
 public:
  Spoofer(int domain, bool continuous)
      : part_(test_participant(domain, "spoofer")),
        out_(part_, bus::topic::kPlatformStatus, part_.stream_profile()),
        extra_(part_, bus::topic::kMotionCommand, "command"),
        in_(part_, bus::topic::kMotionCommand, "command",
            [this](const msg::MotionCommand& c) { answer(c); }) {
    if (continuous) beat_ = std::thread([this] { beat(); });
  }
  ~Spoofer() {
    in_.stop();
    stop_ = true;
    if (beat_.joinable()) beat_.join();
  }
  follow::WriterId writer() const { return out_.id(); }
  int answered() const { return answered_.load(); }

 private:
  void answer(const msg::MotionCommand& c) {
    std::lock_guard<std::mutex> lk(m_);
    service::answer(st_.ack(), c.id(), true, "");
    st_.emergency_stop(true);
    st_.mode(static_cast<msg::PlatformMode>(
        c.kind() == msg::MotionCommandKind::ENGAGE ? Mode::kEngaging : Mode::kSettling));
    write_locked();
    ++answered_;
  }
  void beat() {
    while (!stop_) {
      {
        std::lock_guard<std::mutex> lk(m_);
        st_.mode(static_cast<msg::PlatformMode>(Mode::kEngaged));
        st_.emergency_stop(false);
        write_locked();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(4));
    }
  }
  void write_locked() {
    st_.tick(++tick_);
    st_.header().seq(tick_);
    out_.write(st_);
  }
  bus::Participant part_;
  bus::Writer<msg::PlatformState, msg::PlatformStatePubSubType> out_;
  bus::Reader<msg::MotionCommand, msg::MotionCommandPubSubType> extra_;  // an extra reader too
  std::mutex m_;
  msg::PlatformState st_;
  unsigned long long tick_ = 0;
  std::atomic<int> answered_{0};
  std::atomic<bool> stop_{false};
  std::thread beat_;
  bus::Reader<msg::MotionCommand, msg::MotionCommandPubSubType> in_;  // last: stops first
};

// The real platform's state, as the test sees it: from every writer but the spoofer's.
class RealPlatform {
 public:
  RealPlatform(int domain, const follow::WriterId& spoofer)
      : part_(test_participant(domain, "observer")),
        in_(part_, bus::topic::kPlatformState, part_.stream_profile()),
        spoofer_(spoofer) {}
  // Waits up to `timeout` for a state of the real platform that satisfies `pred`.
  template <class Pred>
  bool shows(Pred pred, std::chrono::seconds timeout = std::chrono::seconds(20)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    msg::PlatformState st;
    do {
      while (in_.take(st))
        if (bus::writer_of(in_.info()) != spoofer_) last_ = st, have_ = true;
      if (have_ && pred(last_)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    } while (std::chrono::steady_clock::now() < end);
    return false;
  }

 private:
  bus::Participant part_;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> in_;
  follow::WriterId spoofer_;
  msg::PlatformState last_;
  bool have_ = false;
};

Mode mode(const msg::PlatformState& s) {
  return static_cast<Mode>(s.mode());
}

// The platform's log lines for motion commands: "motion command ID from ...: done|refused: ...".
std::vector<std::string> command_lines(const Child& platform) {
  std::vector<std::string> out;
  const std::string log = platform.output();
  static const std::regex line("motion command [0-9]+ from [^\n]*");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator();
       ++it)
    out.push_back(it->str());
  return out;
}

// 100 one-shot commands, engage, park, emergency stop and reset in turn, with an ack spoofer and
// an extra reader on the domain. Each is carried out (a new line of the platform's own log says
// so, and its state shows the effect) or refused by the platform (its log says why), or exits 3;
// none is reported done without being done. The first write reaches the platform in 95 or more.
TEST(Spoofing, NoOneShotCommandIsReportedDoneWithoutBeingDone) {
  Suite s(64, "ack_spoofer");
  Child& platform = s.start_ready("platform", {});
  Spoofer spoofer(64, /*continuous=*/false);
  RealPlatform real(64, spoofer.writer());
  ASSERT_TRUE(real.shows([](const msg::PlatformState& x) { return x.tick() > 0; }));
  const std::vector<std::pair<const char*, msg::MotionCommandKind>> cycle = {
      {"engage", msg::MotionCommandKind::ENGAGE},
      {"park", msg::MotionCommandKind::PARK},
      {"estop", msg::MotionCommandKind::EMERGENCY_STOP},
      {"reset", msg::MotionCommandKind::RESET_FAULT}};
  int done = 0, refused = 0, unconfirmed = 0, first_write = 0;
  for (int k = 0; k < 100; ++k) {
    const auto& [word, kind] = cycle[static_cast<std::size_t>(k) % cycle.size()];
    if (kind == msg::MotionCommandKind::RESET_FAULT || kind == msg::MotionCommandKind::ENGAGE) {
      ASSERT_TRUE(real.shows([](const msg::PlatformState& x) { return mode(x) == Mode::kParked; }))
          << "the base did not come to rest before " << word;
    }
    const std::size_t before = command_lines(platform).size();
    const CommandResult r = run_command(console(64, word));
    SCOPED_TRACE(std::string(word) + " #" + std::to_string(k) + ": " + r.output);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 3);
    first_write += r.output.find("written 1 time") != std::string::npos;
    // The platform's own log has a line for it (written by its logger thread within 50 ms): the
    // write reached it, whatever the console could confirm.
    std::vector<std::string> lines;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while ((lines = command_lines(platform)).size() == before &&
           std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_EQ(lines.size(), before + 1) << "the platform has no log line for it";
    if (r.exit_code == 3) {
      EXPECT_NE(r.output.find("not confirmed: "), std::string::npos);
      ++unconfirmed;
    } else if (r.exit_code == 0) {
      ++done;
      EXPECT_NE(lines.back().find(": done"), std::string::npos) << lines.back();
      EXPECT_TRUE(real.shows([&](const msg::PlatformState& x) {
        switch (kind) {
          case msg::MotionCommandKind::ENGAGE:
            return mode(x) == Mode::kEngaging || mode(x) == Mode::kEngaged;
          case msg::MotionCommandKind::EMERGENCY_STOP:
            return x.emergency_stop() && mode(x) != Mode::kEngaged;
          case msg::MotionCommandKind::RESET_FAULT:
            return !x.emergency_stop();
          default:
            return mode(x) != Mode::kEngaged;
        }
      })) << "reported done, but the platform's state does not show it";
    } else {
      ++refused;
      EXPECT_NE(lines.back().find("refused: "), std::string::npos) << lines.back();
    }
  }
  std::printf(
      "100 commands: %d done (%d written once), %d refused, %d not confirmed; the spoofer "
      "answered %d\n",
      done, first_write, refused, unconfirmed, spoofer.answered());
  EXPECT_GT(spoofer.answered(), 0) << "the spoofer never saw a command: nothing was tried";
  EXPECT_GE(first_write, 95);
}

// A PlatformState spoofer writes ENGAGED beside the real platform, which is then killed: the
// interactive console raises an alarm that names the second writer, and within 2.5 s of the kill
// it shows the motion mode as unknown, not the spoofer's ENGAGED. A one-shot command is not
// confirmed while two writers write the platform's state.
TEST(Spoofing, AStateSpooferNeverHidesADeadPlatform) {
  Suite s(65, "state_spoofer");
  Child& platform = s.start_ready("platform", {"--engage"});
  Tmux t(console(65, ""), 200, 50);
  ASSERT_TRUE(t.wait_for("MOTION ENGAGING", std::chrono::seconds(20)) ||
              t.wait_for("MOTION ENGAGED", std::chrono::seconds(20)))
      << t.screen();
  Spoofer spoofer(65, /*continuous=*/true);
  const std::string named = follow::writer_text(spoofer.writer());
  ASSERT_TRUE(t.wait_for("a second PlatformState writer " + named, std::chrono::seconds(10)))
      << t.screen();
  // A one-shot estop with both writing: confirmed only if the platform itself did it.
  RealPlatform real(65, spoofer.writer());
  ASSERT_TRUE(real.shows([](const msg::PlatformState& x) { return x.tick() > 0; }));
  for (int k = 0; k < 3; ++k) {
    const CommandResult r = run_command(console(65, k % 2 ? "reset" : "estop"));
    SCOPED_TRACE(r.output);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3 || (k % 2 && r.exit_code == 1));
    if (r.exit_code == 3) {
      EXPECT_NE(r.output.find("not confirmed: "), std::string::npos);
    }
    std::printf("%s: exit %d\n", k % 2 ? "reset" : "estop", r.exit_code);
    if (r.exit_code == 0 && k % 2 == 0) {
      EXPECT_TRUE(real.shows([](const msg::PlatformState& x) { return x.emergency_stop(); },
                             std::chrono::seconds(1)))
          << "reported stopped, but the platform is not";
    }
  }
  platform.kill9();
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(t.wait_for("MOTION ? (PLATFORM SILENT", std::chrono::seconds(5))) << t.screen();
  const double after =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("mode shown unknown %.2f s after the kill\n", after);
  EXPECT_LT(after, 2.5);
  EXPECT_EQ(t.first_line().find("MOTION ENGAGED"), std::string::npos) << t.first_line();
  EXPECT_NE(t.first_line().find("ALARM"), std::string::npos) << t.first_line();
  // And it stays so while the spoofer writes on.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  EXPECT_NE(t.first_line().find("MOTION ?"), std::string::npos) << t.first_line();
  t.type("q");
}

// Text from the wire, 100 kB long and with ESC, BEL and newlines in it (a forged log line after
// the newline), through the flight command's scenario and source and the motion command's
// source: the logs and the states get it bounded and escaped, with no control character.
TEST(Spoofing, HugeAndControlTextFromTheWireIsBoundedAndEscaped) {
  Suite s(67, "wire_text");
  Child& platform = s.start_ready("platform", {});
  Child& flight = s.start_ready("flight", {"--scenario", s.short_scenario(), "--repeat"});
  bus::Participant foreign(test_participant(67, "foreign"));
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> motion(
      foreign, bus::topic::kMotionCommand, "command");
  bus::Writer<msg::FlightCommand, msg::FlightCommandPubSubType> flights(
      foreign, bus::topic::kFlightCommand, "command");
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phase_in(
      foreign, bus::topic::kFlightPhase, "state");
  ASSERT_TRUE(eventually([&] { return motion.matched() >= 1 && flights.matched() >= 1; }));
  const std::string nasty =
      "x\x1b[2J\a\nmotioncue-platform: FORGED -> ENGAGED\n" + std::string(100'000, 'y');
  msg::MotionCommand mc;
  mc.id(7);
  mc.kind(static_cast<msg::MotionCommandKind>(99));  // refused: changes nothing
  mc.source(nasty);
  motion.write(mc);
  msg::FlightCommand fc;
  fc.id(8);
  fc.kind(msg::FlightCommandKind::SCENARIO);
  fc.scenario(nasty);  // no such file: refused, with the name in the reason
  fc.source(nasty);
  flights.write(fc);
  msg::FlightPhase ph;
  ASSERT_TRUE(eventually([&] { return phase_in.take(ph) && ph.ack().id() == 8; }));
  EXPECT_FALSE(ph.ack().accepted());
  const std::string reason = service::text_of(ph.ack().reason());
  EXPECT_LE(reason.size(), 4u * 200 + 40) << "bounded on the wire";
  const auto clean = [](const std::string& text) {
    for (char c : text)
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\n') || c == 0x7f) return false;
    return true;
  };
  EXPECT_TRUE(clean(reason)) << reason;
  ASSERT_TRUE(platform.wait_for("motion command 7 from", std::chrono::seconds(5)));
  ASSERT_TRUE(flight.wait_for("command 8 refused", std::chrono::seconds(5))) << flight.output();
  for (const Child* c : {&platform, &flight}) {
    const std::string log = c->output();
    EXPECT_TRUE(clean(log)) << "a control character in the log";
    EXPECT_EQ(log.find("\nmotioncue-platform: FORGED"), std::string::npos) << "a forged line";
    EXPECT_EQ(log.find(std::string(200, 'y')), std::string::npos) << "unbounded";
    EXPECT_NE(log.find("x\\x1b[2J\\x07\\x0amotioncue-platform: FORGE"), std::string::npos)
        << log.substr(0, 2000);
  }
}

// Parameter targets straight to the washout from a foreign writer (in bounds, a far higher
// revision): refused, with the writer in the washout's status and log, shown on the console's bar;
// the supervisor keeps control (its next change is taken).
TEST(Spoofing, ForeignParameterTargetsAreRefusedAndTheSupervisorKeepsControl) {
  Suite s(69, "foreign_targets");
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  Child& washout = s.start_ready("washout", {"--params", washout_config("AW4G")});
  bus::Participant foreign(test_participant(69, "foreign"));
  bus::Reader<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_in(
      foreign, bus::topic::kParamTargets, "state");
  bus::Reader<msg::ParamStatus, msg::ParamStatusPubSubType> status_in(
      foreign, bus::topic::kParamStatus, "state");
  bus::Writer<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_out(
      foreign, bus::topic::kParamTargets, "state");
  msg::ParamTargets valid;
  ASSERT_TRUE(eventually([&] { return targets_in.take(valid); }));
  ASSERT_TRUE(eventually([&] { return targets_out.matched() >= 1; }));  // the washout
  // And the washout follows the supervisor: it has taken its targets (without security the first
  // writer a washout hears is the one it follows, so the spoof waits until that is settled).
  msg::ParamStatus st;
  ASSERT_TRUE(eventually([&] {
    return status_in.take(st) && st.target_revision() == valid.revision() &&
           st.set_name() == valid.set_name();
  })) << "the washout did not take the supervisor's targets";
  msg::ParamTargets spoof = valid;
  spoof.revision(valid.revision() + 1000);
  spoof.set_name("FOREIGN-TARGETS");
  spoof.header().seq(1);
  targets_out.write(spoof);
  ASSERT_TRUE(eventually([&] {
    return status_in.take(st) &&
           st.rejected_reason().find(follow::writer_text(targets_out.id())) != std::string::npos;
  })) << "the washout did not refuse the foreign targets, naming their writer";
  EXPECT_NE(st.set_name(), "FOREIGN-TARGETS");
  EXPECT_EQ(st.target_revision(), valid.revision());
  EXPECT_TRUE(washout.wait_for("refused: the targets are the supervisor's writer's",
                               std::chrono::seconds(5)))
      << washout.output();
  const CommandResult bar = run_command(console(69, "status"));
  EXPECT_NE(bar.output.find("WASHOUT REFUSED revision " + std::to_string(spoof.revision())),
            std::string::npos)
      << bar.output;
  // The supervisor keeps control: its next change is taken.
  const CommandResult set = run_command(console(69, "set sway_roll.G1 4"));
  EXPECT_EQ(set.exit_code, 0) << set.output;
  ASSERT_TRUE(eventually([&] {
    return status_in.take(st) && st.target_revision() == valid.revision() + 1 &&
           st.rejected_reason().empty();
  })) << "the supervisor's change was not taken";
}

}  // namespace
}  // namespace motioncue::test
