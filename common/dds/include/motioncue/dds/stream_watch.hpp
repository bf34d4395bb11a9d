// The deadline of a loop-rate stream, kept by its reader: how many deadline periods went by
// without a sample while the stream ran.
//
// Not the DDS deadline QoS: in Fast DDS 2.9 that re-arms a timer of the participant's event
// thread on every write and on every receipt, a thread wakeup per sample on both sides, which
// cost about 0.8% of a core per service at 500 Hz on this project's machine (README). Here a
// reader notes the monotonic time of each sample it takes; at most one clock read per sample.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace motioncue::bus {

// Four periods of the 500 Hz pipeline: the streams' deadline.
inline constexpr std::chrono::nanoseconds kStreamDeadline = std::chrono::milliseconds(20);

class StreamWatch {
 public:
  explicit StreamWatch(std::chrono::nanoseconds period = kStreamDeadline)
      : period_ns_(period.count() > 0 ? period.count() : 1) {}

  // A sample arrived (was taken) at now_ns. A gap of k whole periods since the previous sample
  // is k misses, as a DDS deadline timer firing every period without a sample would count them.
  void sample(std::int64_t now_ns) {
    if (last_ns_ != kNever && now_ns > last_ns_)
      misses_.fetch_add(static_cast<unsigned long long>((now_ns - last_ns_) / period_ns_),
                        std::memory_order_relaxed);
    last_ns_ = now_ns;
  }
  // Misses between the first sample and the last: waiting for a stream to start, or silence
  // after it ended, is none (until it resumes).
  // (Readable from any thread; sample() is for the one thread that takes.)
  unsigned long long misses() const { return misses_.load(std::memory_order_relaxed); }
  bool started() const { return last_ns_ != kNever; }

 private:
  static constexpr std::int64_t kNever = INT64_MIN;
  std::int64_t period_ns_;
  std::int64_t last_ns_ = kNever;
  std::atomic<unsigned long long> misses_{0};
};

}  // namespace motioncue::bus
