#include "motioncue/service/realtime.hpp"

#include <dirent.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "motioncue/text/quote.hpp"

namespace motioncue::service {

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

}  // namespace motioncue::service
