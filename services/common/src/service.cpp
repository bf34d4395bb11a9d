#include "motioncue/service/service.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "motioncue/config/config_error.hpp"

namespace motioncue::service {

std::string config_dir() {
  if (const char* env = std::getenv("MOTIONCUE_CONFIG_DIR")) return env;
  return MOTIONCUE_DEFAULT_CONFIG_DIR;
}

bus::ParticipantOptions participant_options(const cli::Args& args, const std::string& name) {
  bus::ParticipantOptions o;
  o.domain = static_cast<int>(args.get_int("--domain", 0, 101));
  o.qos_file = args.get("--qos");
  o.name = name;
  const std::string streams = args.get("--streams");
  if (streams != "best-effort" && streams != "reliable")
    throw cli::UsageError("--streams: '" + streams + "' is not best-effort or reliable");
  o.reliable_streams = streams == "reliable";
  try {
    o.transport = bus::parse_transport(args.get("--transport"));
  } catch (const std::runtime_error& e) {
    throw cli::UsageError(std::string("--transport: ") + e.what());
  }
  return o;
}

int service_main(int argc, char** argv, const std::string& name, const std::string& summary,
                 const std::function<void(cli::Args&)>& declare,
                 const std::function<int(cli::Args&)>& run) {
  try {
    cli::Args args(name, summary);
    args.option("--domain", "N", "DDS domain id, 0..101", "0")
        .option("--config", "FILE.yaml", "options from a YAML file (keys: option names)")
        .option("--qos", "FILE.xml", "Fast DDS QoS profiles", config_dir() + "/qos/motioncue.xml")
        .option("--transport", "udp|shm|lan",
                "loopback UDP, loopback shared memory, or every interface (several computers)",
                "udp")
        .option("--streams", "best-effort|reliable",
                "loop-rate streams: best effort (real time) or reliable (complete recordings); "
                "the same on every process",
                "best-effort");
    declare(args);
    if (!args.parse(argc, argv)) return 0;
    if (args.has("--config")) args.apply_config_file(args.get("--config"));
    bus::install_shutdown_handlers();
    return run(args);
  } catch (const cli::UsageError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

void raise_loop_priority(const std::string& name, int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
    std::fprintf(stderr,
                 "%s: --realtime: cannot use SCHED_FIFO (needs root or CAP_SYS_NICE); "
                 "running at normal priority\n",
                 name.c_str());
}

double nominal_step(const cli::Args& args) {
  const double rate = args.get_double("--rate");
  if (!(rate > 0)) throw cli::UsageError("--rate must be > 0");
  return 1.0 / rate;
}

std::string own_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  const std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  return p.substr(0, p.rfind('/'));
}

std::optional<double> StepGuard::dt(double t) {
  if (!started_) {
    started_ = true;
    prev_ = t;
    return dt_;
  }
  double dt = t - prev_;
  if (!(dt > 0)) {
    ++out_of_order_;
    return std::nullopt;
  }
  if (dt < min_ * dt_) {
    ++too_soon_;
    return std::nullopt;
  }
  if (dt > max_ * dt_) {
    dt = max_ * dt_;
    ++clamped_;
  }
  prev_ = t;
  return dt;
}

void announce_ready(const std::string& name) {
  std::printf("%s: ready\n", name.c_str());
  std::fflush(stdout);
}

}  // namespace motioncue::service
