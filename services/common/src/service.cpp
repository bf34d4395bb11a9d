#include "motioncue/service/service.hpp"

#include <dirent.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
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

// --cpus of this computer's CPUs; a UsageError naming where it was given when it is wrong.
std::vector<int> requested_cpus(const cli::Args& args) {
  if (!args.has("--cpus")) return {};
  const long count = std::min<long>(::sysconf(_SC_NPROCESSORS_CONF), CPU_SETSIZE);
  try {
    return parse_cpu_list(args.get("--cpus"), static_cast<int>(count));
  } catch (const std::runtime_error& e) {
    args.fail("--cpus", e.what());
  }
}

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

std::vector<int> parse_cpu_list(const std::string& text, int cpu_count) {
  std::vector<int> cpus;
  const auto number = [&](const std::string& item, const std::string& digits) {
    if (digits.empty() || digits.size() > 4 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error(text::quoted(item) + " is not a CPU number or range N-M");
    const int n = std::stoi(digits);
    if (n >= cpu_count)
      throw std::runtime_error("CPU " + digits + " does not exist (this computer has " +
                               std::to_string(cpu_count) + ": 0-" + std::to_string(cpu_count - 1) +
                               ")");
    return n;
  };
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t dash = item.find('-');
    const int lo = number(item, item.substr(0, dash));
    const int hi = dash == std::string::npos ? lo : number(item, item.substr(dash + 1));
    if (hi < lo) throw std::runtime_error(text::quoted(item) + " is an empty range");
    for (int c = lo; c <= hi; ++c) cpus.push_back(c);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::sort(cpus.begin(), cpus.end());
  cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
  return cpus;
}

void apply_cpu_affinity(const cli::Args& args, const std::string& name) {
  if (!args.has("--cpus")) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : requested_cpus(args)) CPU_SET(c, &set);
  if (::sched_setaffinity(0, sizeof set, &set) != 0)
    throw std::runtime_error("--cpus " + args.get("--cpus") + ": " + std::strerror(errno));
  std::printf("%s: on CPUs %s\n", name.c_str(), args.get("--cpus").c_str());
  std::fflush(stdout);
}

bool realtime_permitted() {
  if (::geteuid() == 0) return true;
  rlimit rl{};
  return ::getrlimit(RLIMIT_RTPRIO, &rl) == 0 && rl.rlim_cur > 0;
}

namespace {

// Touches a good deal of stack so that its pages are resident before the loop needs them.
void prefault_stack() {
  constexpr std::size_t kBytes = 256 * 1024;
  unsigned char buf[kBytes];
  volatile unsigned char* p = buf;  // volatile stores: not optimised away
  for (std::size_t i = 0; i < kBytes; i += 4096) p[i] = 0;
}

bool set_fifo(const std::string& name, int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0)
    std::fprintf(stderr,
                 "%s: --realtime: cannot use SCHED_FIFO %d (%s; needs root, CAP_SYS_NICE or "
                 "RLIMIT_RTPRIO): running at normal priority\n",
                 name.c_str(), priority, std::strerror(rc));
  return rc == 0;
}

}  // namespace

std::vector<int> thread_ids(int pid) {
  std::vector<int> ids;
  const std::string dir = pid == 0 ? "/proc/self/task" : "/proc/" + std::to_string(pid) + "/task";
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') ids.push_back(std::atoi(e->d_name));
    ::closedir(d);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

RealtimeStart::RealtimeStart(const cli::Args& args, std::string name)
    : on_(args.has("--realtime")), name_(std::move(name)) {
  if (!on_) return;
  const bool locked = ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!locked)
    std::fprintf(stderr, "%s: --realtime: cannot lock memory (%s): pages may fault in later\n",
                 name_.c_str(), std::strerror(errno));
  ::mallopt(M_TRIM_THRESHOLD, -1);  // freed memory stays with the process, locked
  ::mallopt(M_MMAP_MAX, 0);         // no allocation gets pages of its own to give back
  // Threads created from now on (Fast DDS's) get 2 MB stacks, not the 8 MB default: locked,
  // every stack is resident whole (8 MB stacks made each service 73 MB resident).
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) == 0) {
    pthread_attr_setstacksize(&attr, 2 * 1024 * 1024);
    pthread_setattr_default_np(&attr);
    pthread_attr_destroy(&attr);
  }
  prefault_stack();
  std::printf("%s: realtime: memory %s\n", name_.c_str(), locked ? "locked" : "not locked");
  std::fflush(stdout);
  before_ = thread_ids();
}

bool RealtimeStart::raise_new_threads() {
  if (!on_) return false;
  sched_param sp{};
  sp.sched_priority = kDdsPriority;
  int raised = 0, refused = 0, why = 0;
  for (int tid : thread_ids()) {
    if (std::binary_search(before_.begin(), before_.end(), tid)) continue;
    if (::sched_setscheduler(tid, SCHED_FIFO, &sp) == 0) {
      ++raised;
    } else if (errno != ESRCH) {  // a thread that has ended meanwhile is no matter
      ++refused;
      why = errno;
    }
  }
  if (refused > 0)
    std::fprintf(stderr,
                 "%s: --realtime: cannot use SCHED_FIFO %d for %d DDS threads (%s; needs root, "
                 "CAP_SYS_NICE or RLIMIT_RTPRIO): they run at normal priority\n",
                 name_.c_str(), kDdsPriority, refused, std::strerror(why));
  std::printf("%s: realtime: %d DDS threads at SCHED_FIFO %d\n", name_.c_str(), raised,
              kDdsPriority);
  std::fflush(stdout);
  return refused == 0 && raised > 0;
}

void normal_priority() {
  sched_param sp{};
  sp.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
}

void raise_loop_priority(const cli::Args& args, const std::string& name, int priority) {
  if (!args.has("--realtime")) return;
  prefault_stack();
  if (set_fifo(name, priority)) {
    std::printf("%s: realtime: loop thread at SCHED_FIFO %d\n", name.c_str(), priority);
    std::fflush(stdout);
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
