// Topics to CSV, one file per topic, for analysis and tests. Used by motioncue-record and by
// the suite launcher. Samples are taken in the caller's loop (poll()), never in callbacks.
#pragma once

#include <memory>
#include <string>

#include "motioncue/dds/participant.hpp"

namespace motioncue::service {

struct RecorderCounts {
  unsigned long long motion = 0, pose = 0, command = 0, state = 0, phase = 0, param_status = 0;
  unsigned long long total() const { return motion + pose + command + state + phase + param_status; }
};

class Recorder {
 public:
  // Creates out_dir/{aircraft_motion,platform_pose,actuator_command,platform_state,
  // flight_phase,param_status}.csv.
  Recorder(bus::Participant& part, const std::string& out_dir);
  ~Recorder();
  // Takes everything available and writes it; returns how many samples were written.
  std::size_t poll();
  // Blocks up to `timeout` for any stream sample.
  bool wait(std::chrono::nanoseconds timeout);
  void close();  // flushes; throws on a write error
  const RecorderCounts& counts() const { return counts_; }
  int matched_writers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RecorderCounts counts_;
};

}  // namespace motioncue::service
