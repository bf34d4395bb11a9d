// Hand-offs from the threads that receive DDS samples to a real-time loop, which takes what
// they put without calling into DDS (a take locks the reader's history, which Fast DDS's own
// threads hold while they deliver). The loop's side never blocks: it only try_locks, and when
// the other side holds the lock it goes on and tries again next tick.
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

namespace motioncue::service {

// A bounded FIFO of the last `capacity` values (capacity 1: the newest only).
template <class T>
class Handoff {
 public:
  explicit Handoff(std::size_t capacity = 1) : buf_(capacity > 0 ? capacity : 1) {}

  // The DDS side (may wait briefly for the lock): adds v; beyond capacity the oldest goes (and
  // is counted: dropped()).
  void put(const T& v) {
    std::lock_guard<std::mutex> lk(m_);
    push(v);
  }
  // A real-time side's put, never blocking: adds v if the lock is free now; false (nothing
  // added) when the other side holds it, so the caller tries again on its next cycle.
  bool try_put(const T& v) {
    std::unique_lock<std::mutex> lk(m_, std::try_to_lock);
    if (!lk.owns_lock()) return false;
    push(v);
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
  // Values put beyond capacity, so never taken (the oldest of a full box goes): what a flood cost.
  unsigned long long dropped() const {
    std::lock_guard<std::mutex> lk(m_);
    return dropped_;
  }

 private:
  void push(const T& v) {
    buf_[(head_ + size_) % buf_.size()] = v;  // assignment reuses what the slot holds
    if (size_ < buf_.size()) {
      ++size_;
    } else {
      head_ = (head_ + 1) % buf_.size();
      ++dropped_;
    }
  }
  mutable std::mutex m_;
  std::vector<T> buf_;
  std::size_t head_ = 0, size_ = 0;
  unsigned long long dropped_ = 0;
};

}  // namespace motioncue::service
