// motioncue-platform: motion-base I/O, on the simulated base (the default driver) or a MOOG
// 6DOF2000E over UDP (--driver moog6dof2000e, or the geometry file's driver section: its frames
// at 60 Hz from the servo loop, non-blocking, see platform::MoogDriver).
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
//     The same state also goes out on motioncue/platform_status at --status-rate (25 Hz) and
//     with every state sent at once: the copy the instructor's tools follow, its answers and
//     mode without the loop-rate stream (each receipt is a thread wakeup: following 250 a
//     second cost the browser station about 1% of a core).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "ControlPubSubTypes.h"
#include "MonitorPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/driver_yaml.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/math/boxcar.hpp"
#include "motioncue/platform/head_cues.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/handoff.hpp"
#include "motioncue/service/match_watch.hpp"
#include "motioncue/service/serial_port.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/service/udp_link.hpp"
#include "motioncue/stages/platform_servo.hpp"
#include "motioncue/text/quote.hpp"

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
  double rate, state_rate, status_rate, monitor_rate;
  platform::Geometry geometry;
  config::DriverConfig driver;  // the geometry file's section, overridden by the options
};
Config load(const cli::Args& args) {
  Config c{args.get_double("--rate"),
           args.get_double("--state-rate"),
           args.get_double("--status-rate"),
           args.get_double("--monitor-rate"),
           {},
           {}};
  if (c.monitor_rate > c.state_rate)
    args.fail("--monitor-rate", "must be at most --state-rate (the states are its samples)");
  if (c.status_rate > c.state_rate)
    args.fail("--status-rate", "must be at most --state-rate (the states are its samples)");
  if (!(c.state_rate >= c.rate / 8 && c.state_rate <= c.rate))  // at most 8 taken per state
    args.fail("--state-rate", "must be in [--rate / 8, --rate] Hz");
  c.geometry = config::load_geometry(args.get("--geometry"));
  c.driver = config::load_driver(args.get("--geometry"));
  if (args.has("--driver")) c.driver.kind = args.get("--driver");
  if (c.driver.kind != "simulated" && c.driver.kind != "moog6dof2000e" &&
      c.driver.kind != "template")
    args.fail("--driver", "must be simulated, moog6dof2000e or template");
  if (args.has("--output")) {
    const std::string o = args.get("--output");
    if (o.rfind("serial:", 0) != 0 &&
        (o.rfind("udp:", 0) != 0 || !config::is_ipv4_endpoint(o.substr(4))))
      args.fail("--output", "must be serial:PATH or udp:ADDR:PORT (IPv4)");
    c.driver.output = o;
  }
  if (c.driver.kind == "template" && c.driver.frame.empty())
    args.fail("--driver", "template: the geometry file has no driver.template section");
  for (const char* o : {"--base", "--bind"}) {
    if (!args.has(o)) continue;
    if (!config::is_ipv4_endpoint(args.get(o))) args.fail(o, "must be ADDR:PORT (IPv4)");
    (std::string(o) == "--base" ? c.driver.base : c.driver.bind) = args.get(o);
  }
  if (c.driver.kind == "moog6dof2000e" && c.driver.base.empty())
    args.fail("--base", "the moog6dof2000e driver needs the base's ADDR:PORT");
  return c;
}

// The driver the configuration names, on its link (none for the simulated base).
struct Driver {
  std::unique_ptr<service::UdpLink> link;
  std::unique_ptr<platform::ByteSink> sink;
  std::unique_ptr<platform::ActuatorDriver> driver;
  platform::MoogDriver* moog = nullptr;
  platform::TemplateDriver* tmpl = nullptr;
};
Driver make_driver(const Config& c) {
  Driver d;
  if (c.driver.kind == "moog6dof2000e") {
    d.link = std::make_unique<service::UdpLink>(c.driver.base, c.driver.bind);
    auto m = std::make_unique<platform::MoogDriver>(c.geometry, *d.link, c.driver.moog);
    d.moog = m.get();
    d.driver = std::move(m);
  } else if (c.driver.kind == "template") {
    d.sink = service::open_output(c.driver.output, c.driver.baud);  // fails fast, named
    const platform::FieldFormat& f = c.driver.field;
    auto t = std::make_unique<platform::TemplateDriver>(
        c.geometry, *d.sink, platform::FrameTemplate(c.driver.start, f),
        platform::FrameTemplate(c.driver.frame, f), platform::FrameTemplate(c.driver.stop, f),
        c.driver.tmpl);
    d.tmpl = t.get();
    d.driver = std::move(t);
  } else {
    d.driver =
        std::make_unique<platform::SimulatedDriver>(c.geometry, platform::park_lengths(c.geometry));
  }
  return d;
}

// The servo loop never waits on DDS. The readers' threads hand it the newest actuator command
// (with its arrival time) and every motion command; its side only try_locks. It writes its state
// itself, through a writer without data sharing: over the network stack, which never waits on a
// reader, where a data-sharing write can wait a second on the lock of a reader killed holding it
// (a console, a recorder). A publisher thread would also isolate the loop, but its wakeup per
// state cost 1.2 to 1.6% of a core here. What the loop has to say, a logger thread prints: the
// loop itself never writes to a terminal or a file (a flood of commands printed from it slowed it
// from 970 ticks/s to 706); a line it cannot hand over at once is counted, not waited for.
class PlatformNode {
 public:
  PlatformNode(cli::Args& args, const Config& cfg);
  ~PlatformNode();
  PlatformNode(const PlatformNode&) = delete;
  PlatformNode& operator=(const PlatformNode&) = delete;
  void run();  // the servo loop, until a stop is requested
  // A base that parks itself is parked before the process ends (not left to its watchdog).
  void park_before_exit();
  void report() const;

 private:
  struct Arrived {
    msg::ActuatorCommand cmd;
    std::int64_t arrival_ns = 0;
  };
  // Each motion command with who sent it: with --security the authenticated identity of its
  // writer, not the free-text source the command carries.
  struct Motion {
    msg::MotionCommand cmd;
    std::array<char, 48> sender{};
    std::array<char, 160> source{};  // what it says it is, bounded and escaped
    stages::WriterGuid writer{};     // the writer's GUID: (writer, id) names a command
  };
  struct LogLine {
    std::array<char, 192> text{};
  };

  // The readers' threads: hand over, nothing more (the arbiter decides first, under its lock).
  void on_actuator_command(const msg::ActuatorCommand& c,
                           const eprosima::fastdds::dds::SampleInfo& info);
  void on_motion_command(const msg::MotionCommand& c,
                         const eprosima::fastdds::dds::SampleInfo& info);
  // The tick, in order.
  std::int64_t wait_for_tick();
  bool apply_local_stop();                                           // 0
  bool apply_motion_commands();                                      // 1
  void take_actuator_command();                                      // 2
  const platform::BaseStatus& step_base(std::int64_t now);           // 3
  void publish_state(const platform::BaseStatus& bs, bool at_once);  // 4
  void monitor();                                                    // 4b: the display stream
  void say_driver();  // a change of the base's own state (a driver with a sequence)
  // A line for the log thread, formatted into a fixed buffer (no allocation: the servo loop
  // says it). Formats are checked at compile time (FMT_STRING); a longer line is cut.
  template <typename... A>
  void say(fmt::format_string<A...> format, A&&... args) {
    LogLine line;
    const auto r =
        fmt::format_to_n(line.text.data(), line.text.size() - 1, format, std::forward<A>(args)...);
    *r.out = '\0';
    if (!log_box_.try_put(line)) ++log_dropped_;
  }
  void log_lines();  // the logger thread

  const Config cfg_;
  const double dt_;
  const std::int64_t period_ns_;
  const unsigned long long state_ticks_, status_ticks_;
  Driver driver_;
  stages::PlatformServo servo_;
  service::Handoff<Arrived> cmd_box_{1};
  service::Handoff<Motion> motion_box_{16};
  service::Handoff<LogLine> log_box_{64};
  std::mutex arbiter_m_;
  stages::CommandArbiter arbiter_;
  std::atomic<unsigned long long> foreign_{0}, out_of_sequence_{0}, lost_{0};
  std::atomic<unsigned long long> log_dropped_{0};
  std::atomic<bool> log_stop_{false};
  std::unique_ptr<StopInput> stop_input_;
  service::RealtimeStart realtime_;
  bus::Participant part_;
  bus::Writer<msg::PlatformState, msg::PlatformStatePubSubType> state_out_, status_out_;
  bus::Writer<msg::BaseMonitor, msg::BaseMonitorPubSubType> monitor_out_;
  // The loop's own state.
  platform::HeadCueEstimator head_cues_;
  math::Decimator monitor_due_;
  math::Boxcar<12> monitor_mean_;
  msg::BaseMonitor monitor_;
  Arrived in_;
  std::vector<Motion> mcs_;
  msg::PlatformState st_;
  unsigned long long seq_ = 0, received_ = 0, overruns_ = 0, last_state_tick_ = 0,
                     last_status_tick_ = 0;
  std::uint32_t unseen_mask_ = 0;
  std::tuple<platform::MoogDriver::Phase, platform::moog::State, std::uint32_t, bool> said_driver_{
      platform::MoogDriver::Phase::kComms, platform::moog::State::kPowerUp, 0, true};
  std::int64_t deadline_ = 0, last_now_ = 0;
  // Declared after all they use, so that they stop first.
  bus::Reader<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> cmd_in_;
  bus::Reader<msg::MotionCommand, msg::MotionCommandPubSubType> motion_in_;
  std::unique_ptr<service::MatchWatch> seen_;
  std::thread logger_;
};

PlatformNode::PlatformNode(cli::Args& args, const Config& cfg)
    : cfg_(cfg),
      dt_(1.0 / cfg.rate),
      period_ns_(static_cast<std::int64_t>(1e9 / cfg.rate)),
      state_ticks_(static_cast<unsigned long long>(std::lround(cfg.rate / cfg.state_rate))),
      status_ticks_(static_cast<unsigned long long>(std::lround(cfg.rate / cfg.status_rate))),
      driver_(make_driver(cfg_)),
      servo_(cfg_.geometry, *driver_.driver),
      arbiter_(static_cast<std::int64_t>(cfg_.geometry.command_timeout * 1e9)),
      realtime_(args, kName),  // before the participant
      part_(service::participant_options(args, kName)),
      state_out_(part_, bus::topic::kPlatformState, part_.stream_profile()),
      status_out_(part_, bus::topic::kPlatformStatus, part_.stream_profile()),
      monitor_out_(part_, bus::topic::kBaseMonitor, "stream_be"),
      head_cues_(cfg_.geometry.pilot_head),
      monitor_due_(cfg_.monitor_rate > 0 ? cfg_.monitor_rate : 1),
      cmd_in_(part_, bus::topic::kActuatorCommand, part_.stream_profile(true),
              [this](const msg::ActuatorCommand& c, const eprosima::fastdds::dds::SampleInfo& i) {
                on_actuator_command(c, i);
              }),
      motion_in_(part_, bus::topic::kMotionCommand, "command",
                 [this](const msg::MotionCommand& c, const eprosima::fastdds::dds::SampleInfo& i) {
                   on_motion_command(c, i);
                 }) {
  mcs_.reserve(16);
  realtime_.raise_new_threads();  // the participant's threads at kDdsPriority
  service::raise_loop_priority(args, kName, service::kServoPriority);  // the loop above them
  if (args.has("--stop-input")) stop_input_ = std::make_unique<StopInput>(args.get("--stop-input"));
  if (args.has("--engage") && !(stop_input_ && stop_input_->active())) servo_.engage_at_start();
  service::announce_ready(kName);
  // Says on the log, until it has, when a peer it needs is not to be seen (discovery).
  seen_ = std::make_unique<service::MatchWatch>(
      kName,
      std::vector<service::MatchWatch::Need>{{"actuator commands (motioncue-actuators)",
                                              "actuators", [this] { return cmd_in_.matched(); }}});
  logger_ = std::thread([this] { log_lines(); });
}

PlatformNode::~PlatformNode() {
  cmd_in_.stop();
  motion_in_.stop();
  log_stop_ = true;
  if (logger_.joinable()) logger_.join();
}

void PlatformNode::on_actuator_command(const msg::ActuatorCommand& c,
                                       const eprosima::fastdds::dds::SampleInfo& info) {
  const std::int64_t now = runtime::monotonic_ns();
  {
    std::lock_guard<std::mutex> lk(arbiter_m_);
    const auto verdict = arbiter_.offer(bus::writer_of(info), c.header().seq(), now);
    foreign_.store(arbiter_.foreign(), std::memory_order_relaxed);
    out_of_sequence_.store(arbiter_.out_of_sequence(), std::memory_order_relaxed);
    lost_.store(arbiter_.lost(), std::memory_order_relaxed);
    if (verdict != stages::CommandArbiter::Verdict::kTaken) return;
  }
  cmd_box_.put({c, now});
}

void PlatformNode::on_motion_command(const msg::MotionCommand& c,
                                     const eprosima::fastdds::dds::SampleInfo& info) {
  Motion m{c, {}, {}, {}};
  service::set_text(m.sender, part_.sender_of(info));
  service::set_text(m.source, text::escaped(c.source(), 32));  // off the servo loop
  m.writer = bus::writer_of(info);
  motion_box_.put(m);
}

void PlatformNode::log_lines() {
  service::normal_priority();
  std::vector<LogLine> lines;
  lines.reserve(64);
  for (bool last = false; !last;) {
    last = log_stop_.load();
    std::this_thread::sleep_for(std::chrono::milliseconds(last ? 0 : 50));
    if (!log_box_.try_take_all(lines)) continue;
    for (const LogLine& l : lines) std::printf("%s\n", l.text.data());
    std::fflush(stdout);
  }
}

void PlatformNode::run() {
  deadline_ = last_now_ = runtime::monotonic_ns();
  while (!runtime::stop_requested()) {
    const std::int64_t now = wait_for_tick();
    servo_.begin_tick();
    const bool stopped_locally = apply_local_stop();  // 0
    const bool answered = apply_motion_commands();    // 1
    take_actuator_command();                          // 2
    const platform::BaseStatus& bs = step_base(now);  // 3
    const bool at_once = answered || servo_.mode_changed() || stopped_locally;
    if (at_once || servo_.tick() - last_state_tick_ >= state_ticks_)
      publish_state(bs, at_once);  // 4
  }
}

// On absolute deadlines; a tick overrun by more than a period re-anchors them, counted.
std::int64_t PlatformNode::wait_for_tick() {
  deadline_ += period_ns_;
  runtime::sleep_until_ns(deadline_);
  const std::int64_t now = runtime::monotonic_ns();
  if (now > deadline_ + period_ns_) {
    ++overruns_;
    deadline_ = now;
  }
  return now;
}

bool PlatformNode::apply_local_stop() {
  const bool pressed = stop_input_ && stop_input_->active();
  const bool was = servo_.stop_pressed();
  const bool due = servo_.local_stop(pressed);
  if (pressed != was)
    say(FMT_STRING("{}: local stop input {}"), kName,
        !pressed                    ? "released"
        : stop_input_->unreadable() ? "unreadable: stopping (fails safe)"
                                    : "pressed: stopping");
  return due && pressed;
}

bool PlatformNode::apply_motion_commands() {
  const bool any = motion_box_.try_take_all(mcs_);
  for (const Motion& m : mcs_) {
    const stages::MotionAnswer a =
        servo_.motion({m.writer, m.cmd.id(), static_cast<int>(m.cmd.kind())});
    service::answer(st_.ack(), a.id, a.ok, a.reason.data());
    if (a.repeat) continue;  // answered again, not carried out (nor said) again
    say(FMT_STRING("{}: motion command {} from {} (says {}): {}{}"), kName, a.id, m.sender.data(),
        m.source.data(), a.ok ? "done" : "refused: ", a.reason.data());
  }
  return any;
}

void PlatformNode::take_actuator_command() {
  if (!cmd_box_.try_take_newest(in_)) return;
  servo_.command(service::base_command_of(in_.cmd));
  st_.command_gap_ticks(servo_.gap_ticks());
  st_.command_gap_max_ticks(servo_.gap_max_ticks());
  ++received_;
  st_.command_seq(in_.cmd.header().seq());
  st_.command_sample_time_s(in_.cmd.header().sample_time_s());
  st_.command_latency_ns(in_.arrival_ns - in_.cmd.header().origin_stamp_ns());
  if (st_.taken_count() < st_.taken_seq().size()) {
    st_.taken_seq()[st_.taken_count()] = st_.command_seq();
    st_.taken_latency_ns()[st_.taken_count()] = st_.command_latency_ns();
    st_.taken_count(static_cast<std::uint8_t>(st_.taken_count() + 1));
  }
}

// The nominal period (the base's guarantees assume a constant one), unless the loop itself was
// held up past the watchdog (stopped, starved): that step is refused and faults the base, which
// settles from where it was instead of catching up.
const platform::BaseStatus& PlatformNode::step_base(std::int64_t now) {
  const double gap = static_cast<double>(now - last_now_) * 1e-9;
  last_now_ = now;
  const platform::BaseStatus& bs = servo_.step(gap > cfg_.geometry.command_timeout ? gap : dt_);
  if (driver_.moog) say_driver();
  if (servo_.mode_changed()) {
    const bool fault = bs.mode == platform::Mode::kFault;
    say(FMT_STRING("{}: {} -> {}{}{:.100}{}"), kName, platform::mode_name(servo_.mode_before()),
        platform::mode_name(bs.mode), fault ? " (" : "", fault ? bs.fault.c_str() : "",
        fault ? ")" : "");
  }
  return bs;
}

void PlatformNode::say_driver() {
  const platform::MoogDriver& m = *driver_.moog;
  const auto key = std::make_tuple(m.phase(), m.base_state(), m.base_faults(), m.heard());
  if (key == said_driver_) return;
  said_driver_ = key;
  say(FMT_STRING("{}: base {}{}, faults {}, driver {}"), kName,
      m.heard() ? platform::moog::state_name(m.base_state()) : "not heard from",
      m.heard() ? "" : " yet",
      m.base_faults() ? platform::moog::fault_names(m.base_faults()) : "none",
      platform::phase_name(m.phase()));
}

void PlatformNode::publish_state(const platform::BaseStatus& bs, bool at_once) {
  last_state_tick_ = servo_.tick();
  service::fill_state(st_, bs, servo_.base().achieved_pose());
  st_.overruns(overruns_);
  st_.local_stop(servo_.stop_pressed());
  st_.foreign_commands(foreign_.load(std::memory_order_relaxed));
  st_.out_of_sequence_commands(out_of_sequence_.load(std::memory_order_relaxed));
  st_.lost_commands(lost_.load(std::memory_order_relaxed));
  if (const std::uint32_t m = seen_->missing(); m != unseen_mask_) {  // rare: text made anew
    unseen_mask_ = m;
    service::set_text(st_.unseen(), seen_->peers(m));
  }
  st_.tick(servo_.tick());
  st_.commands_received(received_);
  st_.header().seq(++seq_);
  st_.header().sample_time_s(st_.command_sample_time_s());
  st_.header().origin_stamp_ns(in_.cmd.header().origin_stamp_ns());
  st_.header().stamp_ns(runtime::monotonic_ns());
  state_out_.write(st_);
  if (at_once || servo_.tick() - last_status_tick_ >= status_ticks_) {
    last_status_tick_ = servo_.tick();
    status_out_.write(st_);
  }
  if (cfg_.monitor_rate > 0) monitor();
  st_.taken_count(0);
  servo_.clear_gap();
  st_.command_gap_ticks(0);
}

// The display stream: the achieved pose and its cues at the pilot's head (the states' poses'
// differences on the servo's time), the means since the last, at --monitor-rate.
void PlatformNode::monitor() {
  const double t = static_cast<double>(servo_.tick()) * dt_;
  const platform::Pose& p = servo_.base().achieved_pose();  // solved for this state already
  head_cues_.push(t, p);
  std::array<double, 12> v{};
  for (std::size_t i = 0; i < 6; ++i) v[i] = st_.measured()[i];
  for (std::size_t i = 0; i < 3; ++i) v[6 + i] = p.S[static_cast<Eigen::Index>(i)];
  for (std::size_t i = 0; i < 3; ++i) v[9 + i] = p.beta[static_cast<Eigen::Index>(i)];
  monitor_mean_.add(v);
  if (!monitor_due_.due(t)) return;
  monitor_.samples(monitor_mean_.count());
  v = monitor_mean_.take();
  platform::HeadCues c;
  head_cues_.take(&c);
  for (std::size_t i = 0; i < 6; ++i) monitor_.measured()[i] = v[i];
  for (std::size_t i = 0; i < 3; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    monitor_.position()[i] = v[6 + i];
    monitor_.attitude()[i] = v[9 + i];
    monitor_.pilot_force()[i] = c.f[k];
    monitor_.body_rate()[i] = c.w[k];
  }
  monitor_.mode(st_.mode());
  monitor_.header() = st_.header();
  monitor_out_.write(monitor_);
}

void PlatformNode::park_before_exit() {
  if (!driver_.moog && !(driver_.tmpl && driver_.tmpl->started()))
    return;  // the simulated base stops where it is
  const platform::MotionBase& b = servo_.base();
  const auto parked = [&] {
    return b.status().mode == platform::Mode::kParked ||
           (b.status().mode == platform::Mode::kFault &&
            b.status().feedback.motion == platform::DriverMotion::kParked);
  };
  if (parked()) return;
  std::printf("%s: parking the base before exit\n", kName);
  std::fflush(stdout);
  servo_.base().park();
  const std::int64_t give_up =
      runtime::monotonic_ns() +
      static_cast<std::int64_t>((driver_.moog ? cfg_.driver.moog.park_timeout_s + 5 : 60.0) * 1e9);
  while (!parked() && runtime::monotonic_ns() < give_up) {
    const std::int64_t now = wait_for_tick();
    servo_.begin_tick();
    const platform::BaseStatus& bs = step_base(now);
    if (servo_.mode_changed() || servo_.tick() - last_state_tick_ >= state_ticks_)
      publish_state(bs, servo_.mode_changed());
  }
  std::printf("%s: base %s at exit\n", kName, parked() ? "parked" : "NOT parked (gave up)");
  if (driver_.tmpl) driver_.tmpl->finish();  // the stop string, parked or not
}

void PlatformNode::report() const {
  if (foreign_ > 0)
    std::printf("%s: %llu actuator commands from a second writer dropped\n", kName,
                foreign_.load());
  if (out_of_sequence_ > 0)
    std::printf("%s: %llu actuator commands out of sequence dropped\n", kName,
                out_of_sequence_.load());
  if (servo_.repeats() > 0)
    std::printf("%s: %llu motion commands sent again, answered again\n", kName, servo_.repeats());
  // Lines the logger was too busy to be handed, and lines a flood pushed out of the full box.
  if (const unsigned long long lost = log_dropped_.load() + log_box_.dropped(); lost > 0)
    std::printf("%s: %llu log lines dropped (a flood, or the logger busy)\n", kName, lost);
  if (const unsigned long long lost = motion_box_.dropped(); lost > 0)
    std::printf("%s: %llu motion commands dropped (more than 16 in a tick: a flood)\n", kName,
                lost);
  const platform::BaseStatus& fin = servo_.base().status();
  std::printf(
      "%s: %llu ticks, %llu commands, %llu states, %llu overruns, %llu faults, %llu setpoint "
      "clips, %llu brake overrides, final mode %s\n",
      kName, static_cast<unsigned long long>(servo_.tick()), received_, seq_, overruns_,
      static_cast<unsigned long long>(fin.faults), static_cast<unsigned long long>(fin.clamps),
      static_cast<unsigned long long>(fin.brake_overrides), platform::mode_name(fin.mode));
  if (state_out_.failures() > 0)
    std::printf("%s: %llu state writes failed\n", kName, state_out_.failures());
  if (const platform::MoogDriver* m = driver_.moog) {
    const auto& c = m->counts();
    std::printf(
        "%s: base: %llu frames sent (%llu failed), %llu responses taken; refused: %llu of a "
        "wrong size, %llu undecodable, %llu implausible, %llu state jumps, %llu from another "
        "sender; %llu frames held inside the envelope, %llu poses not solved\n",
        kName, c.frames, c.send_failures, c.responses, c.wrong_size, c.undecodable, c.implausible,
        c.state_jumps, driver_.link->foreign(), c.envelope_clamps, c.unsolved);
  }
  if (const platform::TemplateDriver* t = driver_.tmpl) {
    const auto& c = t->counts();
    std::printf(
        "%s: controller: %llu starts, %llu frames, %llu stops; %llu writes refused, %llu frames "
        "not rendered, %llu values held in range\n",
        kName, c.starts, c.frames, c.stops, c.failed_writes, c.unrendered, t->clamped());
  }
}

int run(cli::Args& args) {
  PlatformNode node(args, load(args));
  node.run();
  node.park_before_exit();
  node.report();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName,
      "Motion-base I/O: the six-actuator base (simulated, or a MOOG 6DOF2000E) and its safety "
      "modes.",
      [](cli::Args& a) {
        a.option("--geometry", "FILE.yaml", "motion-base geometry, servo and profile limits",
                 service::config_dir() + "/platform/default.yaml")
            .option("--rate", "HZ", "servo loop rate", "1000")
            .range("--rate", 100, 10000, "Hz")
            .option("--state-rate", "HZ",
                    "platform state rate (also at once on a motion command or a mode change)",
                    "250")
            .option("--status-rate", "HZ",
                    "the instructors' copy of the state (motioncue/platform_status; also at once "
                    "on a motion command or a mode change)",
                    "25")
            .range("--status-rate", 1, 1000, "Hz")
            .option("--monitor-rate", "HZ",
                    "the display stream's rate (motioncue/base_monitor; 0: none)", "30")
            .range("--monitor-rate", 0, 100, "Hz")
            .option("--driver", "KIND",
                    "simulated, moog6dof2000e or template (default: the geometry file's driver "
                    "section, else simulated)")
            .option("--base", "ADDR:PORT",
                    "moog6dof2000e: the base's address and port (default: the geometry file's)")
            .option("--bind", "ADDR:PORT",
                    "moog6dof2000e: the local address and port to send from (default 0.0.0.0:0)")
            .option("--output", "WHERE",
                    "template: serial:PATH or udp:ADDR:PORT (default: the geometry file's)")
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
