// Topics to CSV, one file per topic, for analysis and tests. Used by motioncue-record and by
// the suite launcher. Samples are taken in the caller's loop (poll()), never in callbacks.
#pragma once

#include <memory>
#include <string>

#include "motioncue/dds/participant.hpp"

namespace motioncue::service {

struct RecorderCounts {
  unsigned long long motion = 0, pose = 0, command = 0, state = 0, phase = 0, param_status = 0;
  unsigned long long total() const {
    return motion + pose + command + state + phase + param_status;
  }
};

// What the recorded samples showed, for a launcher's progress line and summary.
struct RecorderStats {
  double t = 0;                             // s: latest aircraft sample time
  double altitude = 0, airspeed = 0;        // m, m/s
  double pose[6] = {0, 0, 0, 0, 0, 0};      // latest platform pose (the washout's command): m, rad
  double achieved[6] = {0, 0, 0, 0, 0, 0};  // latest pose of the base itself (measured): m, rad
  double scenario_left = -1;                // s: of the flight's scenario (-1 not yet known)
  bool frozen = false;
  double max_abs[6] = {0, 0, 0, 0, 0, 0};
  unsigned long long limited_commands = 0, hard_clips = 0, faults = 0;
  unsigned long long setpoint_clips = 0;     // the platform's last clamp to the stroke
  unsigned long long commands_received = 0;  // by the platform
  int mode = 0;
  long long max_latency_ns = 0;
  // The services' own counts, as their latest samples carry them:
  unsigned long long rejected_samples = 0, filter_resets = 0;  // the washout's
  unsigned long long washout_deadline_misses = 0, actuator_deadline_misses = 0;
  unsigned long long overruns = 0, brake_overrides = 0;  // the platform's
};

class Recorder {
 public:
  // Creates out_dir/{aircraft_motion,platform_pose,actuator_command,platform_state,
  // flight_phase,param_status}.csv.
  Recorder(bus::Participant& part, const std::string& out_dir);
  ~Recorder();
  // Takes everything available and writes it; returns how many samples of the chain's streams
  // (aircraft motion, pose, actuator command) were written: the platform's state flows on its
  // own and does not count as activity.
  std::size_t poll();
  // Whether each of the chain's streams (pose, actuator command, platform state) has a writer
  // matched: started after this, the flight's samples are recorded through every stage.
  bool chain_matched() const;
  // Blocks up to `timeout` for any stream sample.
  bool wait(std::chrono::nanoseconds timeout);
  void close();  // flushes; throws on a write error
  const RecorderCounts& counts() const { return counts_; }
  const RecorderStats& stats() const { return stats_; }
  int matched_writers() const;

 private:
  // Each topic's waiting samples to its CSV and the stats (the streams: the number taken).
  std::size_t take_motion();
  std::size_t take_poses();
  std::size_t take_commands();
  void take_states();
  void take_phases();
  void take_status();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RecorderCounts counts_;
  RecorderStats stats_;
};

}  // namespace motioncue::service
