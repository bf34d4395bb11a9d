// The display streams' decimation (math::Decimator, math::Boxcar): plain arithmetic on a
// passed-in time.
#include <gtest/gtest.h>

#include <array>

#include "motioncue/math/boxcar.hpp"

namespace {

TEST(Decimator, AtMost30ASecondFromAFasterStreamWithoutDrift) {
  motioncue::math::Decimator d(30);
  int due = 0;
  for (int k = 0; k < 2500; ++k) due += d.due(k * 0.004);  // 250 Hz for 10 s
  EXPECT_GE(due, 299);
  EXPECT_LE(due, 301);
  EXPECT_TRUE(d.due(0.5));  // time gone back (a new run): due at once, and from there
  EXPECT_FALSE(d.due(0.52));
  EXPECT_TRUE(d.due(0.534));
}

TEST(Boxcar, TheMeanSinceTheLastTake) {
  motioncue::math::Boxcar<2> b;
  EXPECT_EQ(b.take(), (std::array<double, 2>{0, 0}));
  b.add({1, -2});
  b.add({3, 4});
  EXPECT_EQ(b.count(), 2u);
  EXPECT_EQ(b.take(), (std::array<double, 2>{2, 1}));
  EXPECT_EQ(b.count(), 0u);
  b.add({5, 5});
  EXPECT_EQ(b.take(), (std::array<double, 2>{5, 5}));
}

}  // namespace
