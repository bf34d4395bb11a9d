// Decimation for display streams: the mean of a fast stream's values over each period of a slower
// one (a boxcar, so nothing faster than the slow stream aliases into it), and when each period
// is due. Plain C++: time is passed in.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace motioncue::math {

// At most `max_hz` samples a second from a faster stream: due() says whether this one goes.
// Each is due one period after the one before (no drift), or at once after a gap of two.
class Decimator {
 public:
  explicit Decimator(double max_hz) : period_(1.0 / max_hz) {}
  bool due(double now_s) {
    if (started_ && now_s >= last_ && now_s - last_ < period_) return false;
    last_ = started_ && now_s >= last_ && now_s - last_ < 2 * period_ ? last_ + period_ : now_s;
    started_ = true;
    return true;
  }

 private:
  double period_, last_ = 0;
  bool started_ = false;
};

// The running mean of N values at a time since the last take().
template <std::size_t N>
class Boxcar {
 public:
  void add(const std::array<double, N>& v) {
    for (std::size_t i = 0; i < N; ++i) sum_[i] += v[i];
    ++count_;
  }
  std::uint32_t count() const { return count_; }
  // The mean since the last take (zeros if nothing was added), and a fresh start.
  std::array<double, N> take() {
    std::array<double, N> out{};
    if (count_ > 0)
      for (std::size_t i = 0; i < N; ++i) out[i] = sum_[i] / count_;
    sum_ = {};
    count_ = 0;
    return out;
  }

 private:
  std::array<double, N> sum_{};
  std::uint32_t count_ = 0;
};

}  // namespace motioncue::math
