// motioncue-washout: the hybrid washout filter, stepped on each aircraft sample.
//
// The filter and the eq. (5) limiter belong to the sample thread alone; nothing it does waits
// on another thread or holds a lock another thread can hold long:
//  1. this thread, woken by parameter targets or every 20 ms: new targets? From the supervisor's
//     writer only (TargetsIntake): validate the whole set (off the sample path); hand it over, or
//     refuse it with a reason in the status (nothing changes then);
//  2. the sample reader's thread, for each aircraft sample in order as it arrives: a set handed
//     over? (try_take: never waits) Derive dt from the sample times (guarded), step the rate
//     limiter and push the effective set into the filter, step the filter, publish the platform
//     pose; while the effective set moves, hand a copy of it out (try_put: never waits; skipped
//     when this thread holds the lock, and tried again on the next sample). Ramps advance with
//     the samples: the washout's own loop rate;
//  3. this thread again: publish the parameter status (the effective set the sample thread
//     handed out, against the accepted targets) on a new target, when rate limiting starts or
//     ends, and every 0.5 s, samples or not. No DDS write is made under a lock.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <limits>
#include <optional>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "MonitorPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/follow/single_writer.hpp"
#include "motioncue/math/boxcar.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/handoff.hpp"
#include "motioncue/service/match_watch.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/stages/washout_stage.hpp"
#include "motioncue/text/quote.hpp"
#include "motioncue/washout/param_schema.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-washout";

// Schema indices of the parameters whose effective value still differs from the target.
std::vector<std::size_t> still_limited(const washout::WashoutParams& target,
                                       const washout::WashoutParams& effective) {
  const auto& schema = washout::ParamSchema::instance();
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < schema.size(); ++i)
    if (schema.specs()[i].get(target) != schema.specs()[i].get(effective)) out.push_back(i);
  return out;
}

// 1. The parameter targets, believed from one writer: the supervisor's (the first one seen; under
// --security, one holding the supervisor's identity). Targets from another writer are refused
// with a reason in the status and logged, and the latest of them kept: once the followed writer
// has left (its DDS match ended: a restarted supervisor's new writer matches before the old one's
// lease runs out), that writer is followed and its targets taken. Every set taken or refused is
// logged with its writer's authenticated identity.
class TargetsIntake {
 public:
  TargetsIntake(bus::Participant& part, double dt_nominal, const config::ParamSetFile& initial)
      : part_(part),
        dt_(dt_nominal),
        reader_(part, bus::topic::kParamTargets, "state"),
        target_(initial.params),
        set_name_(initial.configuration) {}
  // Waits up to `timeout` for targets; true when the status is due (a set taken or refused).
  bool poll(std::chrono::milliseconds timeout) {
    reader_.wait(timeout);
    bool due = false;
    if (from_.following() && !reader_.writer_matched(from_.followed())) {
      from_.lost(from_.followed());
      if (pending_) {
        const Pending p = std::move(*pending_);
        pending_.reset();
        due |= offer(p.targets, p.writer, p.sender);
      }
    }
    while (reader_.take(targets_))
      due |= offer(targets_, bus::writer_of(reader_.info()), part_.sender_of(reader_.info()));
    return due;
  }
  // The validated sets, for the sample thread, newest last.
  bool take_accepted(washout::WashoutParams* p) {
    if (!accepted_) return false;
    *p = *accepted_;
    accepted_.reset();
    return true;
  }
  const washout::WashoutParams& target() const { return target_; }
  const std::string& set_name() const { return set_name_; }
  unsigned long long revision() const { return revision_; }
  const std::string& rejected() const { return rejected_; }
  // Every set taken, and the refusals logged, newest last (at most 16).
  const std::deque<msg::TargetsEvent>& log() const { return log_; }

 private:
  struct Pending {
    msg::ParamTargets targets;
    follow::WriterId writer;
    std::string sender;
  };
  bool offer(const msg::ParamTargets& t, const follow::WriterId& writer,
             const std::string& sender) {
    const bool trusted = !part_.secure() || sender == "supervisor";
    const follow::Verdict v =
        from_.offer(writer, t.header().seq(), runtime::monotonic_ns(), trusted);
    const std::string who =
        text::quoted(sender, 48) + " (writer " + follow::writer_text(writer) + ")";
    if (v == follow::Verdict::kSwitched)
      std::printf("%s: the targets' writer before left: following %s\n", kName, who.c_str());
    if (!follow::believed(v)) {
      rejected_ =
          "revision " + std::to_string(t.revision()) + " from " + who + " refused: " +
          (v == follow::Verdict::kBackwards   ? "not after the last one taken"
           : v == follow::Verdict::kUntrusted ? "not the supervisor's identity"
                                              : "the targets are the supervisor's writer's, " +
                                                    follow::writer_text(from_.followed()));
      if (v == follow::Verdict::kForeign) pending_ = Pending{t, writer, sender};
      // Logged for a new writer, then at 2, 4, 8, ... refusals of it: a flood never floods the log.
      refused_ = writer == refused_writer_ ? refused_ + 1 : 1;
      refused_writer_ = writer;
      if ((refused_ & (refused_ - 1)) == 0) {
        std::printf("%s: %s (%llu so far from this writer)\n", kName, rejected_.c_str(), refused_);
        std::fflush(stdout);
        note(t, writer, sender, false, rejected_);
      }
      return true;
    }
    washout::WashoutParams p;
    std::string why;
    if (service::plain_name("set name", t.set_name(), &why) &&
        service::params_from(t.params(), t.cost_order(), p, &why)) {
      const auto issues = washout::validate(p, dt_);
      if (issues.empty()) {
        accepted_ = p;
        target_ = p;
        set_name_ = t.set_name();
        revision_ = t.revision();
        rejected_.clear();
        std::printf("%s: targets revision %llu (set %s) taken from %s\n", kName,
                    static_cast<unsigned long long>(t.revision()), set_name_.c_str(), who.c_str());
        std::fflush(stdout);
        note(t, writer, sender, true, "");
        return true;
      }
      why = issues.front().name + ": " + issues.front().message;
    }
    rejected_ = "revision " + std::to_string(t.revision()) + " refused: " + why;
    std::printf("%s: %s (from %s)\n", kName, rejected_.c_str(), who.c_str());
    std::fflush(stdout);
    note(t, writer, sender, false, why);
    return true;
  }
  void note(const msg::ParamTargets& t, const follow::WriterId& writer, const std::string& sender,
            bool taken, const std::string& why) {
    msg::TargetsEvent e;
    e.wall_time_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count());
    e.revision(t.revision());
    e.set_name(text::escaped(t.set_name(), 64));
    e.from(text::escaped(sender, 64));
    e.writer(follow::writer_text(writer));
    e.taken(taken);
    e.why(text::escaped(why, 200));
    log_.push_back(std::move(e));
    if (log_.size() > kLogLength) log_.pop_front();
  }
  static constexpr std::size_t kLogLength = 16;

  bus::Participant& part_;
  double dt_;
  bus::Reader<msg::ParamTargets, msg::ParamTargetsPubSubType> reader_;
  // Targets are written on change only: a writer is replaced when it leaves, never for silence.
  follow::SingleWriter from_{std::numeric_limits<std::int64_t>::max()};
  msg::ParamTargets targets_;
  std::optional<Pending> pending_;
  std::optional<washout::WashoutParams> accepted_;
  washout::WashoutParams target_;
  std::string set_name_, rejected_;
  unsigned long long revision_ = 0;
  std::deque<msg::TargetsEvent> log_;
  follow::WriterId refused_writer_{};  // the writer last refused, and how often in a row
  unsigned long long refused_ = 0;
};

// What the washout loads before its participant (and --check validates).
struct Config {
  double dt;
  config::ParamSetFile initial;
  platform::Geometry geometry;
};
Config load(const cli::Args& args) {
  const double dt = service::nominal_step(args);
  return {dt, config::load_param_set(args.get("--params"), dt),
          config::load_geometry(args.get("--geometry"))};
}

// The washout service: its stage on the sample thread, the targets and the status on this one.
class WashoutNode {
 public:
  WashoutNode(cli::Args& args, const Config& cfg);
  ~WashoutNode() { motion_in_.stop(); }
  WashoutNode(const WashoutNode&) = delete;
  WashoutNode& operator=(const WashoutNode&) = delete;
  void run();  // this thread's cycle, until a stop is requested
  void report() const;

 private:
  void on_sample(const msg::AircraftMotion& a);  // 2, on the sample thread
  bool take_targets();                           // 1
  void say_resets();
  void publish_status(bool due);               // 3
  void monitor(const msg::AircraftMotion& a);  // 2b, on the sample thread

  stages::WashoutStage stage_;  // the sample thread's alone
  service::RealtimeStart realtime_;
  bus::Participant part_;
  TargetsIntake targets_in_;
  bus::Writer<msg::PlatformPose, msg::PlatformPosePubSubType> pose_out_;
  bus::Writer<msg::ParamStatus, msg::ParamStatusPubSubType> status_out_;
  bus::Writer<msg::CueMonitor, msg::CueMonitorPubSubType> monitor_out_;
  // Between this thread and the sample thread: accepted sets in, the effective set out.
  service::Handoff<washout::WashoutParams> target_box_{1}, effective_box_{1};
  std::atomic<double> t_last_{0};  // s: the last sample's time, for the status header
  std::atomic<unsigned long long> resets_total_{0};  // filter resets, for the log
  // The sample thread's.
  msg::PlatformPose pose_;
  unsigned long long seq_ = 0, samples_ = 0;
  const double monitor_hz_;  // 0: no monitor stream
  math::Decimator monitor_due_;
  math::Boxcar<18> monitor_mean_;
  msg::CueMonitor monitor_;
  bool hand_out_ = false;  // the effective set moved since it was last handed out
  washout::WashoutParams handed_;
  // This thread's.
  msg::ParamStatus status_;
  washout::WashoutParams effective_, moved_, accepted_;
  std::vector<std::size_t> limited_;
  bool was_limiting_ = true;
  std::uint32_t was_unseen_ = 0;
  unsigned long long resets_seen_ = 0;
  std::int64_t next_status_ns_ = 0;
  // Declared after all it uses, so that it stops first.
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion_in_;
  std::unique_ptr<service::MatchWatch> seen_;
};

WashoutNode::WashoutNode(cli::Args& args, const Config& cfg)
    : stage_(cfg.initial.params, cfg.geometry.pilot_head, cfg.dt),
      realtime_(args, kName),  // before the participant
      part_(service::participant_options(args, kName)),
      targets_in_(part_, cfg.dt, cfg.initial),
      pose_out_(part_, bus::topic::kPlatformPose, part_.stream_profile()),
      status_out_(part_, bus::topic::kParamStatus, "state"),
      monitor_out_(part_, bus::topic::kCueMonitor, "stream_be"),
      monitor_hz_(args.get_double("--monitor-rate")),
      monitor_due_(monitor_hz_ > 0 ? monitor_hz_ : 1),
      effective_(cfg.initial.params),
      motion_in_(part_, bus::topic::kAircraftMotion, part_.stream_profile(),
                 [this](const msg::AircraftMotion& a) { on_sample(a); }) {
  realtime_.raise_new_threads();  // the participant's threads
  // This thread's parameter loop writes the status through the participant, whose send lock
  // the sample path's writes take too: at normal priority, preempted while holding it, it
  // would hold the poses up. It goes real-time once the start-up is over.
  service::raise_loop_priority(args, kName, service::kDdsPriority);
  service::announce_ready(kName);
  // Says on the log, until it has, when a peer it needs is not to be seen (discovery).
  seen_ = std::make_unique<service::MatchWatch>(
      kName,
      std::vector<service::MatchWatch::Need>{
          {"aircraft motion (motioncue-flight)", "flight", [this] { return motion_in_.matched(); }},
          {"platform-pose readers (motioncue-actuators)", "actuators",
           [this] { return pose_out_.matched(); }}});
}

// A set handed over? (try_take: never waits) Then the stage's step, and the pose; while the
// effective set moves, a copy of it handed out (try_put: never waits; tried again next sample).
void WashoutNode::on_sample(const msg::AircraftMotion& a) {
  if (target_box_.try_take_newest(handed_)) stage_.set_target(handed_);  // ramp toward it
  const auto step =
      stage_.step(a.header().sample_time_s(), a.header().epoch(), service::washout_input(a));
  if (step == stages::WashoutStage::Step::kNotAfter) return;  // never step backwards
  t_last_.store(stage_.time(), std::memory_order_relaxed);
  resets_total_.store(stage_.resets(), std::memory_order_relaxed);
  service::fill_pose(pose_, stage_.output(), stage_.rejected_steps(), stage_.resets(),
                     stage_.fault());
  pose_.deadline_misses(motion_in_.deadline_misses());
  service::derive_header(pose_.header(), a.header(), ++seq_);
  pose_out_.write(pose_);
  if (monitor_hz_ > 0) monitor(a);
  ++samples_;
  hand_out_ |= stage_.take_moved();
  if (hand_out_ && effective_box_.try_put(stage_.effective())) hand_out_ = false;
}

// The display stream: the mean of what the aircraft gave and the washout commanded since the
// last, at --monitor-rate on the stream's own time.
void WashoutNode::monitor(const msg::AircraftMotion& a) {
  // What is averaged, and where each mean goes: the same order on both sides.
  const std::array<const std::array<double, 3>*, 6> in{&a.specific_force(),  &a.body_rate(),
                                                       &pose_.pilot_force(), &pose_.body_rate(),
                                                       &pose_.position(),    &pose_.attitude()};
  const std::array<std::array<double, 3>*, 6> out{
      &monitor_.aircraft_force(), &monitor_.aircraft_rate(), &monitor_.pilot_force(),
      &monitor_.body_rate(),      &monitor_.position(),      &monitor_.attitude()};
  std::array<double, 18> v{};
  for (std::size_t k = 0; k < in.size(); ++k) std::copy_n(in[k]->begin(), 3, v.begin() + 3 * k);
  monitor_mean_.add(v);
  if (!monitor_due_.due(stage_.time())) return;
  monitor_.samples(monitor_mean_.count());
  v = monitor_mean_.take();
  for (std::size_t k = 0; k < out.size(); ++k) std::copy_n(v.begin() + 3 * k, 3, out[k]->begin());
  monitor_.header() = pose_.header();
  monitor_out_.write(monitor_);
}

void WashoutNode::run() {
  while (!runtime::stop_requested()) {
    const bool due = take_targets();
    say_resets();
    publish_status(due);
  }
  motion_in_.stop();  // no sample after this: the report reads the sample thread's counts
}

// Parameter targets, validated as a whole set, handed over whole or refused; the effective set
// the sample thread handed out. True when the status is due.
bool WashoutNode::take_targets() {
  const bool due = targets_in_.poll(std::chrono::milliseconds(20));
  if (targets_in_.take_accepted(&accepted_)) target_box_.put(accepted_);
  const bool moved_now = effective_box_.try_take_newest(moved_);
  if (moved_now) effective_ = moved_;
  if (due || moved_now) limited_ = still_limited(targets_in_.target(), effective_);
  return due;
}

void WashoutNode::say_resets() {
  const unsigned long long resets = resets_total_.load(std::memory_order_relaxed);
  if (resets == resets_seen_) return;
  resets_seen_ = resets;
  std::fprintf(stderr, "%s: non-finite filter state: reset to neutral (%llu so far)\n", kName,
               resets_seen_);
}

// On a new target, when rate limiting starts or ends, when what it cannot see changes, and
// every 0.5 s, samples or not. No DDS write is made under a lock.
void WashoutNode::publish_status(bool due) {
  const std::int64_t now = runtime::monotonic_ns();
  const bool limiting = !limited_.empty();
  const std::uint32_t unseen = seen_->missing();
  if (!(due || limiting != was_limiting_ || unseen != was_unseen_ || now >= next_status_ns_))
    return;
  was_unseen_ = unseen;
  status_.unseen(seen_->peers(unseen));
  status_.header().seq(status_.header().seq() + 1);
  status_.header().sample_time_s(t_last_.load(std::memory_order_relaxed));
  status_.header().stamp_ns(now);
  status_.target_revision(targets_in_.revision());
  status_.set_name(targets_in_.set_name());
  status_.rate_limiting(limiting);
  status_.limited().clear();
  for (std::size_t i : limited_)
    status_.limited().push_back(washout::ParamSchema::instance().specs()[i].name);
  service::fill_params(status_.effective(), effective_);
  status_.rejected_reason(targets_in_.rejected());
  status_.targets_log().assign(targets_in_.log().begin(), targets_in_.log().end());
  status_out_.write(status_);
  next_status_ns_ = now + 500'000'000;
  was_limiting_ = limiting;
}

void WashoutNode::report() const {
  std::printf(
      "%s: %llu samples, %llu rejected by the filter, %llu filter resets, %llu gaps clamped, "
      "%llu out of order, %llu too soon, %llu deadline misses while the stream ran\n",
      kName, samples_, static_cast<unsigned long long>(stage_.rejected_steps()), stage_.resets(),
      stage_.guard().clamped(), stage_.guard().out_of_order(), stage_.guard().too_soon(),
      motion_in_.deadline_misses());
}

int run(cli::Args& args) {
  WashoutNode node(args, load(args));
  node.run();
  node.report();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "The hybrid washout filter, stepped on each aircraft motion sample.",
      [](cli::Args& a) {
        a.option("--params", "FILE.yaml", "the parameter set to start with",
                 service::config_dir() + "/washout/AW4G.yaml")
            .option("--geometry", "FILE.yaml", "motion-base geometry (the pilot's head position)",
                    service::config_dir() + "/platform/default.yaml")
            .flag("--realtime", "SCHED_FIFO and locked memory (root or RLIMIT_RTPRIO)")
            .option("--rate", "HZ", "nominal aircraft sample rate (guards dt)", "500")
            .option("--monitor-rate", "HZ",
                    "the display stream's rate (motioncue/cue_monitor; 0: none)", "30")
            .range("--monitor-rate", 0, 100, "Hz")
            .range("--rate", 10, 10000, "Hz");
      },
      run, [](const cli::Args& a) { load(a); });
}
