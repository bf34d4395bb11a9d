// Starting the suite's processes for a test: one DDS domain per test, logs and recordings in a
// fresh directory, readiness by the services' "ready" lines, and every child stopped at the
// end (the Child destructor kills whatever is still running, even when an assertion failed).
#pragma once

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "motioncue/dds/participant.hpp"
#include "motioncue/service/child_process.hpp"
#include "motioncue/service/service.hpp"
#include "run_command.hpp"

namespace motioncue::test {

using service::Child;

// One file of every thread of a process (/proc/PID/task/TID/NAME: "status", "stat"), by thread id.
inline std::map<int, std::string> thread_files(pid_t pid, const std::string& name) {
  std::map<int, std::string> out;
  for (const int tid : service::thread_ids(pid)) {
    std::ifstream f("/proc/" + std::to_string(pid) + "/task/" + std::to_string(tid) + "/" + name);
    out[tid] = std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }
  return out;
}

// How late the machine itself runs a thread: one thread pinned to each CPU at SCHED_FIFO 70,
// above every motioncue thread (the servo loop is 60), wakes every 2 ms and keeps its longest
// lateness. Nothing a motioncue process does can hold it up; the hypervisor not running a
// virtual CPU, or the kernel not preempting, can (99 to 103 ms at a time on this CI machine,
// under the hogs test's load; see README "Real time"). Without SCHED_FIFO it measures nothing.
class MachineStallWatch {
 public:
  MachineStallWatch() {
    if (!service::realtime_permitted()) return;
    const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
    for (long cpu = 0; cpu < cpus; ++cpu) threads_.emplace_back([this, cpu] { watch(cpu); });
  }
  ~MachineStallWatch() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
  }
  MachineStallWatch(const MachineStallWatch&) = delete;
  MachineStallWatch& operator=(const MachineStallWatch&) = delete;

  std::chrono::milliseconds longest() const {
    return std::chrono::milliseconds(longest_ns_.load() / 1'000'000);
  }
  // A stall the base's 50 ms watchdog may see, less the 10 ms a run's own timing may add.
  bool stalled() const { return longest() >= std::chrono::milliseconds(40); }

 private:
  void watch(long cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<int>(cpu), &set);
    sched_param sp{};
    sp.sched_priority = 70;
    if (::pthread_setaffinity_np(::pthread_self(), sizeof set, &set) != 0 ||
        ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp) != 0)
      return;
    constexpr std::int64_t kPeriod = 2'000'000;
    std::int64_t due = runtime::monotonic_ns();  // CLOCK_MONOTONIC, as the sleep below
    while (!stop_) {
      due += kPeriod;
      const timespec at{static_cast<time_t>(due / 1'000'000'000), due % 1'000'000'000};
      ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr);
      const std::int64_t now = runtime::monotonic_ns(), late = now - due;
      std::int64_t seen = longest_ns_.load();
      while (late > seen && !longest_ns_.compare_exchange_weak(seen, late)) {
      }
      if (late > kPeriod) due = now;  // late: from now on, not a burst of catching up
    }
  }
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> longest_ns_{0};
  std::vector<std::thread> threads_;
};

// Runs `attempt` (a timed run that returns whether it held) again while a run that did not hold
// coincided with a stall of the machine itself (MachineStallWatch), up to `tries` runs: a stall
// no software could survive is not the software's failure, and the run that counts is one the
// machine let run. Returns the watch's longest stall in the last run, for the report.
template <typename Attempt>
std::chrono::milliseconds run_unless_machine_stalled(Attempt&& attempt, int tries = 3) {
  for (int run = 1;; ++run) {
    MachineStallWatch machine;
    const bool held = attempt(run);
    if (held || !machine.stalled() || run == tries) return machine.longest();
    std::printf("run %d did not hold, and the machine itself stalled %lld ms during it: again\n",
                run, static_cast<long long>(machine.longest().count()));
  }
}

// Polls `done` every 5 ms until it holds (true) or `timeout` passes (false): a readiness wait.
inline bool eventually(const std::function<bool()>& done,
                       std::chrono::milliseconds timeout = std::chrono::seconds(15)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  do {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  } while (std::chrono::steady_clock::now() < end);
  return false;
}

// The options of a test's own participant (loopback UDP, the shipped QoS profiles).
inline bus::ParticipantOptions test_participant(int domain, const std::string& name) {
  bus::ParticipantOptions o;
  o.domain = domain;
  o.qos_file = std::string(MOTIONCUE_CONFIG_DIR) + "/qos/motioncue.xml";
  o.name = name;
  return o;
}

class Suite {
 public:
  Suite(int domain, const std::string& name) : domain_(domain) {
    dir_ = ::testing::TempDir() + "/motioncue_" + name + "_" + std::to_string(::getpid());
    run_command("rm -rf " + dir_);
    ::mkdir(dir_.c_str(), 0755);
  }
  ~Suite() { stop_all(); }

  const std::string& dir() const { return dir_; }
  int domain() const { return domain_; }

  // Every process started from now on uses reliable streams (complete recordings).
  void reliable_streams() { reliable_ = true; }
  // Every process started from now on uses DDS Security with its own role's identity in `dir`.
  void security(const std::string& dir) { security_ = dir; }

  Child& start(const std::string& service, std::vector<std::string> args,
               const std::string& tag = "") {
    std::vector<std::string> argv{bin("motioncue-" + service), "--domain", std::to_string(domain_)};
    if (reliable_) argv.insert(argv.end(), {"--streams", "reliable"});
    if (!security_.empty()) argv.insert(argv.end(), {"--security", security_});
    argv.insert(argv.end(), args.begin(), args.end());
    // The loop services real-time wherever the test may give it (CI runs as root), as the main
    // job and the deployment run them: at normal priority a loaded CI machine starved a stage
    // past the base's 50 ms watchdog now and then, and the base faulted mid-test.
    const bool loop = service == "flight" || service == "flightgear" || service == "washout" ||
                      service == "actuators" || service == "platform";
    if (loop && service::realtime_permitted() &&
        std::find(argv.begin(), argv.end(), "--realtime") == argv.end())
      argv.push_back("--realtime");
    const std::string log = dir_ + "/" + service + tag + "_" + std::to_string(++started_) + ".log";
    procs_.push_back(std::make_unique<Child>(argv, log));
    names_.push_back(service);
    return *procs_.back();
  }
  // The latest process started of `service` (which must have been started).
  Child& child(const std::string& service) {
    for (std::size_t i = names_.size(); i-- > 0;)
      if (names_[i] == service) return *procs_[i];
    throw std::logic_error("no " + service + " started");
  }
  // Any other program (a CPU hog, say), stopped with the rest.
  Child& start_program(std::vector<std::string> argv, const std::string& name) {
    const std::string log = dir_ + "/" + name + "_" + std::to_string(++started_) + ".log";
    procs_.push_back(std::make_unique<Child>(std::move(argv), log));
    names_.push_back(name);
    return *procs_.back();
  }
  // Starts and waits for the service's ready line.
  Child& start_ready(const std::string& service, std::vector<std::string> args) {
    Child& c = start(service, std::move(args));
    EXPECT_TRUE(c.wait_for("motioncue-" + service + ": ready", std::chrono::seconds(20)))
        << service << " did not become ready:\n"
        << c.output();
    return c;
  }
  void stop_all() {
    for (auto it = procs_.rbegin(); it != procs_.rend(); ++it) (*it)->stop();
  }

  // A short aircraft track (CSV) and a scenario file replaying it: every axis busy, 4 s.
  std::string short_scenario(double seconds = 4.0) {
    return track_scenario("test-track", seconds, true, [](double t, std::ostream& f) {
      const double pulse = t >= 0.5 && t < 1.5 ? 1.5 : (t >= 1.5 && t < 2.5 ? -1.5 : 0.0);
      f << pulse << "," << 0.8 * std::sin(2.1 * t) << "," << -9.80665 + 0.6 * std::sin(3.3 * t)
        << "," << 0.1 * std::sin(1.7 * t) << "," << 0.05 * std::sin(2.3 * t) << ","
        << 0.04 * std::sin(0.9 * t) << "," << (t > 3 ? 1 : 0) << "," << (t > 3 && t < 3.5 ? 1 : 0)
        << ",0";
    });
  }

  // A smooth track whose every channel is periodic over `seconds`, so that --repeat joins it
  // without a step (a test that looks for steps sees only the system's own).
  std::string periodic_scenario(double seconds = 4.0) {
    const double w = 2 * M_PI / seconds;
    return track_scenario("periodic", seconds, false, [w](double t, std::ostream& f) {
      f << 1.5 * std::sin(w * t) << "," << 0.8 * std::sin(2 * w * t) << ","
        << -9.80665 + 0.6 * std::sin(w * t) << "," << 0.1 * std::sin(w * t) << ","
        << 0.05 * std::sin(2 * w * t) << "," << 0.04 * std::cos(w * t) << ",0,0,0";
    });
  }

 private:
  // NAME.csv at 500 Hz over [0, seconds] (or [0, seconds) without the end sample), each row's
  // values after t from `row`, and NAME.yaml replaying it.
  std::string track_scenario(const std::string& name, double seconds, bool with_end,
                             const std::function<void(double, std::ostream&)>& row) {
    const std::string csv = dir_ + "/" + name + ".csv", yaml = dir_ + "/" + name + ".yaml";
    std::ofstream f(csv);
    f << "t,fx,fy,fz,p,q,r,on_ground,touchdown,turbulence\n";
    f.precision(17);
    const int n = static_cast<int>(seconds * 500);
    for (int k = 0; k < n + (with_end ? 1 : 0); ++k) {
      const double t = k / 500.0;
      f << t << ",";
      row(t, f);
      f << "\n";
    }
    std::ofstream(yaml) << "name: " << name << "\ntype: csv\nfile: " << name << ".csv\n";
    return yaml;
  }

  int domain_;
  std::string dir_;
  int started_ = 0;
  bool reliable_ = false;
  std::string security_;
  std::vector<std::unique_ptr<Child>> procs_;
  std::vector<std::string> names_;  // the service (or program name) of each
};

}  // namespace motioncue::test
