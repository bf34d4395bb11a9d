#include "motioncue/service/service.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <random>
#include <sstream>

#include "motioncue/config/config_error.hpp"
#include "motioncue/files/read_file.hpp"
#include "motioncue/service/shm_reclaim.hpp"
#include "motioncue/text/quote.hpp"

namespace motioncue::service {

std::string config_dir() {
  if (const char* env = std::getenv("MOTIONCUE_CONFIG_DIR")) return env;
  return MOTIONCUE_DEFAULT_CONFIG_DIR;
}

void refuse_secure_discovery_server(const cli::Args& args) {
  if (args.has("--security") && args.has("--discovery-server"))
    args.fail("--discovery-server",
              "cannot be used with --security (Fast DDS 2.9.1 has no secure discovery server): "
              "discover with --peers ADDR[,ADDR...] or by multicast");
}

std::vector<std::string> read_peers_file(const std::string& path) {
  std::string text;
  try {
    text = files::read_regular_file(path, files::kMaxConfigBytes);
  } catch (const std::runtime_error& e) {
    throw cli::FileError(e.what());
  }
  std::vector<std::string> peers;
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    line = line.substr(0, line.find('#'));
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::string addr = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    try {
      bus::parse_peers(addr);
    } catch (const std::runtime_error& e) {
      throw cli::FileError(path + ":" + std::to_string(line_no) + ": " + e.what() +
                           " (one IPv4 address a line; # starts a comment)");
    }
    if (std::find(peers.begin(), peers.end(), addr) == peers.end()) peers.push_back(addr);
  }
  if (peers.empty()) throw cli::FileError(path + ":1: no address in the peers file");
  return peers;
}

void refuse_unsecured(const cli::Args& args) {
  if (args.has("--security")) return;
  const char* env = std::getenv("MOTIONCUE_REQUIRE_SECURITY");
  const bool by_env = env != nullptr && std::string(env) == "1";
  if (!args.has("--require-security") && !by_env) return;
  throw cli::UsageError("security is required here (" +
                        std::string(args.has("--require-security")
                                        ? "--require-security"
                                        : "MOTIONCUE_REQUIRE_SECURITY=1, the unit's "
                                          "default") +
                        ") and no --security DIR is given: refusing to run unauthenticated");
}

bus::ParticipantOptions participant_options(const cli::Args& args, const std::string& name) {
  bus::ParticipantOptions o;
  o.domain = static_cast<int>(args.get_int("--domain", 0, 101));
  o.qos_file = args.get("--qos");
  o.name = name;
  const std::string streams = args.get("--streams");
  if (streams != "best-effort" && streams != "reliable")
    args.fail("--streams", text::quoted(streams) + " is not best-effort or reliable");
  o.reliable_streams = streams == "reliable";
  try {
    o.transport = bus::parse_transport(args.get("--transport"));
  } catch (const std::runtime_error& e) {
    args.fail("--transport", e.what());
  }
  try {
    if (args.has("--discovery-server"))
      o.discovery_servers = bus::parse_servers(args.get("--discovery-server"));
  } catch (const std::runtime_error& e) {
    args.fail("--discovery-server", e.what());
  }
  try {
    if (args.has("--peers")) o.peers = bus::parse_peers(args.get("--peers"));
  } catch (const std::runtime_error& e) {
    args.fail("--peers", e.what());
  }
  if (args.has("--peers-file"))  // the site's one list, and any --peers beside it
    for (const std::string& a : read_peers_file(args.get("--peers-file")))
      if (std::find(o.peers.begin(), o.peers.end(), a) == o.peers.end()) o.peers.push_back(a);
  if ((!o.discovery_servers.empty() || !o.peers.empty()) && o.transport != bus::Transport::kLan)
    throw cli::UsageError("--discovery-server, --peers and --peers-file are for --transport lan");
  if (args.has("--security")) {
    o.security_dir = args.get("--security");
    o.role = args.has("--role") ? args.get("--role") : default_role(name);
    refuse_secure_discovery_server(args);
  } else if (args.has("--role")) {
    throw cli::UsageError("--role is for --security");
  }
  refuse_unsecured(args);
  return o;
}

namespace {

// Fast DDS's shared-memory files that no live process holds (service::reclaim_stale_shm), said.
void reclaim_shm(const std::string& name) {
  const ShmReclaimed r = reclaim_stale_shm();
  if (r.segments + r.ports > 0)
    std::printf("%s: reclaimed %d shared-memory segments and %d ports of processes gone\n",
                name.c_str(), r.segments, r.ports);
}

}  // namespace

std::string default_role(const std::string& executable) {
  if (executable == "motioncue-console" || executable == "motioncue-suite") return "instructor";
  if (executable == "motioncue-record") return "recorder";
  const std::string prefix = "motioncue-";
  return executable.rfind(prefix, 0) == 0 ? executable.substr(prefix.size()) : executable;
}

int service_main(int argc, char** argv, const std::string& name, const std::string& summary,
                 const std::function<void(cli::Args&)>& declare,
                 const std::function<int(cli::Args&)>& run) {
  return service_main(argc, argv, name, summary, declare, run, nullptr);
}

int service_main(int argc, char** argv, const std::string& name, const std::string& summary,
                 const std::function<void(cli::Args&)>& declare,
                 const std::function<int(cli::Args&)>& run, const Check& check) {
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
                "best-effort")
        .option("--discovery-server", "HOST:PORT[,HOST:PORT...]",
                "discover through these Fast DDS discovery servers (no multicast needed; the k-th "
                "is fast-discovery-server -i k)")
        .option("--peers", "ADDR[,ADDR...]",
                "announce to these computers by unicast as well (no multicast needed)")
        .option("--peers-file", "FILE",
                "announce to the computers listed in FILE (one IPv4 address a line, # comments): "
                "the site's one list, shared by every service")
        .option("--security", "DIR",
                "DDS Security: authenticate with this role's identity from DIR "
                "(deploy/security/make-pki.sh) and talk only to authenticated, permitted peers")
        .option("--role", "NAME",
                "the identity to take from --security's DIR (default: " + default_role(name) + ")")
        .option("--cpus", "LIST",
                "run on these CPUs only, e.g. 0 or 0-1 (one computer: the chain on one CPU wakes "
                "without cross-CPU interrupts)");
    args.flag("--require-security",
              "refuse to run without --security (MOTIONCUE_REQUIRE_SECURITY=1 does the same: "
              "the systemd unit's default)");
    args.flag("--check",
              "check the options, --config's file and every file the service loads, and exit: 0 "
              "valid, 1 bad configuration, 2 bad usage");
    declare(args);
    if (!args.parse(argc, argv)) return 0;
    if (args.has("--config")) args.apply_config_file(args.get("--config"));
    if (args.has("--check")) {  // what run() would refuse at its start, without a participant
      bus::check_options(participant_options(args, name));  // QoS file, security files too
      requested_cpus(args);    // throws a UsageError on a list naming no CPU of this computer
      if (check) check(args);  // every file the service loads, validated as at start
      std::printf("%s: options valid\n", name.c_str());
      return 0;
    }
    apply_cpu_affinity(args, name);
    runtime::install_shutdown_handlers();
    if (args.get("--transport") == "shm") reclaim_shm(name);  // what killed processes left
    const int rc = run(args);
    if (args.get("--transport") == "shm") reclaim_shm(name);  // what this run's peers left
    return rc;
  } catch (const cli::UsageError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

double nominal_step(const cli::Args& args) {
  const double rate = args.get_double("--rate");
  if (!(rate > 0)) args.fail("--rate", "must be > 0");
  return 1.0 / rate;
}

std::string own_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  const std::string p(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  return p.substr(0, p.rfind('/'));
}

std::uint64_t new_epoch() {
  std::random_device rd;
  std::uint64_t e = 0;
  while (e == 0) e = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  return e;
}

void announce_ready(const std::string& name) {
  std::printf("%s: ready\n", name.c_str());
  std::fflush(stdout);
}

}  // namespace motioncue::service
