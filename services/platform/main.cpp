// motioncue-platform: motion-base I/O with the simulated base (the default driver).
//
// Its own servo loop at --rate (default 1 kHz) on absolute deadlines; it never blocks on DDS
// (takes are non-blocking, writes are reliable KEEP_LAST and never wait). Each tick:
//  1. motion commands (engage, park, emergency stop, reset fault): applied directly, acked in
//     the state with a reason when refused;
//  2. the newest actuator command, if any: to the base (restarts its watchdog), with its
//     latency from the aircraft sample's origin stamp to its arrival here;
//  3. one base step: modes, watchdog (commands late, stopped or non-finite settle the base),
//     driver write and read;
//  4. the platform state: after every command taken, every motion command and every change of
//     mode, and otherwise at --idle-state-rate. One state per command keeps each command's
//     latency visible; not publishing the ticks between saves most of the loop's cost (a DDS
//     write is the dearest thing it does).
#include <cmath>
#include <cstdio>

#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-platform";

int run(cli::Args& args) {
  const double rate = args.get_double("--rate");
  if (!(rate >= 100 && rate <= 10000)) throw cli::UsageError("--rate must be in [100, 10000] Hz");
  const double idle_rate = args.get_double("--idle-state-rate");
  if (!(idle_rate >= 10 && idle_rate <= rate))
    throw cli::UsageError("--idle-state-rate must be in [10, --rate] Hz");
  const auto idle_ticks = static_cast<unsigned long long>(std::lround(rate / idle_rate));
  const platform::Geometry geometry = config::load_geometry(args.get("--geometry"));
  platform::SimulatedDriver driver(geometry, platform::park_lengths(geometry));
  platform::MotionBase base(geometry, driver);

  // Participants first, then the loop thread's priority: DDS threads inherit the creator's.
  bus::Participant part(service::participant_options(args, kName));
  bus::Reader<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> cmd_in(
      part, bus::topic::kActuatorCommand, part.stream_profile(true), /*listen=*/true);
  bus::Reader<msg::MotionCommand, msg::MotionCommandPubSubType> motion_in(
      part, bus::topic::kMotionCommand, "command", /*listen=*/true);
  bus::Writer<msg::PlatformState, msg::PlatformStatePubSubType> state_out(
      part, bus::topic::kPlatformState, part.stream_profile());
  if (args.has("--realtime")) service::raise_loop_priority(kName);
  if (args.has("--engage")) base.engage();
  service::announce_ready(kName);

  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  const double dt = 1.0 / rate;
  msg::ActuatorCommand cmd;
  msg::MotionCommand mc;
  msg::PlatformState st;
  unsigned long long tick = 0, seq = 0, received = 0, overruns = 0, last_state_tick = 0;
  platform::Mode last_mode = base.status().mode;
  std::int64_t deadline = bus::monotonic_ns();
  while (!bus::stop_requested()) {
    deadline += period_ns;
    bus::sleep_until_ns(deadline);
    const std::int64_t now = bus::monotonic_ns();
    if (now > deadline + period_ns) {  // overran by more than a tick: re-anchor, count it
      ++overruns;
      deadline = now;
    }

    ++tick;
    bool acked = false;
    while (motion_in.take(mc)) {  // 1
      acked = true;
      std::string why;
      bool ok = true;
      switch (mc.kind()) {
        case msg::MotionCommandKind::ENGAGE:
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
      }
      st.last_motion_command_id(mc.id());
      st.last_motion_command_accepted(ok);
      service::set_text(st.last_motion_command_reason(), why);
      std::printf("%s: motion command %llu from %s: %s%s\n", kName,
                  static_cast<unsigned long long>(mc.id()), mc.source().c_str(),
                  ok ? "done" : "refused: ", why.c_str());
      std::fflush(stdout);
    }
    bool fresh = false;  // 2
    while (cmd_in.take(cmd)) fresh = true;
    if (fresh) {
      base.command(service::lengths_of(cmd));
      ++received;
      st.command_seq(cmd.header().seq());
      st.command_sample_time_s(cmd.header().sample_time_s());
      st.command_latency_ns(cmd_in.last_arrival_ns() - cmd.header().origin_stamp_ns());
    }
    const platform::BaseStatus& bs = base.step(dt);  // 3
    const bool mode_changed = bs.mode != last_mode;
    last_mode = bs.mode;
    if (!(fresh || acked || mode_changed || tick - last_state_tick >= idle_ticks)) continue;
    last_state_tick = tick;  // 4
    service::fill_state(st, bs, base.achieved_pose());
    st.tick(tick);
    st.commands_received(received);
    st.header().seq(++seq);
    st.header().sample_time_s(st.command_sample_time_s());
    st.header().origin_stamp_ns(cmd.header().origin_stamp_ns());
    st.header().stamp_ns(bus::monotonic_ns());
    state_out.write(st);
  }
  std::printf(
      "%s: %llu ticks, %llu commands, %llu states, %llu overruns, %llu faults, final mode %s\n",
      kName, tick, received, seq, overruns, static_cast<unsigned long long>(base.status().faults),
      platform::mode_name(base.status().mode));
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
            .option("--idle-state-rate", "HZ",
                    "platform state rate while no commands arrive (otherwise one per command)",
                    "100")
            .flag("--engage", "engage at start (otherwise wait for an ENGAGE motion command)")
            .flag("--realtime", "run the servo loop SCHED_FIFO (root)");
      },
      run);
}
