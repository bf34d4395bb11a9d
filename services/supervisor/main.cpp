// motioncue-supervisor: owns the washout's target parameter set.
//
// At start: load the set from --params and publish it as the target (reliable, transient
// local, so a washout that starts later gets it). Then a slow tick: the supervisor status
// every second.
#include <cstdio>

#include "ControlPubSubTypes.h"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/service/convert.hpp"
#include "motioncue/service/service.hpp"
#include "motioncue/washout/param_schema.hpp"

using namespace motioncue;

namespace {

constexpr const char* kName = "motioncue-supervisor";

int run(cli::Args& args) {
  const config::ParamSetFile set = config::load_param_set(args.get("--params"));
  bus::Participant part(service::participant_options(args, kName));
  bus::Writer<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_out(
      part, bus::topic::kParamTargets, "state");
  bus::Writer<msg::SupervisorStatus, msg::SupervisorStatusPubSubType> status_out(
      part, bus::topic::kSupervisorStatus, "state");

  msg::ParamTargets targets;
  targets.header().seq(1);
  targets.header().stamp_ns(bus::monotonic_ns());
  targets.revision(1);
  targets.set_name(set.configuration);
  targets.cost_order(std::string(washout::cost_order_name(set.params.cost_order)));
  service::fill_params(targets.params(), set.params);
  targets_out.write(targets);
  service::announce_ready(kName);

  msg::SupervisorStatus st;
  st.active_set(set.configuration);
  while (!bus::stop_requested()) {
    st.header().seq(st.header().seq() + 1);
    st.header().stamp_ns(bus::monotonic_ns());
    status_out.write(st);
    for (int i = 0; i < 10 && !bus::stop_requested(); ++i)
      bus::sleep_until_ns(bus::monotonic_ns() + 100'000'000);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::service_main(
      argc, argv, kName, "Supervisor: owns and publishes the washout's target parameter set.",
      [](cli::Args& a) {
        a.option("--params", "FILE.yaml", "the parameter set to publish",
                 service::config_dir() + "/washout/AW4G.yaml");
      },
      run);
}
