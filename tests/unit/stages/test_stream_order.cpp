// The one stream rule: next, stale, and the restarts (first sample, new epoch, three in a row
// gone back but in order), as the step guard and the motion base both keep it.
#include "motioncue/math/stream_order.hpp"

#include <gtest/gtest.h>

namespace motioncue {
namespace {

using V = StreamOrder::Verdict;

TEST(StreamOrder, NextStaleAndEveryRestart) {
  StreamOrder o;
  EXPECT_EQ(o.classify(5.0, 1), V::kRestart) << "the first sample";
  o.take(5.0, 1);
  EXPECT_EQ(o.classify(5.1, 1), V::kNext);
  o.take(5.1, 1);
  EXPECT_EQ(o.classify(5.1, 1), V::kStale) << "a repeat";
  EXPECT_EQ(o.classify(5.2, 2), V::kRestart) << "a new epoch, at once";
  o.take(5.2, 2);
  // Time gone back: two in a row stale, the third (in order among themselves) a restart.
  EXPECT_EQ(o.classify(1.0, 2), V::kStale);
  EXPECT_EQ(o.classify(1.1, 2), V::kStale);
  EXPECT_EQ(o.classify(1.2, 2), V::kRestart);
  o.take(1.2, 2);
  EXPECT_EQ(o.classify(1.3, 2), V::kNext);
  // Not in order among themselves: never a restart.
  o.take(1.3, 2);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(o.classify(1.0 - 0.01 * k, 2), V::kStale) << k;
  EXPECT_EQ(o.classify(1.4, 2), V::kNext) << "a following sample ends the run";
}

}  // namespace
}  // namespace motioncue
