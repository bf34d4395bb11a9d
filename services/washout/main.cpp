// motioncue-washout: the hybrid washout filter, stepped on each aircraft sample.
//
// Two threads share the filter and the limiter under one mutex:
//  1. this one, woken by parameter targets or every 20 ms: new targets? Validate the whole set;
//     hand it to the eq. (5) rate limiter, or refuse it with a reason in the status (nothing
//     changes then);
//  2. the sample reader's, for each aircraft sample in order as it arrives: derive dt from the
//     sample times (guarded), step the rate limiter and push the effective set into the filter,
//     step the filter, publish the platform pose. (Ramps advance with the samples: the
//     washout's own loop rate.) No handoff to another thread: the lowest latency and CPU;
//  3. this one again: publish the parameter status on a new target, when rate limiting starts
//     or ends, and every 0.5 s, samples or not.
#include <cstdio>
#include <mutex>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/washout/param_limiter.hpp"
#include "motioncue/washout/param_schema.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-washout";

int run(cli::Args& args) {
  const double dt_nominal = service::nominal_step(args);
  const config::ParamSetFile initial = config::load_param_set(args.get("--params"), dt_nominal);
  const platform::Geometry geometry = config::load_geometry(args.get("--geometry"));

  washout::WashoutFilter filter(initial.params, geometry.pilot_head);
  washout::ParamRateLimiter limiter(initial.params);
  std::string set_name = initial.configuration, rejected;
  unsigned long long target_revision = 0;

  bus::Participant part(service::participant_options(args, kName));
  bus::Reader<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_in(
      part, bus::topic::kParamTargets, "state");
  bus::Writer<msg::PlatformPose, msg::PlatformPosePubSubType> pose_out(
      part, bus::topic::kPlatformPose, part.stream_profile());
  bus::Writer<msg::ParamStatus, msg::ParamStatusPubSubType> status_out(
      part, bus::topic::kParamStatus, "state");
  // Before the sample reader: its receiving thread inherits the priority.
  if (args.has("--realtime")) service::raise_loop_priority(kName);

  // The filter and the limiter, shared by the sample thread (2) and this one (1, 3).
  std::mutex m;
  msg::PlatformPose pose;
  unsigned long long seq = 0, samples = 0, resets = 0;
  double t_prev = 0, fault_until = -1;
  // A reset is flagged on the poses for this long (s of sample time): longer than any gap a
  // best-effort stream may leave, so the platform sees it and settles.
  constexpr double kFaultHold = 0.1;
  service::StepGuard step_guard(dt_nominal);

  // 2. Each aircraft sample, on the thread that receives it. Declared after all it uses, so it
  // stops first.
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion_in(
      part, bus::topic::kAircraftMotion, part.stream_profile(), [&](const msg::AircraftMotion& a) {
        std::lock_guard<std::mutex> lk(m);
        const auto dt_or = step_guard.dt(a.header().sample_time_s());
        if (!dt_or) return;  // not after the previous sample: never step backwards
        const double dt = *dt_or;
        t_prev = a.header().sample_time_s();
        if (limiter.limiting()) {  // eq. (5) at the loop rate, then into the filter
          limiter.step(dt);
          filter.set_params(limiter.effective());
        }
        // A non-finite aircraft sample is refused (the pose holds), and flagged: the flight
        // model is broken, so the base is to settle.
        if (!filter.step(service::washout_input(a), dt)) fault_until = t_prev + kFaultHold;
        if (filter.resets() != resets) {  // its state went non-finite: reset to neutral
          resets = filter.resets();
          fault_until = t_prev + kFaultHold;
          std::fprintf(stderr, "%s: non-finite filter state at t = %.3f s: reset to neutral\n",
                       kName, t_prev);
        }
        service::fill_pose(pose, filter.output(), filter.rejected_steps(), resets,
                           t_prev < fault_until);
        service::derive_header(pose.header(), a.header(), ++seq);
        pose_out.write(pose);
        ++samples;
      });
  service::announce_ready(kName);

  msg::ParamTargets targets;
  msg::ParamStatus status;
  bool was_limiting = true;
  std::int64_t next_status_ns = 0;
  while (!bus::stop_requested()) {
    targets_in.wait(std::chrono::milliseconds(20));
    std::lock_guard<std::mutex> lk(m);
    // 1. Parameter targets (validated as a whole set, applied whole or refused).
    bool status_due = false;
    while (targets_in.take(targets)) {
      washout::WashoutParams p;
      std::string why;
      if (service::params_from(targets.params(), targets.cost_order(), p, &why)) {
        const auto issues = washout::validate(p, dt_nominal);
        if (issues.empty()) {
          limiter.set_target(p);
          filter.set_params(limiter.effective());  // the cost order switches at once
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

    // 3. Parameter status.
    const std::int64_t now = bus::monotonic_ns();
    if (status_due || limiter.limiting() != was_limiting || now >= next_status_ns) {
      status.header().seq(status.header().seq() + 1);
      status.header().sample_time_s(t_prev);
      status.header().stamp_ns(now);
      status.target_revision(target_revision);
      status.set_name(set_name);
      status.rate_limiting(limiter.limiting());
      status.limited().clear();
      for (std::size_t i : limiter.limited())
        status.limited().push_back(washout::ParamSchema::instance().specs()[i].name);
      service::fill_params(status.effective(), limiter.effective());
      status.rejected_reason(rejected);
      status_out.write(status);
      next_status_ns = now + 500'000'000;
      was_limiting = limiter.limiting();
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
            .flag("--realtime", "run the loop thread SCHED_FIFO (root)")
            .option("--rate", "HZ", "nominal aircraft sample rate (guards dt)", "500");
      },
      run);
}
