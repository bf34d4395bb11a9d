// Stale Fast DDS shared-memory files are reclaimed, a live owner's never: on a scratch directory
// laid out as /dev/shm is, with a lock held by another process (flock locks are per open file,
// so a lock this process held would not tell the two apart).
#include "motioncue/service/shm_reclaim.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>

namespace motioncue::service {
namespace {

class ShmReclaim : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/motioncue_shm_" + std::to_string(::getpid());
    ::mkdir(dir_.c_str(), 0755);
  }
  void TearDown() override {
    if (holder_ > 0) ::kill(holder_, SIGKILL), ::waitpid(holder_, nullptr, 0);
    std::system(("rm -rf " + dir_).c_str());
  }
  // A file `age_s` seconds old.
  void make(const std::string& name, int age_s = 10) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << "x";
    const timespec when[2] = {{::time(nullptr) - age_s, 0}, {::time(nullptr) - age_s, 0}};
    ::utimensat(AT_FDCWD, path.c_str(), when, 0);
  }
  bool exists(const std::string& name) {
    struct stat sb {};
    return ::stat((dir_ + "/" + name).c_str(), &sb) == 0;
  }
  // Another process holds a shared lock on `name`, as a live Fast DDS owner does, until killed.
  void hold(const std::string& name) {
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    holder_ = ::fork();
    if (holder_ == 0) {
      const int fd = ::open((dir_ + "/" + name).c_str(), O_RDONLY);
      ::flock(fd, LOCK_SH);
      const char c = 1;
      (void)!::write(ready[1], &c, 1);
      ::pause();
      ::_exit(0);
    }
    char c = 0;
    ASSERT_EQ(::read(ready[0], &c, 1), 1);
    ::close(ready[0]), ::close(ready[1]);
  }
  std::string dir_;
  pid_t holder_ = -1;
};

TEST_F(ShmReclaim, RemovesWhatNoLiveProcessHoldsAndKeepsTheRest) {
  // A killed process's segment and port: lock files nobody holds.
  make("fastrtps_0123456789abcdef"), make("fastrtps_0123456789abcdef_el");
  make("fastrtps_port7411"), make("fastrtps_port7411_el"), make("sem.fastrtps_port7411_mutex");
  // A port whose owner closed it (no lock file left).
  make("fastrtps_port7413"), make("sem.fastrtps_port7413_mutex");
  // A live process's segment and port: locks held.
  make("fastrtps_fedcba9876543210"), make("fastrtps_fedcba9876543210_el");
  make("fastrtps_port7415"), make("fastrtps_port7415_sl");
  // Being created just now: too young to judge, whatever its lock.
  make("fastrtps_00000000ffffffff", 0), make("fastrtps_00000000ffffffff_el", 0);
  // Not Fast DDS's.
  make("someone_elses_segment");
  hold("fastrtps_fedcba9876543210_el");
  const int holder_a = holder_;
  hold("fastrtps_port7415_sl");

  const ShmReclaimed r = reclaim_stale_shm(dir_);
  EXPECT_EQ(r.segments, 1);
  EXPECT_EQ(r.ports, 2);
  EXPECT_EQ(r.in_use, 2) << "the two held; the young one is not judged at all";
  for (const char* gone :
       {"fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el", "fastrtps_port7411",
        "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex", "fastrtps_port7413",
        "sem.fastrtps_port7413_mutex"})
    EXPECT_FALSE(exists(gone)) << gone;
  for (const char* kept :
       {"fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el", "fastrtps_port7415",
        "fastrtps_port7415_sl", "fastrtps_00000000ffffffff", "someone_elses_segment"})
    EXPECT_TRUE(exists(kept)) << kept;

  // Its owner killed, the live segment is stale in turn.
  ::kill(holder_a, SIGKILL), ::waitpid(holder_a, nullptr, 0);
  EXPECT_EQ(reclaim_stale_shm(dir_).segments, 1);
  EXPECT_FALSE(exists("fastrtps_fedcba9876543210"));
  EXPECT_TRUE(exists("fastrtps_port7415")) << "still held";
}

}  // namespace
}  // namespace motioncue::service
