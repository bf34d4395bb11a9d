// motioncue-platform: motion-base I/O with the simulated base (the default driver).
//
// Its own servo loop at --rate (default 1 kHz) on absolute deadlines. It never waits on DDS:
// the readers' threads hand it commands and its side of each hand-off only try_locks
// (service::Handoff); it writes its state best effort without data sharing. Each tick:
//  1. motion commands (engage, park, emergency stop, reset fault): applied directly, acked in
//     the state with a reason when refused;
//  2. the newest actuator command, if any: to the base (restarts its watchdog), with its
//     latency from the aircraft sample's origin stamp to its arrival here;
//  3. one base step: modes, watchdog (commands late, stopped or non-finite settle the base),
//     driver write and read;
//  0. the local stop input (--stop-input, a hardwired button on this computer): while it is
//     active the base is stopped and cannot be engaged, whatever DDS says;
//  4. the platform state: at --state-rate (250 Hz), and at once after a motion command or a
//     change of mode, with the commands taken since the previous state (each one's latency
//     stays visible). A DDS write is the dearest thing the loop does: a state a tick cost 2 to
//     3% of a core more than this, one per command 1.5% more.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/files/quote.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/handoff.hpp"
#include "motioncue/service/match_watch.hpp"
#include "motioncue/service/service.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-platform";

// The local stop input: a file whose first byte is '1' while the stop is pressed (a GPIO line's
// sysfs value file, or a file a button's daemon keeps), read every 5 ms on a thread of its own
// (a file read may block; the servo loop only reads an atomic). It fails safe: a file that
// cannot be opened or read counts as pressed.
class StopInput {
 public:
  explicit StopInput(std::string path) : path_(std::move(path)) {
    active_ = read_active();  // the state before the loop starts
    thread_ = std::thread([this] {
      service::normal_priority();
      while (!stop_.load()) {
        active_.store(read_active());
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  }
  ~StopInput() {
    stop_ = true;
    thread_.join();
  }
  bool active() const { return active_.load(std::memory_order_relaxed); }
  bool unreadable() const { return unreadable_.load(std::memory_order_relaxed); }

 private:
  bool read_active() {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    char c = 0;
    const bool ok = fd >= 0 && ::pread(fd, &c, 1, 0) == 1;
    if (fd >= 0) ::close(fd);
    unreadable_.store(!ok);
    return !ok || c == '1';
  }
  std::string path_;
  std::atomic<bool> active_{true}, unreadable_{false}, stop_{false};
  std::thread thread_;
};

// What the platform loads before its participant (and --check validates).
struct Config {
  double rate, state_rate;
  platform::Geometry geometry;
};
Config load(const cli::Args& args) {
  Config c{args.get_double("--rate"), args.get_double("--state-rate"), {}};
  if (!(c.rate >= 100 && c.rate <= 10000)) args.fail("--rate", "must be in [100, 10000] Hz");
  if (!(c.state_rate >= c.rate / 8 && c.state_rate <= c.rate))  // at most 8 taken per state
    args.fail("--state-rate", "must be in [--rate / 8, --rate] Hz");
  c.geometry = config::load_geometry(args.get("--geometry"));
  return c;
}

int run(cli::Args& args) {
  const Config cfg = load(args);
  const double rate = cfg.rate;
  const auto state_ticks = static_cast<unsigned long long>(std::lround(rate / cfg.state_rate));
  const platform::Geometry& geometry = cfg.geometry;
  platform::SimulatedDriver driver(geometry, platform::park_lengths(geometry));
  platform::MotionBase base(geometry, driver);

  // The servo loop never waits on DDS. The readers' threads hand it the newest actuator command
  // (with its arrival time) and every motion command; its side only try_locks. It writes its
  // state itself, through a writer without data sharing: over the network stack, which never
  // waits on a reader, where a data-sharing write can wait a second on the lock of a reader
  // killed holding it (a console, a recorder). A publisher thread would also isolate the loop,
  // but its wakeup per state cost 1.2 to 1.6% of a core here.
  struct Arrived {
    msg::ActuatorCommand cmd;
    std::int64_t arrival_ns = 0;
  };
  service::Handoff<Arrived> cmd_box(1);
  // Each motion command with who sent it: with --security the authenticated identity of its
  // writer, not the free-text source the command carries.
  struct Motion {
    msg::MotionCommand cmd;
    std::array<char, 48> sender{};
    std::array<char, 160> source{};         // what it says it is, bounded and escaped
    std::array<std::uint8_t, 16> writer{};  // the writer's GUID: (writer, id) names a command
  };
  service::Handoff<Motion> motion_box(16);

  service::RealtimeStart realtime(args, kName);  // before the participant
  bus::Participant part(service::participant_options(args, kName));
  bus::Writer<msg::PlatformState, msg::PlatformStatePubSubType> state_out(
      part, bus::topic::kPlatformState, part.stream_profile());
  // One command stream at a time: the writer whose commands the base follows keeps it while it
  // is live (a command within command_timeout_s); a second writer's commands are dropped here,
  // on the reader's thread, before they could displace the live stream's in the hand-off, and
  // counted. Once the live writer falls silent the base faults on its own, and the next writer
  // to send is followed (after a reset and an engage).
  std::mutex writer_m;
  std::array<std::uint8_t, 16> live_writer{};
  std::int64_t live_writer_ns = 0;
  unsigned long long live_seq = 0;  // the followed writer's last header.seq
  std::atomic<unsigned long long> foreign_commands{0}, out_of_sequence{0}, lost_commands{0};
  const auto timeout_ns = static_cast<std::int64_t>(geometry.command_timeout * 1e9);
  bus::Reader<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> cmd_in(
      part, bus::topic::kActuatorCommand, part.stream_profile(true),
      [&](const msg::ActuatorCommand& c, const eprosima::fastdds::dds::SampleInfo& info) {
        const std::int64_t now = bus::monotonic_ns();
        const std::array<std::uint8_t, 16> writer = bus::writer_of(info);
        {
          std::lock_guard<std::mutex> lk(writer_m);
          const bool same = live_writer_ns != 0 && writer == live_writer;
          if (live_writer_ns != 0 && !same && now - live_writer_ns <= timeout_ns) {
            foreign_commands.fetch_add(1, std::memory_order_relaxed);
            return;
          }
          // From the followed writer, each command's seq is after the one before (DDS delivers
          // one writer's samples in order and drops none twice): a repeat or one gone back is
          // not its stream's, and is dropped. A gap is what the best-effort stream lost.
          const unsigned long long seq = c.header().seq();
          if (same && seq <= live_seq) {
            out_of_sequence.fetch_add(1, std::memory_order_relaxed);
            return;
          }
          if (same && seq > live_seq + 1)
            lost_commands.fetch_add(seq - live_seq - 1, std::memory_order_relaxed);
          live_writer = writer;
          live_writer_ns = now;
          live_seq = seq;
        }
        cmd_box.put({c, now});
      });
  bus::Reader<msg::MotionCommand, msg::MotionCommandPubSubType> motion_in(
      part, bus::topic::kMotionCommand, "command",
      [&](const msg::MotionCommand& c, const eprosima::fastdds::dds::SampleInfo& info) {
        Motion m{c, {}, {}, {}};
        std::snprintf(m.sender.data(), m.sender.size(), "%s", part.sender_of(info).c_str());
        std::snprintf(m.source.data(), m.source.size(), "%s",
                      files::escaped(c.source(), 32).c_str());  // off the servo loop
        m.writer = bus::writer_of(info);
        motion_box.put(m);
      });
  realtime.raise_new_threads();  // the participant's threads at kDdsPriority
  // The servo loop above them all.
  service::raise_loop_priority(args, kName, service::kServoPriority);
  std::unique_ptr<StopInput> stop_input;
  if (args.has("--stop-input")) stop_input = std::make_unique<StopInput>(args.get("--stop-input"));
  const auto stop_pressed = [&] { return stop_input && stop_input->active(); };
  if (args.has("--engage") && !stop_pressed()) base.engage();
  service::announce_ready(kName);
  // Says on the log, until it has, when a peer it needs is not to be seen (discovery).
  service::MatchWatch seen(kName, {{"actuator commands (motioncue-actuators)", "actuators",
                                    [&] { return cmd_in.matched(); }}});

  // What the servo loop has to say, this thread prints: the loop itself never writes to a
  // terminal or a file (a flood of commands printed from it slowed it from 970 ticks/s to 706).
  // A line the loop cannot hand over at once (the logger holds the hand-off) is counted, not
  // waited for.
  struct LogLine {
    std::array<char, 192> text{};
  };
  service::Handoff<LogLine> log_box(64);
  std::atomic<unsigned long long> log_dropped{0};
  std::atomic<bool> log_stop{false};
  std::thread logger([&] {
    service::normal_priority();
    std::vector<LogLine> lines;
    lines.reserve(64);
    for (bool last = false; !last;) {
      last = log_stop.load();
      std::this_thread::sleep_for(std::chrono::milliseconds(last ? 0 : 50));
      if (!log_box.try_take_all(lines)) continue;
      for (const LogLine& l : lines) std::printf("%s\n", l.text.data());
      std::fflush(stdout);
    }
  });

  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  const double dt = 1.0 / rate;
  Arrived in;
  std::vector<Motion> mcs;
  // The last command answered to each of the last 16 writers.
  struct Answer {
    std::array<std::uint8_t, 16> writer{};
    unsigned long long id = ~0ull;
    bool ok = false;
    std::array<char, 64> reason{};
    unsigned long long used = 0;  // servo tick
  };
  std::array<Answer, 16> answered{};
  unsigned long long repeats = 0;
  mcs.reserve(16);
  msg::PlatformState st;
  unsigned long long tick = 0, seq = 0, received = 0, overruns = 0, last_state_tick = 0;
  platform::Mode last_mode = base.status().mode;
  bool stop_was_pressed = false;
  unsigned long long last_fresh_tick = 0;  // of the last command taken while ENGAGED (0: none)
  std::uint32_t unseen_mask = 0;
  std::int64_t deadline = bus::monotonic_ns();
  std::int64_t last_now = deadline;
  while (!bus::stop_requested()) {
    deadline += period_ns;
    bus::sleep_until_ns(deadline);
    const std::int64_t now = bus::monotonic_ns();
    if (now > deadline + period_ns) {  // overran by more than a tick: re-anchor, count it
      ++overruns;
      deadline = now;
    }
    ++tick;

    const bool pressed = stop_pressed();  // 0
    bool stopped_locally = false;
    if (pressed != stop_was_pressed) {
      LogLine line;
      std::snprintf(line.text.data(), line.text.size(), "%s: local stop input %s", kName,
                    !pressed                   ? "released"
                    : stop_input->unreadable() ? "unreadable: stopping (fails safe)"
                                               : "pressed: stopping");
      if (!log_box.try_put(line)) ++log_dropped;
      stop_was_pressed = pressed;
      stopped_locally = pressed;
    }
    const platform::Mode mode_now = base.status().mode;
    if (pressed &&
        (mode_now == platform::Mode::kEngaging || mode_now == platform::Mode::kEngaged)) {
      base.emergency_stop(/*latch=*/false);  // its release is its reset
      stopped_locally = true;
    }

    const bool acked = motion_box.try_take_all(mcs);  // 1
    for (const Motion& m : mcs) {
      const msg::MotionCommand& mc = m.cmd;
      // A command sent again (the console resends until it sees its answer) is answered again,
      // not carried out again: the last answer to each writer is kept (a flood from one writer
      // takes one slot; the slot used longest ago goes to a writer not seen before).
      Answer* slot = &answered[0];
      for (Answer& a : answered) {
        if (a.writer == m.writer) {
          slot = &a;
          break;
        }
        if (a.used < slot->used) slot = &a;
      }
      slot->used = tick;
      if (slot->writer == m.writer && slot->id == mc.id()) {
        st.last_motion_command_id(slot->id);
        st.last_motion_command_accepted(slot->ok);
        st.last_motion_command_reason(slot->reason);
        ++repeats;
        continue;
      }
      std::string why;
      bool ok = true;
      switch (mc.kind()) {
        case msg::MotionCommandKind::ENGAGE:
          if (pressed)
            ok = false, why = "the local stop input is active";
          else
            ok = base.engage(&why);
          break;
        case msg::MotionCommandKind::PARK:
          ok = base.park(&why);
          break;
        case msg::MotionCommandKind::EMERGENCY_STOP:
          base.emergency_stop();
          break;
        case msg::MotionCommandKind::RESET_FAULT:
          ok = base.reset_fault(&why);
          break;
        default:  // a kind this base does not know (a foreign writer, a newer IDL)
          ok = false;
          why = "unknown motion command kind " + std::to_string(static_cast<int>(mc.kind()));
      }
      st.last_motion_command_id(mc.id());
      st.last_motion_command_accepted(ok);
      service::set_text(st.last_motion_command_reason(), why);
      *slot = {m.writer, mc.id(), ok, st.last_motion_command_reason(), tick};
      LogLine line;  // said by the logger thread: the loop never prints
      std::snprintf(line.text.data(), line.text.size(),
                    "%s: motion command %llu from %s (says %s): %s%s", kName,
                    static_cast<unsigned long long>(mc.id()), m.sender.data(), m.source.data(),
                    ok ? "done" : "refused: ", why.c_str());
      if (!log_box.try_put(line)) ++log_dropped;
    }
    const bool fresh = cmd_box.try_take_newest(in);  // 2
    if (base.status().mode != platform::Mode::kEngaged) last_fresh_tick = 0;
    if (fresh) {
      if (last_fresh_tick != 0) {
        const auto gap = static_cast<std::uint32_t>(std::min<unsigned long long>(
            tick - last_fresh_tick, std::numeric_limits<std::uint32_t>::max()));
        st.command_gap_ticks(std::max(st.command_gap_ticks(), gap));
        st.command_gap_max_ticks(std::max(st.command_gap_max_ticks(), gap));
      }
      last_fresh_tick = base.status().mode == platform::Mode::kEngaged ? tick : 0;
      base.command(service::base_command_of(in.cmd));
      ++received;
      st.command_seq(in.cmd.header().seq());
      st.command_sample_time_s(in.cmd.header().sample_time_s());
      st.command_latency_ns(in.arrival_ns - in.cmd.header().origin_stamp_ns());
      if (st.taken_count() < st.taken_seq().size()) {
        st.taken_seq()[st.taken_count()] = st.command_seq();
        st.taken_latency_ns()[st.taken_count()] = st.command_latency_ns();
        st.taken_count(static_cast<std::uint8_t>(st.taken_count() + 1));
      }
    }
    // The nominal period (the base's guarantees assume a constant one), unless the loop itself
    // was held up past the watchdog (stopped, starved): that step is refused and faults the
    // base, which settles from where it was instead of catching up.
    const double gap = static_cast<double>(now - last_now) * 1e-9;
    last_now = now;
    const platform::BaseStatus& bs = base.step(gap > geometry.command_timeout ? gap : dt);  // 3
    const bool mode_changed = bs.mode != last_mode;
    if (mode_changed) {  // said by the logger thread, with the fault's reason
      LogLine line;
      std::snprintf(line.text.data(), line.text.size(), "%s: %s -> %s%s%.100s%s", kName,
                    platform::mode_name(last_mode), platform::mode_name(bs.mode),
                    bs.mode == platform::Mode::kFault ? " (" : "",
                    bs.mode == platform::Mode::kFault ? bs.fault.c_str() : "",
                    bs.mode == platform::Mode::kFault ? ")" : "");
      if (!log_box.try_put(line)) ++log_dropped;
    }
    last_mode = bs.mode;
    if (!(acked || mode_changed || stopped_locally || tick - last_state_tick >= state_ticks))
      continue;
    last_state_tick = tick;  // 4
    service::fill_state(st, bs, base.achieved_pose());
    st.local_stop(pressed);
    st.foreign_commands(foreign_commands.load(std::memory_order_relaxed));
    st.out_of_sequence_commands(out_of_sequence.load(std::memory_order_relaxed));
    st.lost_commands(lost_commands.load(std::memory_order_relaxed));
    if (const std::uint32_t m = seen.missing(); m != unseen_mask) {  // rare: text made anew
      unseen_mask = m;
      service::set_text(st.unseen(), seen.peers(m));
    }
    st.tick(tick);
    st.commands_received(received);
    st.header().seq(++seq);
    st.header().sample_time_s(st.command_sample_time_s());
    st.header().origin_stamp_ns(in.cmd.header().origin_stamp_ns());
    st.header().stamp_ns(bus::monotonic_ns());
    state_out.write(st);
    st.taken_count(0);
    st.command_gap_ticks(0);
  }
  cmd_in.stop();
  motion_in.stop();
  log_stop = true;
  logger.join();
  if (foreign_commands > 0)
    std::printf("%s: %llu actuator commands from a second writer dropped\n", kName,
                foreign_commands.load());
  if (out_of_sequence > 0)
    std::printf("%s: %llu actuator commands out of sequence dropped\n", kName,
                out_of_sequence.load());
  if (repeats > 0)
    std::printf("%s: %llu motion commands sent again, answered again\n", kName, repeats);
  // Lines the logger was too busy to be handed, and lines a flood pushed out of the full box.
  if (const unsigned long long lost = log_dropped.load() + log_box.dropped(); lost > 0)
    std::printf("%s: %llu log lines dropped (a flood, or the logger busy)\n", kName, lost);
  if (const unsigned long long lost = motion_box.dropped(); lost > 0)
    std::printf("%s: %llu motion commands dropped (more than 16 in a tick: a flood)\n", kName,
                lost);
  const platform::BaseStatus& fin = base.status();
  std::printf(
      "%s: %llu ticks, %llu commands, %llu states, %llu overruns, %llu faults, %llu setpoint "
      "clips, %llu brake overrides, final mode %s\n",
      kName, tick, received, seq, overruns, static_cast<unsigned long long>(fin.faults),
      static_cast<unsigned long long>(fin.clamps),
      static_cast<unsigned long long>(fin.brake_overrides), platform::mode_name(fin.mode));
  if (state_out.failures() > 0)
    std::printf("%s: %llu state writes failed\n", kName, state_out.failures());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "Motion-base I/O: the simulated six-actuator base and its safety modes.",
      [](cli::Args& a) {
        a.option("--geometry", "FILE.yaml", "motion-base geometry, servo and profile limits",
                 service::config_dir() + "/platform/default.yaml")
            .option("--rate", "HZ", "servo loop rate", "1000")
            .option("--state-rate", "HZ",
                    "platform state rate (also at once on a motion command or a mode change)",
                    "250")
            .flag("--engage", "engage at start (otherwise wait for an ENGAGE motion command)")
            .option("--stop-input", "FILE",
                    "local stop input (a hardwired button): a file whose first byte is 1 while "
                    "pressed, e.g. a GPIO line's sysfs value; pressed or unreadable, the base "
                    "stops and cannot be engaged")
            .flag("--realtime",
                  "SCHED_FIFO (servo loop above the DDS threads) and locked memory (root or "
                  "RLIMIT_RTPRIO)");
      },
      run, [](const cli::Args& a) { load(a); });
}
