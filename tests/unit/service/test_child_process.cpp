#include "motioncue/service/child_process.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

namespace motioncue::service {
namespace {

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "/child_" + name + "_" + std::to_string(::getpid());
}

// The pid a shell wrote to `file`, once it has.
pid_t job_pid(const std::string& file) {
  for (int i = 0; i < 500; ++i) {
    std::ifstream f(file);
    pid_t p = 0;
    if (f >> p && p > 0) return p;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

// Gone: no process, or a zombie its new parent has not reaped yet.
bool gone(pid_t p) {
  for (int i = 0; i < 500; ++i) {
    std::ifstream st("/proc/" + std::to_string(p) + "/stat");
    std::string pid, comm, state;
    if (!(st >> pid >> comm >> state) || state == "Z") return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// A shell's background jobs go with it: when it is stopped (they share its process group), and
// when it ends by itself and leaves them behind (a test's "computer" left a spinning service
// behind in a deleted namespace this way).
TEST(Child, AShellsBackgroundJobsGoWithIt) {
  const std::string f1 = temp("stopped"), f2 = temp("ended");
  {
    Child c({"/bin/sh", "-c", "sleep 1000 & echo $! > " + f1 + "; wait"}, "/dev/null");
    const pid_t job = job_pid(f1);
    ASSERT_GT(job, 0);
    c.stop();
    EXPECT_TRUE(gone(job)) << "the stopped shell's job still runs";
  }
  Child c({"/bin/sh", "-c", "sleep 1000 & echo $! > " + f2}, "/dev/null");
  const pid_t job = job_pid(f2);
  ASSERT_GT(job, 0);
  ASSERT_TRUE(c.wait_exit(std::chrono::seconds(10)));
  EXPECT_TRUE(gone(job)) << "the ended shell's job still runs";
  std::remove(f1.c_str());
  std::remove(f2.c_str());
}

}  // namespace
}  // namespace motioncue::service
