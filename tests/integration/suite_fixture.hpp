// Starting the suite's processes for a test: one DDS domain per test, logs and recordings in a
// fresh directory, readiness by the services' "ready" lines, and every child stopped at the
// end (the Child destructor kills whatever is still running, even when an assertion failed).
#pragma once

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>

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
    const bool loop = service == "flight" || service == "washout" || service == "actuators" ||
                      service == "platform";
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
