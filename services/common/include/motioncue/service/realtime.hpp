// Real time for the services: --realtime (SCHED_FIFO, locked memory) and --cpus (affinity),
// the priorities of the threads, and the participant's threads raised after start-up.
#pragma once

#include <string>
#include <vector>

#include "motioncue/cli/args.hpp"

namespace motioncue::service {

// --realtime, SCHED_FIFO priorities (documented in the README). Every Fast DDS thread of a
// real-time service runs at kDdsPriority: with no data sharing, samples arrive on the
// participant's UDP receive threads (and the washout and the actuators step their blocks
// there). Loops of their own run above them; the servo loop, the safety loop, above everything.
inline constexpr int kDdsPriority = 45;
inline constexpr int kFlightPriority = 55;
inline constexpr int kServoPriority = 60;

// --cpus LIST: the CPUs a process may run on, "0", "0-1", "0,2-3" (each below cpu_count). On
// one computer the chain's services on one CPU wake one another without a cross-CPU interrupt,
// which a virtual machine pays dearly for (README "Figures"). Throws a std::runtime_error
// naming what is wrong; the list, sorted, without repeats.
std::vector<int> parse_cpu_list(const std::string& text, int cpu_count);
// Applies --cpus to the whole process (before the participant: its threads inherit it).
void apply_cpu_affinity(const cli::Args& args, const std::string& name);

// Whether this process may use SCHED_FIFO (root, CAP_SYS_NICE, or RLIMIT_RTPRIO above zero).
bool realtime_permitted();

// --realtime around the participant, in two steps. Fast DDS 2.9 has no per-thread scheduling
// settings: its threads take the class of the thread that creates them. Creating the participant
// at SCHED_FIFO would put the whole start-up (configuration, the participant, its endpoints: tens
// of milliseconds of CPU) at kDdsPriority too, where it held up the DDS threads of every other
// real-time service on the computer (same priority under SCHED_FIFO: never preempted) for 17 to
// 25 ms, and a chain running beside a starting service missed commands. So the start-up runs at
// normal priority and the participant's threads are raised once they exist.
class RealtimeStart {
 public:
  // Before the participant, when --realtime is given: locks the memory (every page now and later
  // resident; malloc keeps what it frees, so the loop never faults a page in), gives threads
  // started from now on 2 MB stacks, pre-faults the calling thread's stack, and notes the
  // process's threads. The calling thread's class is left as it is.
  RealtimeStart(const cli::Args& args, std::string name);
  // After the participant and its endpoints: every thread started since the constructor (Fast
  // DDS's) at SCHED_FIFO kDdsPriority. A thread Fast DDS starts later (its log thread, at the
  // first warning) stays at normal priority: none is on the sample path. Says what it did, or why
  // it could not (then everything goes on at normal priority). Returns whether SCHED_FIFO took;
  // false without --realtime.
  bool raise_new_threads();

 private:
  bool on_ = false;
  std::string name_;
  std::vector<int> before_;  // thread ids at construction
};

// The ids of a process's threads (0: the calling process), sorted, from /proc/PID/task; none
// when the process is gone.
std::vector<int> thread_ids(int pid = 0);

// The calling loop thread's own SCHED_FIFO priority (with --realtime), its stack pre-faulted.
void raise_loop_priority(const cli::Args& args, const std::string& name, int priority);

// The calling thread back to normal scheduling: for work started from a real-time thread (which
// inherits its class) that is not real-time, such as loading a file.
void normal_priority();

// --cpus of this computer's CPUs (none without --cpus); a UsageError naming where it was given
// when it is wrong.
std::vector<int> requested_cpus(const cli::Args& args);

}  // namespace motioncue::service
