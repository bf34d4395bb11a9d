// Hand-offs between a real-time loop and the threads that talk to DDS, so that the loop never
// calls into DDS. (A Fast DDS write can block: with data sharing, up to a second on the
// interprocess lock of a reader that was killed holding it.) The loop's side never blocks: it
// only try_locks, and when the other side holds the lock it goes on and tries again next tick.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

namespace motioncue::service {

// A bounded FIFO of the last `capacity` values (capacity 1: the newest only).
template <class T>
class Handoff {
 public:
  explicit Handoff(std::size_t capacity = 1) : buf_(capacity > 0 ? capacity : 1) {}

  // The DDS side (may wait briefly for the lock): adds v; beyond capacity the oldest goes.
  void put(const T& v) {
    {
      std::lock_guard<std::mutex> lk(m_);
      push(v);
    }
    cv_.notify_one();
  }
  // The DDS side: waits up to `timeout` for a value and takes the oldest.
  bool wait_take(T& out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(m_);
    if (!cv_.wait_for(lk, timeout, [this] { return size_ > 0; })) return false;
    out = buf_[head_];
    head_ = (head_ + 1) % buf_.size();
    --size_;
    return true;
  }

  // The loop's side, never blocking: adds v; false (v dropped) when the lock is busy now.
  bool try_put(const T& v) {
    std::unique_lock<std::mutex> lk(m_, std::try_to_lock);
    if (!lk.owns_lock()) return false;
    push(v);
    lk.unlock();
    cv_.notify_one();
    return true;
  }
  // The loop's side, never blocking: moves everything there into `out` (oldest first), if the
  // lock is free now. False when nothing was taken.
  bool try_take_all(std::vector<T>& out) {
    out.clear();
    std::unique_lock<std::mutex> lk(m_, std::try_to_lock);
    if (!lk.owns_lock() || size_ == 0) return false;
    for (std::size_t i = 0; i < size_; ++i) out.push_back(buf_[(head_ + i) % buf_.size()]);
    size_ = 0;
    return true;
  }
  // The loop's side, never blocking: the newest value, dropping the rest, if the lock is free.
  bool try_take_newest(T& out) {
    std::unique_lock<std::mutex> lk(m_, std::try_to_lock);
    if (!lk.owns_lock() || size_ == 0) return false;
    out = buf_[(head_ + size_ - 1) % buf_.size()];
    size_ = 0;
    return true;
  }

 private:
  void push(const T& v) {
    buf_[(head_ + size_) % buf_.size()] = v;
    if (size_ < buf_.size())
      ++size_;
    else
      head_ = (head_ + 1) % buf_.size();
  }
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<T> buf_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace motioncue::service
