// Fast DDS's shared-memory transport leaves its files in /dev/shm when a process dies without
// closing them (SIGKILL, a crash): each segment "fastrtps_<16 hex>" and each port
// "fastrtps_portN" with an "_el" (or "_sl") lock file beside it, and a port's
// "sem.fastrtps_portN_mutex". A live owner holds an exclusive flock(2) on its lock file for as long
// as it runs; so a lock file that can be locked has no live owner, and its files are stale.
// (fastdds shm clean, in fastdds-tools, decides the same way.) Never a live process's: a file
// younger than `min_age` is left alone, whatever its lock (an owner between creating its lock file
// and locking it), and so is every file whose lock is held.
#pragma once

#include <chrono>
#include <string>

namespace motioncue::service {

struct ShmReclaimed {
  int segments = 0, ports = 0;  // stale ones removed
  int in_use = 0;               // segments and ports with a live owner, left alone
};

ShmReclaimed reclaim_stale_shm(const std::string& dir = "/dev/shm",
                               std::chrono::seconds min_age = std::chrono::seconds(1));

}  // namespace motioncue::service
