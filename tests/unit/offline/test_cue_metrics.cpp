// Cue strength and shape (offline::CueMetrics), on answers known in closed form: the metrics on
// their own, and the classical washout on a small roll-rate sinusoid inside its linear range,
// against its transfer function K_r P4 s / (s + K3) (2c).
#include <gtest/gtest.h>

#include <cmath>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/offline/cue_metrics.hpp"
#include "motioncue/offline/runner.hpp"
#include "run_command.hpp"

namespace motioncue::offline {
namespace {

TEST(CueMetrics, StrengthIsTheRmsRatioAndShapeTheCorrelation) {
  CueMetrics m;
  const double dt = 0.001, w = 2.0, phase = 0.6;
  for (int k = 0; k < 200000; ++k) {  // 200 s: whole periods to within a part in 1e4
    const double t = k * dt;
    const Vec3 rest(0, 0, -kGravity);
    const Vec3 fa = rest + Vec3(std::sin(w * t), 0, 0);
    const Vec3 fs = rest + Vec3(0.4 * std::sin(w * t - phase), 0, 0);
    m.add(fa, Vec3(0.1 * std::sin(w * t), 0, 0), fs, Vec3(-0.1 * std::sin(w * t), 0, 0), dt);
  }
  EXPECT_NEAR(m.strength(0), 0.4, 1e-3);
  EXPECT_NEAR(m.correlation(0), std::cos(phase), 1e-3);
  EXPECT_NEAR(m.aircraft_rms(0), std::sqrt(0.5), 1e-3);
  EXPECT_NEAR(m.correlation(3), -1.0, 1e-9) << "a rate of the wrong sign";
  EXPECT_EQ(m.strength(1), 0) << "a still axis";
  EXPECT_EQ(m.correlation(1), 0);
  EXPECT_EQ(m.tilt_felt_s(), 0) << "the aircraft rolls as much as the simulator";
}

TEST(CueMetrics, TheClassicalWashoutOnASmallRollSinusoidMatchesItsTransferFunction) {
  const auto set = config::load_param_set(test::washout_config("CW"));
  const washout::ChannelParams& y = set.params[washout::Pair::kSwayRoll];
  for (double w : {0.5, 1.0, 2.0}) {
    Track track;
    track.dt = 0.002;
    const double amplitude = 0.02;      // rad/s: far inside LIM_w
    for (int k = 0; k < 150000; ++k) {  // 300 s: the start's transient is a part in 1e3
      AircraftSample s;
      s.t = k * track.dt;
      s.w[0] = amplitude * std::sin(w * s.t);
      track.samples.push_back(s);
    }
    const RunSummary sum =
        run_offline(track, set.params, test::temp_path("cw_roll") + ".csv", nullptr);
    const double gain = y.K_r * y.P0[3] * w / std::hypot(w, y.K3);  // |K_r P4 jw / (jw + K3)|
    const double shape = w / std::hypot(w, y.K3);                   // cos of its phase
    EXPECT_NEAR(sum.cues.strength(3), gain, 0.01 * gain) << w << " rad/s";
    EXPECT_NEAR(sum.cues.correlation(3), shape, 0.01 * shape) << w << " rad/s";
  }
}

}  // namespace
}  // namespace motioncue::offline
