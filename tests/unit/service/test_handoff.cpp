#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "motioncue/service/handoff.hpp"

namespace motioncue::service {
namespace {

TEST(Handoff, KeepsTheLastValuesInOrderAndTheNewestAlone) {
  Handoff<int> h(3);
  std::vector<int> got;
  EXPECT_FALSE(h.try_take_all(got));
  for (int v = 1; v <= 5; ++v) h.put(v);  // 1 and 2 fall out
  EXPECT_EQ(h.dropped(), 2u) << "what fell out is counted";
  ASSERT_TRUE(h.try_take_all(got));
  EXPECT_EQ(got, (std::vector<int>{3, 4, 5}));
  EXPECT_FALSE(h.try_take_all(got));
  EXPECT_TRUE(got.empty());
  h.put(6);
  EXPECT_EQ(h.dropped(), 2u) << "room again: nothing falls out";

  Handoff<int> latest;  // capacity 1
  latest.put(7);
  latest.put(8);
  int v = 0;
  ASSERT_TRUE(latest.try_take_newest(v));
  EXPECT_EQ(v, 8);
  EXPECT_FALSE(latest.try_take_newest(v));
}

// A value whose assignment (made under the hand-off's lock) can be held up: -1 waits until
// released, as a DDS thread holding the lock for a while would.
struct Held {
  static std::atomic<bool> inside, release;
  int v = 0;
  Held() = default;
  Held(int x) : v(x) {}  // NOLINT: implicit, for brevity
  Held(const Held&) = default;
  Held& operator=(const Held& o) {
    if (o.v == -1) {
      inside = true;
      while (!release) std::this_thread::yield();
    }
    v = o.v;
    return *this;
  }
};
std::atomic<bool> Held::inside{false}, Held::release{false};

TEST(Handoff, TheLoopSideNeverWaitsForTheOtherSide) {
  Handoff<Held> h(4);
  std::thread dds([&] { h.put(Held(-1)); });  // holds the lock until released
  while (!Held::inside) std::this_thread::yield();
  std::vector<Held> got;
  Held newest;
  EXPECT_FALSE(h.try_take_all(got));  // each returns at once, having taken nothing
  EXPECT_FALSE(h.try_take_newest(newest));
  Held::release = true;
  dds.join();
  h.put(Held(6));
  ASSERT_TRUE(h.try_take_all(got));  // the lock is free again: everything, in order
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].v, -1);
  EXPECT_EQ(got[1].v, 6);
}

// The other direction: a real-time thread hands values out (the washout's effective set) and
// must not wait either while the other side holds the lock.
TEST(Handoff, TryPutNeverWaitsAndAddsWhenTheLockIsFree) {
  Held::inside = false;
  Held::release = false;
  Handoff<Held> h(4);
  std::thread holder([&] { h.put(Held(-1)); });  // holds the lock until released
  while (!Held::inside) std::this_thread::yield();
  EXPECT_FALSE(h.try_put(Held(4)));  // returns at once, having added nothing
  Held::release = true;
  holder.join();
  EXPECT_TRUE(h.try_put(Held(5)));  // the lock is free again
  std::vector<Held> got;
  ASSERT_TRUE(h.try_take_all(got));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].v, -1);
  EXPECT_EQ(got[1].v, 5);
}

}  // namespace
}  // namespace motioncue::service
