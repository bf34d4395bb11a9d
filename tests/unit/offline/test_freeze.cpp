#include <gtest/gtest.h>

#include <cmath>

#include "motioncue/offline/freeze.hpp"

namespace motioncue::offline {
namespace {

constexpr double kDt = 0.002;  // 500 Hz
constexpr double kFade = 1.0;

AircraftSample turning(double t) {  // a moving track: specific force and rates change
  AircraftSample s;
  s.t = t;
  s.f = Vec3(0.5 + 0.3 * std::sin(t), 2.0 * std::cos(0.7 * t), -11.0 + std::sin(2 * t));
  s.w = Vec3(0.1 * std::sin(t), -0.05, 0.2 * std::cos(t));
  s.on_ground = t > 3;
  return s;
}

double change(const AircraftSample& a, const AircraftSample& b) {
  return std::max((a.f - b.f).cwiseAbs().maxCoeff(), (a.w - b.w).cwiseAbs().maxCoeff());
}

TEST(FlightFreeze, RunningPassesTheTrackThroughUnchanged) {
  FlightFreeze fz(kFade);
  for (int k = 0; k < 1000; ++k) {
    const AircraftSample s = turning(k * kDt);
    const AircraftSample out = fz.step(s, kDt);
    ASSERT_TRUE(fz.track_runs());
    ASSERT_EQ(out.f, s.f);
    ASSERT_EQ(out.w, s.w);
    ASSERT_EQ(out.t, s.t);
  }
}

TEST(FlightFreeze, FreezingBlendsTheHeldSampleToLevelRestWithoutAStep) {
  FlightFreeze fz(kFade);
  const AircraftSample held = turning(1.234);
  AircraftSample prev = fz.step(held, kDt);
  fz.freeze();
  EXPECT_FALSE(fz.track_runs());  // the track holds from now on
  // The largest slope of a smoothstep is 1.5 / fade; the first steps start from zero slope.
  const double range = std::max((held.f - Vec3(0, 0, -kGravity)).cwiseAbs().maxCoeff(),
                                held.w.cwiseAbs().maxCoeff());
  const double max_step = 1.5 * range * kDt / kFade * (1 + 1e-9);
  for (int k = 1; k <= 600; ++k) {
    const AircraftSample out = fz.step(held, kDt);
    ASSERT_LE(change(out, prev), max_step) << "step " << k;
    if (k == 1) {
      EXPECT_LT(change(out, prev), 0.01 * max_step);  // a gentle start
    }
    EXPECT_EQ(out.on_ground, held.on_ground);
    prev = out;
  }
  EXPECT_EQ(fz.weight(), 1.0);
  EXPECT_EQ(prev.f, Vec3(0, 0, -kGravity));  // at rest and level
  EXPECT_EQ(prev.w, Vec3::Zero());
}

TEST(FlightFreeze, ResumingBlendsIntoTheRunningTrackAndThenIsTheTrack) {
  FlightFreeze fz(kFade);
  fz.freeze();
  AircraftSample prev;
  for (int k = 0; k < 600; ++k) prev = fz.step(turning(2.0), kDt);
  fz.resume();
  EXPECT_TRUE(fz.track_runs());
  double worst = 0;
  for (int k = 0; k < 800; ++k) {
    const AircraftSample s = turning(2.0 + k * kDt);  // the track goes on from where it held
    const AircraftSample out = fz.step(s, kDt);
    worst = std::max(worst, change(out, prev));
    prev = out;
    if (k >= 500) {  // after the fade: the track itself
      ASSERT_EQ(out.f, s.f);
      ASSERT_EQ(out.w, s.w);
    }
  }
  EXPECT_LT(worst, 0.05);  // m/s^2 or rad/s per 2 ms: no step
}

TEST(FlightFreeze, AReversalHalfwayTurnsBackFromWhereItIs) {
  FlightFreeze fz(kFade);
  const AircraftSample held = turning(0.5);
  fz.freeze();
  AircraftSample prev = fz.step(held, kDt);
  for (int k = 0; k < 200; ++k) prev = fz.step(held, kDt);
  const double w_mid = fz.weight();
  EXPECT_GT(w_mid, 0.1);
  EXPECT_LT(w_mid, 0.9);
  fz.resume();
  const AircraftSample out = fz.step(held, kDt);
  EXPECT_LT(change(out, prev), 0.05);
  EXPECT_LT(fz.weight(), w_mid);
}

TEST(FlightFreeze, RefusesANonPositiveFade) {
  EXPECT_THROW(FlightFreeze(0), std::invalid_argument);
  EXPECT_THROW(FlightFreeze(-1), std::invalid_argument);
  EXPECT_THROW(FlightFreeze(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace motioncue::offline
