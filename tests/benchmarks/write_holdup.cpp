// A latency tool: how long a real-time writer's write() is held up by a thread at normal
// priority that asks the bus for match counts (as every service's match watch does), with two CPU
// hogs on the same CPU to preempt it. Fast DDS's own matched-status calls take the writer's and
// the reader's mutexes, which a write takes too; the bus counts matches from match events
// instead. Needs SCHED_FIFO (root, CAP_SYS_NICE or RLIMIT_RTPRIO).
//
//   build/tests/benchmarks/motioncue-write-holdup [SECONDS]
//
// Prints the longest write and how many took over 1 ms, with the asking thread running flat out
// and, for comparison, idle.
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "AircraftMotionPubSubTypes.h"
#include "motioncue/dds/participant.hpp"

namespace {

using namespace motioncue;
using MotionWriter = bus::Writer<msg::AircraftMotion, msg::AircraftMotionPubSubType>;
using MotionReader = bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType>;
constexpr int kWriterPriority = 50;

struct Result {
  long writes = 0, over_1ms = 0;
  std::int64_t longest_ns = 0;
  unsigned long long asked = 0;
};

// 500 Hz writes at SCHED_FIFO kWriterPriority for `seconds`, while another thread asks for match
// counts (when `ask`) or sleeps.
Result run(MotionWriter& w, const MotionReader& r, bool ask, double seconds) {
  std::atomic<bool> stop{false};
  std::atomic<unsigned long long> asked{0};
  std::atomic<int> seen{0};  // what the asker saw, stored: the calls are not optimised away
  std::thread asker([&] {
    while (!stop.load(std::memory_order_relaxed)) {
      if (!ask) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      seen.store(w.matched() + r.matched(), std::memory_order_relaxed);
      asked.fetch_add(1, std::memory_order_relaxed);
    }
  });
  Result res;
  std::thread writer([&] {
    sched_param sp{};
    sp.sched_priority = kWriterPriority;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);  // permitted: main() checked
    msg::AircraftMotion sample;
    std::int64_t next = runtime::monotonic_ns();
    const std::int64_t end = next + static_cast<std::int64_t>(seconds * 1e9);
    while (next < end) {
      next += 2'000'000;
      runtime::sleep_until_ns(next);
      const std::int64_t t0 = runtime::monotonic_ns();
      w.write(sample);
      const std::int64_t d = runtime::monotonic_ns() - t0;
      res.longest_ns = std::max(res.longest_ns, d);
      ++res.writes;
      if (d > 1'000'000) ++res.over_1ms;
    }
  });
  writer.join();
  stop = true;
  asker.join();
  res.asked = asked.load();
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  char* end = nullptr;
  const double seconds = argc > 1 ? std::strtod(argv[1], &end) : 10.0;
  if (argc > 2 || (argc > 1 && *end != '\0') || !(seconds > 0 && seconds <= 600)) {
    std::fprintf(stderr, "usage: motioncue-write-holdup [SECONDS in (0, 600], default 10]\n");
    return 2;
  }
  // SCHED_FIFO must be permitted before any hog is started: try it on this thread, and back.
  sched_param sp{};
  sp.sched_priority = kWriterPriority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    std::fprintf(stderr,
                 "motioncue-write-holdup: SCHED_FIFO refused (needs root, CAP_SYS_NICE or "
                 "RLIMIT_RTPRIO)\n");
    return 1;
  }
  sp.sched_priority = 0;
  sched_setscheduler(0, SCHED_OTHER, &sp);
  cpu_set_t one;  // everything on CPU 0, the hogs too: the asker is preempted while it asks
  CPU_ZERO(&one);
  CPU_SET(0, &one);
  sched_setaffinity(0, sizeof one, &one);
  std::vector<pid_t> hogs;
  for (int i = 0; i < 2; ++i) {
    const pid_t p = fork();
    if (p == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // gone with the tool, however it ends
      for (;;) {
      }
    }
    hogs.push_back(p);
  }
  bus::ParticipantOptions o;
  o.domain = 97;
  o.qos_file = std::string(MOTIONCUE_CONFIG_DIR) + "/qos/motioncue.xml";
  o.name = "motioncue-write-holdup";
  {
    bus::Participant part(o);
    MotionWriter w(part, bus::topic::kAircraftMotion, part.stream_profile());
    MotionReader r(part, bus::topic::kAircraftMotion, part.stream_profile(),
                   MotionReader::OnSample([](const msg::AircraftMotion&) {}));
    for (const bool ask : {true, false}) {
      const Result res = run(w, r, ask, seconds);
      std::printf(
          "asking %s: %ld writes, longest %.3f ms, %ld over 1 ms (%llu match-count calls)\n",
          ask ? "flat out" : "never  ", res.writes, static_cast<double>(res.longest_ns) / 1e6,
          res.over_1ms, res.asked);
    }
    r.stop();
  }
  for (const pid_t p : hogs) {
    kill(p, SIGKILL);
    waitpid(p, nullptr, 0);
  }
  return 0;
}
