// Multi-process tests of the distributed suite on loopback UDP. Each test has its own domain.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <thread>
#include <unordered_set>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "csv_table.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

const std::string kConfigs = MOTIONCUE_CONFIG_DIR;
const std::string kGeometry = kConfigs + "/platform/default.yaml";

std::string qos() {
  return kConfigs + "/qos/motioncue.xml";
}

// The test's own DDS view: platform state in, motion commands out.
class Instructor {
 public:
  explicit Instructor(int domain)
      : part_(test_participant(domain, "test-instructor")),
        state_(part_, bus::topic::kPlatformState, part_.stream_profile()),
        cmd_(part_, bus::topic::kMotionCommand, "command") {}

  // Latest platform state within `timeout` that satisfies `pred`.
  bool wait_state(const std::function<bool(const msg::PlatformState&)>& pred,
                  std::chrono::seconds timeout, msg::PlatformState* out = nullptr) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    msg::PlatformState s;
    while (std::chrono::steady_clock::now() < end) {
      while (state_.take(s)) {
        history_.push_back(s);
        if (pred(s)) {
          if (out) *out = s;
          return true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }
  void command(msg::MotionCommandKind kind) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (cmd_.matched() < 1 && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    msg::MotionCommand c;
    c.id(++id_);
    c.kind(kind);
    c.source("test");
    cmd_.write(c);
  }
  const std::vector<msg::PlatformState>& history() const { return history_; }
  // Every state there is now, into the history.
  void drain() {
    msg::PlatformState s;
    while (state_.take(s)) history_.push_back(s);
  }

 private:
  bus::Participant part_;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state_;
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> cmd_;
  std::vector<msg::PlatformState> history_;
  unsigned long long id_ = 0;
};

void start_chain(Suite& s, const std::string& params = "AW4G") {
  s.start_ready("supervisor", {"--params", washout_config(params)});
  s.start_ready("platform", {"--engage"});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config(params)});
}

// Starts the chain and the recorder, waits until the base is engaged, flies the short
// scenario, and lets the recorder end by itself once the chain's streams stopped.
void fly_recorded(Suite& s, Instructor& ins, const std::vector<std::string>& flight_extra = {}) {
  start_chain(s);
  Child& rec = s.start_ready("record", {"--out", s.dir() + "/rec", "--idle", "1.5"});
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::ENGAGED; },
      std::chrono::seconds(30)))
      << "the platform did not engage";
  std::vector<std::string> args{"--scenario", s.short_scenario(), "--wait-subscribers", "2"};
  args.insert(args.end(), flight_extra.begin(), flight_extra.end());
  Child& flight = s.start("flight", args);
  ASSERT_TRUE(flight.wait_exit(std::chrono::seconds(60))) << flight.output();
  EXPECT_EQ(flight.exit_code(), 0) << flight.output();
  EXPECT_NE(flight.output().find("published 2001 samples"), std::string::npos) << flight.output();
  ASSERT_TRUE(rec.wait_exit(std::chrono::seconds(30))) << "the recorder did not go idle";
  s.stop_all();
}

TEST(Suite, AScenarioReachesThePlatformThroughEveryStage) {
  Suite s(21, "delivers");
  s.reliable_streams();  // the recording must hold every sample to count them
  Instructor ins(21);
  ASSERT_NO_FATAL_FAILURE(fly_recorded(s, ins));
  const Table motion = read_table(s.dir() + "/rec/aircraft_motion.csv");
  const Table pose = read_table(s.dir() + "/rec/platform_pose.csv");
  const Table cmd = read_table(s.dir() + "/rec/actuator_command.csv");
  const Table state = read_table(s.dir() + "/rec/platform_state.csv");
  EXPECT_EQ(motion.rows, 2001u);
  EXPECT_EQ(pose.rows, 2001u);
  EXPECT_EQ(cmd.rows, 2001u);
  // The engaged platform followed the commands of this scenario, to the last one. (Its servo
  // loop takes the newest command each tick, so it need not see every one.)
  double last_seq = 0, received = 0;
  for (std::size_t i = 0; i < state.rows; ++i) {
    last_seq = std::max(last_seq, state["command_seq"][i]);
    received = std::max(received, state["commands_received"][i]);
  }
  EXPECT_EQ(last_seq, 2001);
  EXPECT_GT(received, 0.5 * 2001);
  // A state at least every 4 servo ticks (--state-rate 250 at 1 kHz), each listing the
  // commands taken since the one before: every command taken is in one.
  ASSERT_GT(state.rows, 1u);
  for (std::size_t i = 1; i < state.rows; ++i) {
    ASSERT_EQ(state["commands_received"][i] - state["commands_received"][i - 1], state["taken"][i])
        << i;
    ASSERT_GE(state["tick"][i] - state["tick"][i - 1], 1) << i;
    ASSERT_LE(state["tick"][i] - state["tick"][i - 1], 4) << i;
  }
  for (std::size_t i = 0; i < state.rows; ++i)
    for (int a = 1; a <= 6; ++a) ASSERT_TRUE(std::isfinite(state["m" + std::to_string(a)][i]));
}

TEST(Suite, TheDistributedChainComputesWhatTheOfflineRunnerComputes) {
  Suite s(22, "equivalence");
  s.reliable_streams();  // "with no sample lost": the comparison needs every sample
  Instructor ins(22);
  const std::string dumped = s.dir() + "/dumped.csv";
  ASSERT_NO_FATAL_FAILURE(fly_recorded(s, ins, {"--dump-track", dumped}));

  const std::string off = s.dir() + "/offline.csv";
  const auto r =
      run_command(bin("offline/motioncue-offline") + " --input " + dumped + " --params " +
                  washout_config("AW4G") + " --geometry " + kGeometry + " --output " + off);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Table o = read_table(off);
  const Table pose = read_table(s.dir() + "/rec/platform_pose.csv");
  const Table cmd = read_table(s.dir() + "/rec/actuator_command.csv");
  ASSERT_EQ(pose.rows, o.rows) << "a sample was lost: the comparison needs them all";
  ASSERT_EQ(cmd.rows, o.rows);
  double worst_pose = 0, worst_len = 0;
  for (std::size_t i = 0; i < pose.rows; ++i) {
    const auto k = static_cast<std::size_t>(pose["seq"][i]) - 1;
    ASSERT_EQ(pose["t"][i], o["t"][k]);
    for (const char* c :
         {"sx", "sy", "sz", "roll", "pitch", "yaw", "fpx", "fpy", "fpz", "P_x1", "P_y4", "P_z1"})
      worst_pose = std::max(worst_pose, std::abs(pose[c][i] - o[c][k]));
    const auto j = static_cast<std::size_t>(cmd["seq"][i]) - 1;
    for (int a = 1; a <= 6; ++a) {
      const std::string l = "l" + std::to_string(a);
      worst_len = std::max(worst_len, std::abs(cmd[l][i] - o[l][j]));
    }
    ASSERT_EQ(cmd["limited"][i], o["limited"][j]);
  }
  EXPECT_LT(worst_pose, 1e-9);
  EXPECT_LT(worst_len, 1e-9);
}

// Waits until the faulted base has settled to park on its own, then checks every state seen:
// nothing non-finite, and no setpoint step (no faster than the command speed limit, 0.5 m/s
// in the default geometry, between any two states).
void expect_settled_without_a_step(Instructor& ins) {
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::FAULT && std::abs(x.setpoint()[0] - 0.727) < 1e-9;
      },
      std::chrono::seconds(60)));
  const auto& h = ins.history();
  const double vmax = 0.5;  // m/s
  for (std::size_t i = 1; i < h.size(); ++i) {
    const auto ticks = static_cast<double>(h[i].tick() - h[i - 1].tick());
    for (std::size_t a = 0; a < 6; ++a) {
      ASSERT_TRUE(std::isfinite(h[i].setpoint()[a]) && std::isfinite(h[i].measured()[a]));
      ASSERT_LE(std::abs(h[i].setpoint()[a] - h[i - 1].setpoint()[a]),
                vmax * 1e-3 * ticks * (1 + 1e-9) + 1e-12)
          << "setpoint step at state " << i;
    }
  }
}

const auto kEngaged = [](const msg::PlatformState& s) {
  return s.mode() == msg::PlatformMode::ENGAGED;
};

// Kill -9 one stage mid-scenario: the platform settles on its own without a step and nothing
// non-finite reaches it; restart the stage and the suite resumes.
void kill_and_restart(int domain, const std::string& victim) {
  Suite s(domain, "kill_" + victim);
  Instructor ins(domain);
  s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  s.start_ready("platform", {"--engage"});
  Child* actuators = &s.start_ready("actuators", {});
  Child* washout = &s.start_ready("washout", {"--params", washout_config("AW4G")});
  s.start("flight", {"--scenario", s.short_scenario(), "--wait-subscribers", "1", "--repeat"});

  msg::PlatformState st;
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > 200;
      },
      std::chrono::seconds(30), &st))
      << "the suite never ran";
  (victim == "washout" ? washout : actuators)->kill9();

  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::FAULT; },
      std::chrono::seconds(5), &st))
      << "the platform did not notice";
  EXPECT_EQ(service::text_of(st.fault()), "actuator commands stopped");
  ASSERT_NO_FATAL_FAILURE(expect_settled_without_a_step(ins));

  // Restart the killed stage; the instructor resets the fault and engages: the suite resumes.
  if (victim == "washout")
    s.start_ready("washout", {"--params", washout_config("AW4G")});
  else
    s.start_ready("actuators", {});
  ins.command(msg::MotionCommandKind::RESET_FAULT);
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::PARKED; },
      std::chrono::seconds(10)));
  ins.command(msg::MotionCommandKind::ENGAGE);
  const unsigned long long before = st.commands_received();
  ASSERT_TRUE(ins.wait_state(
      [before](const msg::PlatformState& x) {
        return (x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > before + 500) ||
               x.faults() > 1;
      },
      std::chrono::seconds(60), &st))
      << "the suite did not resume";
  EXPECT_EQ(st.faults(), 1u) << "a second fault: " << service::text_of(st.fault());
}

TEST(Suite, KillingTheWashoutSettlesThePlatformAndARestartResumes) {
  kill_and_restart(23, "washout");
}
TEST(Suite, KillingTheActuatorsSettlesThePlatformAndARestartResumes) {
  kill_and_restart(24, "actuators");
}

// A non-finite aircraft sample (the flight model broken) must not leave the base ENGAGED on a
// frozen pose: the washout refuses it and flags its poses, the actuator block holds them off
// and flags its commands, the platform faults with that reason in its state and settles.
TEST(Suite, ANonFiniteAircraftSampleSettlesThePlatformWithItsReason) {
  Suite s(40, "nonfinite");
  Instructor ins(40);
  s.start_ready("platform", {"--engage"});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  ASSERT_TRUE(ins.wait_state(kEngaged, std::chrono::seconds(30))) << "the base did not engage";

  // The test is the flight model: level flight at 500 Hz, one NaN sample at 1 s, then level.
  bus::ParticipantOptions o;
  o.domain = 40;
  o.qos_file = qos();
  o.name = "test-flight";
  bus::Participant part(o);
  bus::Writer<msg::AircraftMotion, msg::AircraftMotionPubSubType> out(
      part, bus::topic::kAircraftMotion, part.stream_profile());
  const auto match_end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (out.matched() < 1 && std::chrono::steady_clock::now() < match_end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(out.matched(), 1) << "the washout never matched";
  std::atomic<bool> done{false};
  std::thread flight([&] {
    msg::AircraftMotion m;
    m.specific_force({0, 0, -9.80665});
    std::int64_t next = runtime::monotonic_ns();
    for (unsigned long long k = 1; k <= 5000 && !done; ++k) {
      m.header().seq(k);
      m.header().sample_time_s(static_cast<double>(k - 1) / 500);
      m.specific_force()[1] = k == 500 ? std::nan("") : 0.0;
      m.header().origin_stamp_ns(runtime::monotonic_ns());
      m.header().stamp_ns(m.header().origin_stamp_ns());
      out.write(m);
      next += 2'000'000;
      runtime::sleep_until_ns(next);
    }
  });
  msg::PlatformState st;
  const bool faulted = ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::FAULT; },
      std::chrono::seconds(15), &st);
  done = true;
  flight.join();
  ASSERT_TRUE(faulted) << "the platform stayed engaged after a non-finite aircraft sample";
  EXPECT_EQ(service::text_of(st.fault()), "actuator command flagged faulty upstream");
  // Engaged and following up to the bad sample; nothing non-finite was ever written.
  std::uint64_t received_engaged = 0;
  for (const auto& h : ins.history()) {
    if (h.mode() == msg::PlatformMode::ENGAGED)
      received_engaged = std::max(received_engaged, h.commands_received());
    for (std::size_t a = 0; a < 6; ++a) ASSERT_TRUE(std::isfinite(h.setpoint()[a]));
    EXPECT_EQ(h.setpoint_clips(), 0u);
  }
  EXPECT_GT(received_engaged, 200u) << "the base was not following before the bad sample";
  // It settles on its own.
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::FAULT && std::abs(x.setpoint()[0] - 0.727) < 1e-9;
      },
      std::chrono::seconds(60)));
}

// The platform process itself held up (SIGSTOP for 0.5 s, as a starved or stopped process would
// be): its watchdog counts servo ticks, which stopped too, so the loop measures its own gap. It
// faults, and settles from where it was without catching up: no setpoint step.
TEST(Suite, AStalledPlatformFaultsWithoutCatchingUp) {
  Suite s(44, "stall");
  Instructor ins(44);
  Child& platform = s.start_ready("platform", {"--engage"});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  s.start("flight", {"--scenario", s.periodic_scenario(), "--repeat"});
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > 500;
      },
      std::chrono::seconds(40)))
      << "the chain never ran";
  ::kill(platform.pid(), SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(platform.pid(), SIGCONT);
  msg::PlatformState st;
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::FAULT; },
      std::chrono::seconds(5), &st))
      << "the platform did not notice its own stall";
  EXPECT_EQ(service::text_of(st.fault()), "servo loop stalled");
  ASSERT_NO_FATAL_FAILURE(expect_settled_without_a_step(ins));
}

// A motion command of a kind the platform does not know (a foreign writer; 99 is no kind) is
// refused with its reason, not acknowledged as done; and the servo loop's log line still comes
// (it is printed by the logger thread, never by the loop).
TEST(Suite, AnUnknownMotionCommandKindIsRefused) {
  Suite s(45, "unknown_kind");
  Instructor ins(45);
  Child& platform = s.start_ready("platform", {});
  ins.command(static_cast<msg::MotionCommandKind>(99));
  msg::PlatformState st;
  ASSERT_TRUE(ins.wait_state([](const msg::PlatformState& x) { return x.ack().id() == 1; },
                             std::chrono::seconds(20), &st))
      << "no answer";
  EXPECT_FALSE(st.ack().accepted());
  EXPECT_EQ(service::text_of(st.ack().reason()), "unknown motion command kind 99");
  EXPECT_EQ(st.mode(), msg::PlatformMode::PARKED);  // nothing happened
  EXPECT_TRUE(platform.wait_for(
      "motion command 1 from unauthenticated (says test): refused: unknown motion "
      "command kind 99",
      std::chrono::seconds(5)))
      << platform.output();
}

// The platform's status (what the instructor's tools follow) is its state at 25 Hz, and at once
// with every state that answers a command or changes the mode: each status is a state of the
// stream, tick for tick; no two are more than 40 servo ticks (1 kHz / 25 Hz) apart; and every
// state that shows a new answer or a new mode went out as a status too, so that no answer waits
// for the slower copy. Reliable streams: the test sees every sample of both.
TEST(Suite, ThePlatformStatusIsItsStateAt25HzAndAtOnceOnEveryAnswerAndMode) {
  struct Seen {
    unsigned long long tick, ack;
    msg::PlatformMode mode;
    bool operator==(const Seen& o) const {
      return tick == o.tick && ack == o.ack && mode == o.mode;
    }
  };
  std::mutex m;
  std::vector<Seen> states, statuses;
  const auto keep = [&](std::vector<Seen>& into) {
    return [&m, &into](const msg::PlatformState& x) {
      std::lock_guard<std::mutex> lk(m);
      into.push_back({x.tick(), x.ack().id(), x.mode()});
    };
  };
  const auto count = [&](const std::vector<Seen>& v) {
    std::lock_guard<std::mutex> lk(m);
    return v.size();
  };
  Suite s(91, "platform_status");
  bus::ParticipantOptions o = test_participant(91, "status-watch");
  o.reliable_streams = true;
  bus::Participant part(o);
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state_in(
      part, bus::topic::kPlatformState, part.stream_profile(), keep(states));
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> status_in(
      part, bus::topic::kPlatformStatus, part.stream_profile(), keep(statuses));
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> cmd(
      part, bus::topic::kMotionCommand, "command");
  s.start_ready("platform", {"--streams", "reliable"});
  ASSERT_TRUE(eventually([&] { return count(statuses) >= 10 && cmd.matched() >= 1; }));
  const auto mode_now = [&] {
    std::lock_guard<std::mutex> lk(m);
    return statuses.back().mode;
  };
  msg::MotionCommand c;
  c.source("test");
  c.id(1), c.kind(msg::MotionCommandKind::ENGAGE), cmd.write(c);
  ASSERT_TRUE(eventually([&] { return mode_now() == msg::PlatformMode::ENGAGED; },
                         std::chrono::seconds(30)));
  c.id(2), c.kind(msg::MotionCommandKind::PARK), cmd.write(c);
  ASSERT_TRUE(eventually([&] { return mode_now() == msg::PlatformMode::PARKED; },
                         std::chrono::seconds(30)));
  const std::size_t parked_at = count(statuses);
  ASSERT_TRUE(eventually([&] { return count(statuses) >= parked_at + 10; }));
  state_in.stop(), status_in.stop();

  const std::unordered_set<unsigned long long> status_ticks = [&] {
    std::unordered_set<unsigned long long> t;
    for (const Seen& x : statuses) t.insert(x.tick);
    return t;
  }();
  std::size_t same = 0, changes = 0, sent_at_once = 0;
  for (const Seen& x : statuses) same += std::find(states.begin(), states.end(), x) != states.end();
  for (std::size_t i = 1; i < states.size(); ++i) {
    const Seen& x = states[i];
    if (x.tick < statuses.front().tick || x.tick > statuses.back().tick) continue;
    if (x.ack == states[i - 1].ack && x.mode == states[i - 1].mode) continue;
    ++changes;
    sent_at_once += status_ticks.count(x.tick);
  }
  unsigned long long widest = 0;
  for (std::size_t i = 1; i < statuses.size(); ++i)
    widest = std::max(widest, statuses[i].tick - statuses[i - 1].tick);
  std::printf("%zu states, %zu statuses (%zu of them states), %zu answers and modes, %zu at once\n",
              states.size(), statuses.size(), same, changes, sent_at_once);
  EXPECT_EQ(same, statuses.size()) << "a status that is no state of the stream";
  // Engage's answer with ENGAGING, ENGAGED, park's answer with SETTLING, PARKED.
  EXPECT_GE(changes, 4u) << "two answers and two modes at least";
  EXPECT_EQ(sent_at_once, changes) << "an answer or a mode that waited for the status's period";
  EXPECT_LE(widest, 40u) << "statuses further apart than 1 kHz / 25 Hz";
  const unsigned long long span = statuses.back().tick - statuses.front().tick;
  EXPECT_LE(statuses.size(), span / 40 + changes + 1) << "more statuses than 25 Hz and changes";
}

// A restarted flight model starts its sample time at 0 again, with a new epoch: every stage
// follows it at once. (Before epochs, the washout dropped every sample as old until the new
// time passed the old, and the actuators with it.) Killed, the flight leaves the base to fault
// and settle; restarted, a reset and an engage bring the chain back.
TEST(Suite, ARestartedFlightModelIsFollowedAtOnce) {
  Suite s(48, "flight_restart");
  Instructor ins(48);
  start_chain(s);
  bus::Participant watch(test_participant(48, "watch"));
  std::atomic<double> earliest_pose{1e300}, earliest_command{1e300};
  std::atomic<bool> restarted{false};
  const auto note = [&](std::atomic<double>& earliest, double t) {
    if (restarted && t < earliest) earliest = t;
  };
  bus::Reader<msg::PlatformPose, msg::PlatformPosePubSubType> poses(
      watch, bus::topic::kPlatformPose, watch.stream_profile(),
      [&](const msg::PlatformPose& p) { note(earliest_pose, p.header().sample_time_s()); });
  bus::Reader<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> commands(
      watch, bus::topic::kActuatorCommand, watch.stream_profile(),
      [&](const msg::ActuatorCommand& c) { note(earliest_command, c.header().sample_time_s()); });

  Child* flight = &s.start("flight", {"--scenario", s.periodic_scenario(), "--repeat"});
  msg::PlatformState st;
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.command_sample_time_s() > 4;
      },
      std::chrono::seconds(40), &st))
      << "the suite never ran long enough";
  flight->kill9();
  const double t_old = st.command_sample_time_s();
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::FAULT; },
      std::chrono::seconds(5), &st));
  restarted = true;
  flight = &s.start("flight", {"--scenario", s.periodic_scenario(), "--repeat"}, "_again");
  // Followed from its start: poses and commands of times the old stream had long passed.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while ((earliest_pose > 1.0 || earliest_command > 1.0) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_LT(earliest_pose.load(), 1.0) << "the washout did not follow (old time " << t_old << ")";
  EXPECT_LT(earliest_command.load(), 1.0) << "the actuators did not follow";

  // Reset once the base has settled (refused while it still settles), then engage.
  for (int k = 0; k < 30 && st.mode() != msg::PlatformMode::PARKED; ++k) {
    ins.command(msg::MotionCommandKind::RESET_FAULT);
    ins.wait_state(
        [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::PARKED; },
        std::chrono::seconds(1), &st);
  }
  ASSERT_EQ(st.mode(), msg::PlatformMode::PARKED);
  ins.command(msg::MotionCommandKind::ENGAGE);
  const unsigned long long before = st.commands_received();
  EXPECT_TRUE(ins.wait_state(
      [&](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > before + 500;
      },
      std::chrono::seconds(30), &st))
      << "the base did not follow the restarted flight";
  EXPECT_EQ(st.faults(), 1u) << service::text_of(st.fault());
  poses.stop();
  commands.stop();
}

// One aircraft-motion-derived sample from a foreign writer, stamped 1e12 s, must not wedge the
// stage that takes it: the actuators follow the real stream again within three samples, and the
// base stays engaged.
TEST(Suite, OnePoseFromTheFarFutureDoesNotWedgeTheActuators) {
  Suite s(49, "future_pose");
  Instructor ins(49);
  start_chain(s);
  s.start("flight", {"--scenario", s.periodic_scenario(), "--repeat"});
  bus::Participant foreign(test_participant(49, "foreign"));
  bus::Reader<msg::PlatformPose, msg::PlatformPosePubSubType> poses(
      foreign, bus::topic::kPlatformPose, foreign.stream_profile());
  bus::Writer<msg::PlatformPose, msg::PlatformPosePubSubType> inject(
      foreign, bus::topic::kPlatformPose, foreign.stream_profile());
  msg::PlatformState st;
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > 500;
      },
      std::chrono::seconds(40), &st));
  msg::PlatformPose p;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!poses.take(p) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  while (inject.matched() < 2 && std::chrono::steady_clock::now() < until)  // the actuators too
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  p.header().sample_time_s(1e12);  // a real pose, stamped far ahead
  inject.write(p);
  const unsigned long long before = st.commands_received();
  ASSERT_TRUE(ins.wait_state(
      [&](const msg::PlatformState& x) {
        return x.commands_received() > before + 1000 || x.mode() != msg::PlatformMode::ENGAGED;
      },
      std::chrono::seconds(20), &st));
  EXPECT_EQ(st.mode(), msg::PlatformMode::ENGAGED) << "faulted: " << service::text_of(st.fault());
  EXPECT_GT(st.commands_received(), before + 1000) << "the actuators wedged";
}

// A second writer of actuator commands (without --security, anyone can be one) competing with
// the actuators service: its commands, alternating between the ends of the stroke, are dropped
// and counted while the actuators' stream is live; the base follows the actuators only, stays
// engaged and never takes a command of the intruder's (whose seq numbers start at 10^9).
TEST(Suite, ASecondWriterOfActuatorCommandsIsNotFollowed) {
  Suite s(54, "second_writer");
  Instructor ins(54);
  start_chain(s);
  s.start("flight", {"--scenario", s.periodic_scenario(), "--repeat"});
  msg::PlatformState st;
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > 500;
      },
      std::chrono::seconds(40), &st));
  const platform::Geometry g = config::load_geometry(kGeometry);
  bus::Participant foreign(test_participant(54, "second-writer"));
  bus::Writer<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> shake(
      foreign, bus::topic::kActuatorCommand, foreign.stream_profile());
  msg::ActuatorCommand c;
  unsigned long long followed_foreign = 0;
  for (int k = 0; k < 1000; ++k) {  // 2 s at 500 Hz
    c.header().seq(1'000'000'000ull + static_cast<unsigned long long>(k));
    c.header().sample_time_s(1e6 + k * 0.002);
    c.length().fill(k % 2 ? g.max_length - 0.01 : g.min_length + 0.01);
    shake.write(c);
    ins.drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(ins.wait_state([](const msg::PlatformState& x) { return x.foreign_commands() > 500; },
                             std::chrono::seconds(5), &st));
  for (const msg::PlatformState& x : ins.history())
    followed_foreign += x.command_seq() >= 1'000'000'000ull;
  EXPECT_EQ(followed_foreign, 0u) << "the base took the second writer's commands";
  EXPECT_GT(st.foreign_commands(), 500u);
  EXPECT_EQ(st.mode(), msg::PlatformMode::ENGAGED) << service::text_of(st.fault());
  EXPECT_EQ(st.faults(), 0u);
}

// The followed writer's own stream is checked too. A stand-in for the actuators service sends
// neutral commands; between them it repeats a seq and sends one gone 50 back (each with a newer
// sample time, so that only the seq tells): dropped and counted, the base stays engaged and
// never takes one. Ten seq numbers skipped are counted as lost. Then a 5 cm jump in 2 ms
// (25 m/s, which the actuator block never sends) faults the base with that reason.
TEST(Suite, TheFollowedWritersRepeatsAndJumpsAreRefused) {
  Suite s(55, "sequence");
  Instructor ins(55);
  s.start_ready("platform", {"--engage"});
  const platform::Geometry g = config::load_geometry(kGeometry);
  bus::Participant own(test_participant(55, "stand-in-actuators"));
  bus::Writer<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> out(
      own, bus::topic::kActuatorCommand, own.stream_profile());
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (out.matched() < 1 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(out.matched(), 1u);
  msg::ActuatorCommand c;
  double t = 0;
  unsigned long long seq = 0;
  const auto send = [&](unsigned long long sq, double time, const platform::Lengths& l) {
    c.header().seq(sq);
    c.header().sample_time_s(time);
    c.length(l);
    out.write(c);
  };
  // Neutral commands at 500 Hz until `pred` holds of the newest state (or `seconds` pass).
  const auto send_until = [&](const std::function<bool(const msg::PlatformState&)>& pred,
                              double seconds, int extra_per_tick) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      send(++seq, t += 0.002, g.neutral);
      if (extra_per_tick > 0) send(seq, t + 0.0005, g.neutral);      // a repeat
      if (extra_per_tick > 1) send(seq - 50, t + 0.001, g.neutral);  // gone back
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      ins.drain();
      if (!ins.history().empty() && pred(ins.history().back())) return true;
    }
    return false;
  };
  ASSERT_TRUE(send_until(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > 300;
      },
      30, 0))
      << "the base did not engage on the stand-in's commands";
  const std::size_t from = ins.history().size();
  send_until([](const msg::PlatformState&) { return false; }, 0.8, 2);  // 400 of each
  seq += 10;                                                            // ten lost
  ASSERT_TRUE(
      send_until([](const msg::PlatformState& x) { return x.lost_commands() >= 10; }, 5, 0));
  const msg::PlatformState st = ins.history().back();
  EXPECT_EQ(st.mode(), msg::PlatformMode::ENGAGED) << service::text_of(st.fault());
  EXPECT_EQ(st.faults(), 0u);
  EXPECT_GT(st.out_of_sequence_commands(), 600u);  // of 800, on a best-effort stream
  EXPECT_GE(st.lost_commands(), 10u);
  unsigned long long last = 0, backwards = 0;
  for (std::size_t k = from; k < ins.history().size(); ++k) {
    const msg::PlatformState& x = ins.history()[k];
    for (std::size_t i = 0; i < x.taken_count(); ++i) {
      backwards += x.taken_seq()[i] <= last;
      last = x.taken_seq()[i];
    }
  }
  EXPECT_EQ(backwards, 0u) << "the base took a repeated or backward command";
  platform::Lengths jump = g.neutral;
  jump[2] += 0.05;
  send(++seq, t += 0.002, jump);
  msg::PlatformState fault;
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::FAULT; },
      std::chrono::seconds(5), &fault));
  EXPECT_EQ(service::text_of(fault.fault()), "actuator command jumps faster than the base moves");
  EXPECT_EQ(fault.jump_commands(), 1u);
}

// No writer or reader uses data sharing (every profile turns it off): nothing waits on a dead
// reader's lock, and a process killed with -9 leaves no fast_datasharing_* segment in /dev/shm.
TEST(Suite, ProcessesKilledLeaveNothingInDevShm) {
  const auto start = std::chrono::system_clock::now();
  Suite s(53, "devshm");
  Instructor ins(53);
  start_chain(s);
  s.start("flight", {"--scenario", s.periodic_scenario(), "--repeat"});
  Child& rec = s.start_ready("record", {"--out", s.dir() + "/rec"});
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) {
        return x.mode() == msg::PlatformMode::ENGAGED && x.commands_received() > 200;
      },
      std::chrono::seconds(40)));
  rec.kill9();
  s.stop_all();
  const CommandResult r = run_command(
      "find /dev/shm -maxdepth 1 -name 'fast_datasharing_*' -newermt '@" +
      std::to_string(
          std::chrono::duration_cast<std::chrono::seconds>(start.time_since_epoch()).count()) +
      "'");
  EXPECT_EQ(r.output, "") << "data-sharing segments made since the test started";
}

// A suite over shared memory killed with SIGKILL leaves Fast DDS's files in /dev/shm (3.3 MB of
// them); the next start reclaims them (nothing holds their locks), and a clean stop reclaims what
// its own peers left. After two more runs nothing made since the test started is left. (No other
// test uses the shared-memory transport, so every such file is this test's.)
TEST(Suite, AKilledSharedMemorySuiteLeavesNothingOnceRunAgain) {
  const auto since = std::chrono::duration_cast<std::chrono::seconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count() -
                     1;
  const auto left = [since] {
    const CommandResult r =
        run_command("find /dev/shm -maxdepth 1 -name '*fastrtps_*' -newermt '@" +
                    std::to_string(since) + "' | wc -l");
    return std::stoi(r.output);
  };
  Suite s(68, "shm_kill");
  const std::string scenario = s.periodic_scenario();
  const auto run_until_flying = [&](const std::string& out) -> Child& {
    Child& c = s.start("suite", {"--transport", "shm", "--scenario", scenario, "--out", out});
    EXPECT_TRUE(c.wait_for("ENGAG", std::chrono::seconds(40))) << c.output();
    return c;
  };
  run_until_flying(s.dir() + "/run1").kill9();
  const int after_kill = left();
  std::printf("files a SIGKILL left in /dev/shm: %d\n", after_kill);
  EXPECT_GT(after_kill, 0) << "nothing to reclaim: the test would show nothing";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // past the reclaim's age guard
  Child& second = run_until_flying(s.dir() + "/run2");
  EXPECT_TRUE(second.output().find("motioncue-suite: reclaimed ") != std::string::npos)
      << second.output();
  second.stop(std::chrono::seconds(20));
  run_until_flying(s.dir() + "/run3").stop(std::chrono::seconds(20));
  EXPECT_EQ(left(), 0) << run_command("ls -la /dev/shm").output;
}

// The platform's local stop input (a hardwired button on its own computer): pressed, the base
// stops and refuses to engage, whatever comes over DDS; released, it engages again; a stop input
// that cannot be read counts as pressed.
TEST(Suite, TheLocalStopInputStopsTheBaseAndKeepsItStopped) {
  Suite s(46, "local_stop");
  Instructor ins(46);
  const std::string button = s.dir() + "/stop_button";
  std::ofstream(button) << "0\n";
  Child& platform = s.start_ready("platform", {"--engage", "--stop-input", button});
  ASSERT_TRUE(ins.wait_state(kEngaged, std::chrono::seconds(20))) << platform.output();

  std::ofstream(button) << "1\n";
  msg::PlatformState st;
  ASSERT_TRUE(ins.wait_state([](const msg::PlatformState& x) { return x.local_stop(); },
                             std::chrono::seconds(5), &st))
      << platform.output();
  EXPECT_EQ(st.mode(), msg::PlatformMode::SETTLING) << "pressed: settling to park";
  ins.command(msg::MotionCommandKind::ENGAGE);
  ASSERT_TRUE(ins.wait_state([](const msg::PlatformState& x) { return x.ack().id() == 1; },
                             std::chrono::seconds(10), &st));
  EXPECT_FALSE(st.ack().accepted());
  EXPECT_EQ(service::text_of(st.ack().reason()), "the local stop input is active");
  ASSERT_TRUE(ins.wait_state(
      [](const msg::PlatformState& x) { return x.mode() == msg::PlatformMode::PARKED; },
      std::chrono::seconds(20)))
      << "the base did not settle to park";

  std::ofstream(button) << "0\n";
  ASSERT_TRUE(ins.wait_state([](const msg::PlatformState& x) { return !x.local_stop(); },
                             std::chrono::seconds(5)));
  ins.command(msg::MotionCommandKind::ENGAGE);
  ASSERT_TRUE(ins.wait_state(kEngaged, std::chrono::seconds(20))) << "released: it engages";

  ::unlink(button.c_str());  // the wire cut: fails safe
  ASSERT_TRUE(ins.wait_state([](const msg::PlatformState& x) { return x.local_stop(); },
                             std::chrono::seconds(5), &st));
  EXPECT_EQ(st.mode(), msg::PlatformMode::SETTLING);
  EXPECT_TRUE(platform.wait_for("local stop input unreadable: stopping (fails safe)",
                                std::chrono::seconds(5)))
      << platform.output();
}

TEST(Suite, ServicesRefuseBadConfigurationWithAClearMessage) {
  Suite s(25, "badconfig");
  Child& w = s.start("washout", {"--params", "/nonexistent.yaml"});
  ASSERT_TRUE(w.wait_exit(std::chrono::seconds(20)));
  EXPECT_EQ(w.exit_code(), 1);
  EXPECT_NE(w.output().find("motioncue-washout: /nonexistent.yaml: cannot open file"),
            std::string::npos)
      << w.output();
  Child& p = s.start("platform", {"--rate", "5"});
  ASSERT_TRUE(p.wait_exit(std::chrono::seconds(20)));
  EXPECT_EQ(p.exit_code(), 2);
  Child& d = s.start("flight", {"--domain", "500"});
  ASSERT_TRUE(d.wait_exit(std::chrono::seconds(20)));
  EXPECT_NE(d.exit_code(), 0);
  const std::string cfg = s.dir() + "/bad.yaml";
  std::ofstream(cfg) << "rate: 500\nspeed: 3\n";
  Child& c = s.start("actuators", {"--config", cfg});
  ASSERT_TRUE(c.wait_exit(std::chrono::seconds(20)));
  EXPECT_EQ(c.exit_code(), 1) << "bad configuration, not bad usage";
  EXPECT_NE(c.output().find(cfg + ":2: 'speed': unknown key"), std::string::npos) << c.output();
  for (const char* svc : {"flight", "washout", "actuators", "platform", "supervisor", "record"}) {
    const auto h = run_command(bin(std::string("motioncue-") + svc) + " --help");
    EXPECT_EQ(h.exit_code, 0) << svc;
    EXPECT_NE(h.output.find("--domain N"), std::string::npos) << svc;
    EXPECT_EQ(run_command(bin(std::string("motioncue-") + svc) + " --version").exit_code, 0);
  }
}

}  // namespace
}  // namespace motioncue::test
