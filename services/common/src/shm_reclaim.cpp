#include "motioncue/service/shm_reclaim.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <regex>
#include <vector>

namespace motioncue::service {

namespace {

// Seconds since the file was last modified; a negative number when it is not a regular file.
double age_s(const std::string& path) {
  struct stat sb {};
  if (::lstat(path.c_str(), &sb) != 0 || !S_ISREG(sb.st_mode)) return -1;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<double>(now.tv_sec - sb.st_mtim.tv_sec);  // made (or written) then
}

// Whether no process holds a lock on `path`: true when an exclusive lock could be taken now
// (and is released at once). A file that cannot be opened is not judged free.
bool lock_free(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) out.emplace_back(e->d_name);
    ::closedir(d);
  }
  return out;
}

}  // namespace

ShmReclaimed reclaim_stale_shm(const std::string& dir, std::chrono::seconds min_age) {
  static const std::regex segment("fastrtps_[0-9a-f]{16}"), port("fastrtps_port[0-9]{1,5}");
  const double min_s = static_cast<double>(min_age.count());
  ShmReclaimed r;
  for (const std::string& name : names_in(dir)) {
    const bool is_segment = std::regex_match(name, segment);
    const bool is_port = !is_segment && std::regex_match(name, port);
    if (!is_segment && !is_port) continue;
    const std::string file = dir + "/" + name;
    const double age = age_s(file);
    if (age < min_s) continue;  // gone meanwhile, or too young to judge
    // Its lock files (Fast DDS's exclusive "_el" and shared "_sl"): stale when nobody holds
    // either. Without any: its owner has closed it, and only mappings of processes that never
    // read it again remain (unlinking leaves those).
    bool in_use = false;
    std::vector<std::string> locks;
    for (const char* suffix : {"_el", "_sl"}) {
      const std::string lock = file + suffix;
      const double lock_age = age_s(lock);
      if (lock_age < 0) continue;
      locks.push_back(lock);
      in_use = in_use || lock_age < min_s || !lock_free(lock);
    }
    if (in_use) {
      ++r.in_use;
      continue;
    }
    ::unlink(file.c_str());
    for (const std::string& lock : locks) ::unlink(lock.c_str());
    if (is_port) ::unlink((dir + "/sem." + name + "_mutex").c_str());
    ++(is_port ? r.ports : r.segments);
  }
  return r;
}

}  // namespace motioncue::service
