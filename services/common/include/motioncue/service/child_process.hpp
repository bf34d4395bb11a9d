// A child process for launchers and multi-process tests: its own process group, stdout and stderr
// in a log file, SIGKILL if the test process dies (PR_SET_PDEATHSIG), readiness by waiting for a
// line in its log, and always reaped: the destructor kills what is still running, so a failing test
// leaves nothing behind.
#pragma once

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace motioncue::service {

class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log) : log_(log) {
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      // At normal priority whatever the starting thread's class: a service asks for real time
      // itself (--realtime), and nothing else started from a real-time thread may have it.
      sched_param sp{};
      ::sched_setscheduler(0, SCHED_OTHER, &sp);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Child() { kill9(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  std::string output() const {
    std::ifstream in(log_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // Waits until the log contains `text`; false on timeout or if the process ended first.
  bool wait_for(const std::string& text, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (output().find(text) != std::string::npos) return true;
      if (!running()) return output().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  // Whether it still runs. When it has ended, what is left of its process group (a shell's
  // background jobs) is killed before it is reaped: until then its zombie holds the group's id,
  // so the signal cannot reach anyone else's processes.
  bool running() {
    if (pid_ <= 0 || reaped_) return false;
    siginfo_t info{};
    if (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
        info.si_pid != pid_)
      return true;
    ::kill(-pid_, SIGKILL);
    int status = 0;
    if (::waitpid(pid_, &status, 0) == pid_) record(status);
    return !reaped_;
  }
  // Waits for the process to end by itself; false on timeout.
  bool wait_exit(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }
  // SIGTERM to its whole process group (a shell's background jobs too), then SIGKILL to the
  // group if the process has not ended within `grace`. Returns its exit code (-1 if killed by a
  // signal).
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
    if (running()) ::kill(-pid_, SIGTERM);
    if (!wait_exit(grace)) kill9();
    return exit_code_;
  }
  void kill9() {
    if (!running()) return;
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    int status = 0;
    if (::waitpid(pid_, &status, 0) == pid_) record(status);
  }
  int exit_code() const { return exit_code_; }
  pid_t pid() const { return pid_; }

 private:
  void record(int status) {
    reaped_ = true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int exit_code_ = -1;
};

}  // namespace motioncue::service
