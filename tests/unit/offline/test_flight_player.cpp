// The flight model's player: a track flown with its time running on across repeats, a freeze
// that holds the sample while time runs, and a switch that waits for the cues to rest and then
// flies the new scenario from its start, time running on.
#include "motioncue/offline/flight_player.hpp"

#include <gtest/gtest.h>

namespace motioncue::offline {
namespace {

constexpr double kRate = 100;

// n samples at kRate, the specific force's x the sample's index plus `base`.
FlightTrack track(int n, double base = 0) {
  FlightTrack f;
  f.track.dt = 1 / kRate;
  for (int k = 0; k < n; ++k) {
    AircraftSample s;
    s.t = k / kRate;
    s.f.x() = base + k;
    f.track.samples.push_back(s);
    f.info.push_back({});
  }
  return f;
}

TEST(FlightPlayer, FliesItsTrackAndRepeatsItWithTimeRunningOn) {
  FlightPlayer once("a", track(3), kRate, 0.1, false);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(once.flying());
    const auto s = once.step();
    EXPECT_DOUBLE_EQ(s.cues.f.x(), k);
    EXPECT_DOUBLE_EQ(s.t, k / kRate);
    EXPECT_DOUBLE_EQ(s.left_s, (2 - k) / kRate);
  }
  EXPECT_FALSE(once.flying()) << "flown to its end";
  FlightPlayer again("a", track(3), kRate, 0.1, true);
  for (int k = 0; k < 7; ++k) {
    ASSERT_TRUE(again.flying());
    const auto s = again.step();
    EXPECT_DOUBLE_EQ(s.cues.f.x(), k % 3);
    EXPECT_NEAR(s.t, k / kRate, 1e-12) << "time runs on across the repeat";
  }
}

TEST(FlightPlayer, AFreezeHoldsTheSampleWhileTimeRunsOnAndAResumeGoesOn) {
  FlightPlayer p("a", track(100), kRate, 0.05, false);
  for (int k = 0; k < 10; ++k) p.step();
  p.freeze();
  EXPECT_TRUE(p.frozen());
  double t = 0;
  for (int k = 0; k < 20; ++k) t = p.step().t;
  EXPECT_NEAR(t, 29 / kRate, 1e-12) << "time ran on while frozen";
  p.resume();
  const auto s = p.step();
  EXPECT_NEAR(s.t, 30 / kRate, 1e-12);
  EXPECT_EQ(s.left_s, (99 - 10) / kRate) << "the track held its sample while frozen";
}

TEST(FlightPlayer, ASwitchWaitsForRestThenFliesTheNewTrackFromItsStart) {
  FlightPlayer p("a", track(1000), kRate, 0.05, false);
  for (int k = 0; k < 10; ++k) p.step();
  ASSERT_TRUE(p.switch_to("b", track(50, 100)));
  EXPECT_FALSE(p.switch_to("c", track(5))) << "one switch at a time";
  EXPECT_TRUE(p.switching());
  double t = 0;
  int waited = 0;
  while (!p.start_next_at_rest()) {
    ASSERT_LT(++waited, 100) << "the cues never came to rest";
    t = p.step().t;
  }
  EXPECT_GE(waited, 4) << "it faded first (0.05 s at 100 Hz)";
  EXPECT_EQ(p.name(), "b");
  EXPECT_FALSE(p.switching());
  const auto s = p.step();
  EXPECT_DOUBLE_EQ(s.left_s, 49 / kRate) << "from the new track's start";
  EXPECT_LT(s.cues.f.x(), 100) << "faded in from rest, not a step to the new track's cue";
  EXPECT_NEAR(s.t, t + 1 / kRate, 1e-12) << "time runs on";
}

TEST(FlightPlayer, AResumeDuringASwitchWaitsForTheNewScenarioAndAFreezeHoldsIt) {
  FlightPlayer p("a", track(1000), kRate, 0.05, false);
  p.freeze();
  ASSERT_TRUE(p.switch_to("b", track(50, 100)));
  for (int k = 0; k < 20; ++k) p.step();
  ASSERT_TRUE(p.start_next_at_rest());
  EXPECT_TRUE(p.frozen()) << "the instructor's freeze holds the new scenario too";
  p.resume();
  EXPECT_FALSE(p.frozen());
}

}  // namespace
}  // namespace motioncue::offline
