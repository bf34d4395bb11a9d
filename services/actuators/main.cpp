// motioncue-actuators: actuator transformation and soft limiting, stepped on each pose.
//
// Each platform pose, in order, on the thread that receives it: derive dt from the sample times
// (guarded), inverse kinematics, soft, rate and hard limiting, forward kinematics of the
// limited lengths, publish the actuator command.
#include <cstdio>

#include "PlatformPubSubTypes.h"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/match_watch.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/stages/actuator_stage.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-actuators";

// What the actuator stage loads before its participant (and --check validates).
platform::Geometry load(const cli::Args& args) {
  service::nominal_step(args);
  return config::load_geometry(args.get("--geometry"));
}

int run(cli::Args& args) {
  const double dt_nominal = service::nominal_step(args);
  const platform::Geometry geometry = load(args);
  stages::ActuatorStage stage(geometry, dt_nominal);  // belongs to the pose thread

  service::RealtimeStart realtime(args, kName);  // before the participant
  bus::Participant part(service::participant_options(args, kName));
  bus::Writer<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> cmd_out(
      part, bus::topic::kActuatorCommand, part.stream_profile());

  // Each pose, on the thread that receives it. Declared after all it uses, so it stops first.
  msg::ActuatorCommand cmd;
  unsigned long long seq = 0, limited = 0;
  bus::Reader<msg::PlatformPose, msg::PlatformPosePubSubType> pose_in(
      part, bus::topic::kPlatformPose, part.stream_profile(), [&](const msg::PlatformPose& pose) {
        const platform::ActuatorOutput* o =
            stage.step(pose.header().sample_time_s(), pose.header().epoch(), service::pose_of(pose),
                       pose.fault());
        if (o == nullptr) return;  // never step backwards
        if (o->command.limited() != 0) ++limited;
        service::fill_command(cmd, *o, stage.hard_clips());
        cmd.deadline_misses(pose_in.deadline_misses());  // its members exist before any call
        service::derive_header(cmd.header(), pose.header(), ++seq);
        cmd_out.write(cmd);
      });
  realtime.raise_new_threads();  // the participant's threads, not this one
  service::announce_ready(kName);
  // Says on the log, until it has, when a peer it needs is not to be seen (discovery).
  service::MatchWatch seen(
      kName, {{"platform poses (motioncue-washout)", "washout", [&] { return pose_in.matched(); }},
              {"actuator-command readers (motioncue-platform)", "platform",
               [&] { return cmd_out.matched(); }}});
  runtime::wait_for_stop();
  pose_in.stop();

  std::printf(
      "%s: %llu commands, limiting acted in %llu, hard clips %llu, %llu deadline misses while the "
      "stream ran\n",
      kName, seq, limited, static_cast<unsigned long long>(stage.hard_clips()),
      pose_in.deadline_misses());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName,
      "Actuator transformation and soft limiting, stepped on each platform pose.",
      [](cli::Args& a) {
        a.option("--geometry", "FILE.yaml", "motion-base geometry",
                 service::config_dir() + "/platform/default.yaml")
            .flag("--realtime", "SCHED_FIFO and locked memory (root or RLIMIT_RTPRIO)")
            .option("--rate", "HZ", "nominal pose rate (guards dt)", "500")
            .range("--rate", 10, 10000, "Hz");
      },
      run, [](const cli::Args& a) { load(a); });
}
