// Fingerprints of long runs, bit for bit: a restructuring for speed must leave every result
// unchanged, and a 64-bit FNV-1a hash of every value of every pass shows that it did.
//
// A zero counts as +0 (the sign of a zero gradient is not a result), and every NaN as one
// value. The hashes depend on the machine's libm (sin, cos, tanh), so they are the figures of
// Debian 12's glibc on x86-64, the machine the project builds and tests on.
#pragma once

#include <cstdint>
#include <cstring>

namespace motioncue::test {

// Deterministic pseudo-random numbers (xorshift64*), the same on every standard library.
class Xorshift {
 public:
  explicit Xorshift(std::uint64_t seed) : s_(seed ? seed : 1) {}
  std::uint64_t next() {
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return s_ * 0x2545F4914F6CDD1DULL;
  }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t s_;
};

class Fingerprint {
 public:
  void add(double v) {
    if (v == 0) v = 0;  // -0 as +0
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    if (v != v) bits = 0x7ff8000000000000ULL;
    for (int i = 0; i < 8; ++i) {
      h_ ^= (bits >> (8 * i)) & 0xffu;
      h_ *= 0x100000001b3ULL;
    }
  }
  template <typename Range>
  void add_all(const Range& r) {
    for (const double v : r) add(v);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace motioncue::test
