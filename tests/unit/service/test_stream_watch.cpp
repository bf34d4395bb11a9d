#include <gtest/gtest.h>

#include "motioncue/dds/stream_watch.hpp"

namespace motioncue::bus {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(StreamWatch, CountsWholePeriodsWithoutASampleWhileTheStreamRuns) {
  StreamWatch w(std::chrono::milliseconds(20));
  EXPECT_FALSE(w.started());
  w.sample(5000 * kMs);  // a long wait for the stream to start is no miss
  EXPECT_TRUE(w.started());
  EXPECT_EQ(w.misses(), 0u);
  for (int i = 1; i <= 100; ++i) w.sample((5000 + 2 * i) * kMs);  // 500 Hz
  EXPECT_EQ(w.misses(), 0u);
  w.sample(5200 * kMs + 19 * kMs);  // a 19 ms gap: inside the deadline
  EXPECT_EQ(w.misses(), 0u);
  w.sample(5219 * kMs + 20 * kMs);  // exactly one period: one miss, as a DDS timer would fire
  EXPECT_EQ(w.misses(), 1u);
  w.sample(5239 * kMs + 65 * kMs);  // 65 ms: three periods went by
  EXPECT_EQ(w.misses(), 4u);
  w.sample(5239 * kMs + 65 * kMs);  // the same instant, or the clock read earlier: nothing
  w.sample(5200 * kMs);
  EXPECT_EQ(w.misses(), 4u);
}

TEST(StreamWatch, DefaultsToTheStreamsDeadline) {
  StreamWatch w;
  w.sample(0);
  w.sample(std::chrono::nanoseconds(kStreamDeadline).count() - 1);
  EXPECT_EQ(w.misses(), 0u);
  w.sample(3 * std::chrono::nanoseconds(kStreamDeadline).count());
  EXPECT_EQ(w.misses(), 2u);
}

}  // namespace
}  // namespace motioncue::bus
