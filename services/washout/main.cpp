// motioncue-washout: the hybrid washout filter, stepped on each aircraft sample.
//
// The filter and the eq. (5) limiter belong to the sample thread alone; nothing it does waits
// on another thread or holds a lock another thread can hold long:
//  1. this thread, woken by parameter targets or every 20 ms: new targets? Validate the whole
//     set (off the sample path); hand it over, or refuse it with a reason in the status (nothing
//     changes then);
//  2. the sample reader's thread, for each aircraft sample in order as it arrives: a set handed
//     over? (try_take: never waits) Derive dt from the sample times (guarded), step the rate
//     limiter and push the effective set into the filter, step the filter, publish the platform
//     pose; while the effective set moves, hand a copy of it out (try_put: never waits; skipped
//     when this thread holds the lock, and tried again on the next sample). Ramps advance with
//     the samples: the washout's own loop rate;
//  3. this thread again: publish the parameter status (the effective set the sample thread
//     handed out, against the accepted targets) on a new target, when rate limiting starts or
//     ends, and every 0.5 s, samples or not. No DDS write is made under a lock.
#include <atomic>
#include <cstdio>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/handoff.hpp"
#include "motioncue/service/match_watch.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/washout/param_limiter.hpp"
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

int run(cli::Args& args) {
  const double dt_nominal = service::nominal_step(args);
  const config::ParamSetFile initial = config::load_param_set(args.get("--params"), dt_nominal);
  const platform::Geometry geometry = config::load_geometry(args.get("--geometry"));

  washout::WashoutFilter filter(initial.params, geometry.pilot_head);
  washout::ParamRateLimiter limiter(initial.params);
  std::string set_name = initial.configuration, rejected;
  unsigned long long target_revision = 0;

  service::RealtimeStart realtime(args, kName);  // before the participant
  bus::Participant part(service::participant_options(args, kName));
  bus::Reader<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_in(
      part, bus::topic::kParamTargets, "state");
  bus::Writer<msg::PlatformPose, msg::PlatformPosePubSubType> pose_out(
      part, bus::topic::kPlatformPose, part.stream_profile());
  bus::Writer<msg::ParamStatus, msg::ParamStatusPubSubType> status_out(
      part, bus::topic::kParamStatus, "state");

  // Between this thread and the sample thread: accepted sets in, the effective set out.
  service::Handoff<washout::WashoutParams> target_box(1), effective_box(1);
  std::atomic<double> t_last{0};  // s: the last sample's time, for the status header
  std::atomic<unsigned long long> resets_total{0};  // filter resets, for the log

  // 2. Each aircraft sample, on the thread that receives it. Declared after all it uses, so it
  // stops first.
  msg::PlatformPose pose;
  unsigned long long seq = 0, samples = 0, resets = 0;
  double fault_until = -1;
  bool hand_out = false;  // the effective set moved since it was last handed out
  washout::WashoutParams handed;
  // A reset is flagged on the poses for this long (s of sample time): longer than any gap a
  // best-effort stream may leave, so the platform sees it and settles.
  constexpr double kFaultHold = 0.1;
  service::StepGuard step_guard(dt_nominal);
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion_in(
      part, bus::topic::kAircraftMotion, part.stream_profile(), [&](const msg::AircraftMotion& a) {
        if (target_box.try_take_newest(handed)) {  // a validated set: ramp toward it
          limiter.set_target(handed);
          filter.set_params(limiter.effective());  // the cost order switches at once
          hand_out = true;
        }
        const auto dt_or = step_guard.dt(a.header().sample_time_s(), a.header().epoch());
        if (!dt_or) return;  // not after the previous sample: never step backwards
        const double dt = *dt_or;
        const double t = a.header().sample_time_s();
        t_last.store(t, std::memory_order_relaxed);
        if (limiter.limiting()) {  // eq. (5) at the loop rate, then into the filter
          limiter.step(dt);
          filter.set_params(limiter.effective());
          hand_out = true;
        }
        // A non-finite aircraft sample is refused (the pose holds), and flagged: the flight
        // model is broken, so the base is to settle.
        if (!filter.step(service::washout_input(a), dt)) fault_until = t + kFaultHold;
        if (filter.resets() != resets) {  // its state went non-finite: reset to neutral
          resets = filter.resets();
          fault_until = t + kFaultHold;
          resets_total.store(resets, std::memory_order_relaxed);
        }
        service::fill_pose(pose, filter.output(), filter.rejected_steps(), resets, t < fault_until);
        service::derive_header(pose.header(), a.header(), ++seq);
        pose_out.write(pose);
        ++samples;
        if (hand_out && effective_box.try_put(limiter.effective())) hand_out = false;
      });
  realtime.raise_new_threads();  // the participant's threads
  // This thread's parameter loop writes the status through the participant, whose send lock
  // the sample path's writes take too: at normal priority, preempted while holding it, it
  // would hold the poses up. It goes real-time once the start-up is over.
  service::raise_loop_priority(args, kName, service::kDdsPriority);
  service::announce_ready(kName);
  // Says on the log, until it has, when a peer it needs is not to be seen (discovery).
  service::MatchWatch seen(
      kName, {{"aircraft motion (motioncue-flight)", "flight", [&] { return motion_in.matched(); }},
              {"platform-pose readers (motioncue-actuators)", "actuators",
               [&] { return pose_out.matched(); }}});

  msg::ParamTargets targets;
  msg::ParamStatus status;
  washout::WashoutParams target = initial.params, effective = initial.params, moved;
  std::vector<std::size_t> limited;
  bool was_limiting = true;
  std::uint32_t was_unseen = 0;
  unsigned long long resets_seen = 0;
  std::int64_t next_status_ns = 0;
  while (!bus::stop_requested()) {
    targets_in.wait(std::chrono::milliseconds(20));
    // 1. Parameter targets (validated as a whole set, handed over whole or refused).
    bool status_due = false;
    while (targets_in.take(targets)) {
      washout::WashoutParams p;
      std::string why;
      if (service::plain_name("set name", targets.set_name(), &why) &&
          service::params_from(targets.params(), targets.cost_order(), p, &why)) {
        const auto issues = washout::validate(p, dt_nominal);
        if (issues.empty()) {
          target_box.put(p);
          target = p;
          set_name = targets.set_name();
          target_revision = targets.revision();
          rejected.clear();
        } else {
          why = issues.front().name + ": " + issues.front().message;
        }
      }
      if (!why.empty())
        rejected = "revision " + std::to_string(targets.revision()) + " refused: " + why;
      status_due = true;
    }
    const bool moved_now = effective_box.try_take_newest(moved);
    if (moved_now) effective = moved;
    if (status_due || moved_now) limited = still_limited(target, effective);
    if (resets_total.load(std::memory_order_relaxed) != resets_seen) {
      resets_seen = resets_total.load(std::memory_order_relaxed);
      std::fprintf(stderr, "%s: non-finite filter state: reset to neutral (%llu so far)\n", kName,
                   resets_seen);
    }

    // 3. Parameter status.
    const std::int64_t now = bus::monotonic_ns();
    const bool limiting = !limited.empty();
    const std::uint32_t unseen = seen.missing();
    if (status_due || limiting != was_limiting || unseen != was_unseen || now >= next_status_ns) {
      was_unseen = unseen;
      status.unseen(seen.peers(unseen));
      status.header().seq(status.header().seq() + 1);
      status.header().sample_time_s(t_last.load(std::memory_order_relaxed));
      status.header().stamp_ns(now);
      status.target_revision(target_revision);
      status.set_name(set_name);
      status.rate_limiting(limiting);
      status.limited().clear();
      for (std::size_t i : limited)
        status.limited().push_back(washout::ParamSchema::instance().specs()[i].name);
      service::fill_params(status.effective(), effective);
      status.rejected_reason(rejected);
      status_out.write(status);
      next_status_ns = now + 500'000'000;
      was_limiting = limiting;
    }
  }
  motion_in.stop();
  std::printf(
      "%s: %llu samples, %llu rejected by the filter, %llu filter resets, %llu gaps clamped, "
      "%llu out of order, %llu too soon, %llu deadline misses while the stream ran\n",
      kName, samples, static_cast<unsigned long long>(filter.rejected_steps()), resets,
      step_guard.clamped(), step_guard.out_of_order(), step_guard.too_soon(),
      motion_in.deadline_misses());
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
            .option("--rate", "HZ", "nominal aircraft sample rate (guards dt)", "500");
      },
      run);
}
