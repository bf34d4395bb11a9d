// The one rule for a stream of timed samples (aircraft motion, poses, actuator commands): which
// sample follows the last one taken, which is stale, and when the stream has started again.
// A sample follows when its time is after the last one taken in the same epoch. The stream
// starts again at once when the epoch changes (a restarted writer), at its first sample, and
// after kRestartAfter samples in a row that are not after the last one taken but are in order
// among themselves (a writer whose time went back, or one sample far ahead, say at 1e12 s, that
// would otherwise make every later sample stale for good). Header-only, plain C++.
#pragma once

#include <cstdint>

namespace motioncue {

class StreamOrder {
 public:
  static constexpr int kRestartAfter = 3;
  enum class Verdict { kNext, kStale, kRestart };

  // What a sample at time `t` (finite) of stream `epoch` is; nothing is taken.
  Verdict classify(double t, std::uint64_t epoch) {
    if (!started_ || epoch != epoch_) return Verdict::kRestart;
    if (!(t > last_)) {
      behind_ = behind_ > 0 && t > behind_t_ ? behind_ + 1 : 1;
      behind_t_ = t;
      return behind_ >= kRestartAfter ? Verdict::kRestart : Verdict::kStale;
    }
    behind_ = 0;
    return Verdict::kNext;
  }
  // The sample is taken: the next must be after it.
  void take(double t, std::uint64_t epoch) {
    started_ = true;
    epoch_ = epoch;
    last_ = t;
    behind_ = 0;
  }
  bool started() const { return started_; }
  double last() const { return last_; }

 private:
  bool started_ = false;
  std::uint64_t epoch_ = 0;
  double last_ = 0;
  int behind_ = 0;       // samples in a row not after last_, each after the one before it
  double behind_t_ = 0;  // the last of them
};

}  // namespace motioncue
