// The tilt angular-acceleration limit (tilt_accel_limit_dps2, not the paper's; 0 keeps the
// paper's tilt-rate limit alone). On a sustained surge step the tilt rides the 3 deg/s rate
// limit; when the limit lets go the paper's tilt rate steps to the low-pass's in one pass, and
// through the 1 m head offset (omega_dot x r_p) the pilot feels a spike of tens of m/s^2. With
// the acceleration limit the tilt rate ramps: the spike is gone, the limits hold every pass, and
// the tilt settles where the paper's does.
// (AW4G, a 2 m/s^2 surge step: the largest pass-to-pass change of the pilot's surge force is
// 17.6 m/s^2 with the paper's limit alone, 0.46 m/s^2 with a 20 deg/s^2 acceleration limit.)
#include <gtest/gtest.h>

#include <cmath>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/param_schema.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

constexpr double kDt = 0.002;

struct Response {
  double worst_jump = 0;   // m/s^2: largest pass-to-pass change of the pilot's surge force
  double peak_rate = 0;    // rad/s: of the pitch tilt
  double peak_accel = 0;   // rad/s^2: of the pitch tilt
  double final_pitch = 0;  // rad
};

Response step_response(double accel_limit_dps2) {
  WashoutParams p = config::load_param_set(test::washout_config("AW4G")).params;
  p[Pair::kSurgePitch].tilt_accel_limit = accel_limit_dps2 * kDegToRad;
  EXPECT_TRUE(validate(p, kDt).empty());
  WashoutFilter f(p, Vec3(0, 0, -1));  // the head 1 m above the SRP
  Response r;
  double last_fp = f.output().f_p[0], last_rate = 0;
  for (int k = 0; k < 20 * 500; ++k) {
    WashoutInput in;
    if (k >= 500) in.f_AA[0] = 2.0;  // a sustained surge step at t = 1 s
    EXPECT_TRUE(f.step(in, kDt));
    const double fp = f.output().f_p[0];
    const double rate = f.channel(Pair::kSurgePitch).bTd;
    if (k > 500) r.worst_jump = std::max(r.worst_jump, std::abs(fp - last_fp));
    r.peak_rate = std::max(r.peak_rate, std::abs(rate));
    r.peak_accel = std::max(r.peak_accel, std::abs(rate - last_rate) / kDt);
    last_fp = fp;
    last_rate = rate;
  }
  r.final_pitch = f.output().beta[1];
  return r;
}

TEST(TiltAccelLimit, RemovesTheSpikeWhenTheTiltRateLimitLetsGo) {
  const Response paper = step_response(0), smooth = step_response(20);
  // The paper's behaviour: a spike of the order of the rate step over one pass times 1 m.
  EXPECT_GT(paper.worst_jump, 5.0) << "no spike to remove";
  // What is left is the step of a * |r_p| = 0.35 m/s^2 where the acceleration limit engages and
  // lets go (a jerk limit would smooth that too), and the input's own onset.
  EXPECT_LT(smooth.worst_jump, 1.0) << "the pilot still feels the limit let go";
  EXPECT_LT(smooth.worst_jump, paper.worst_jump / 10);
  const WashoutParams aw4g = config::load_param_set(test::washout_config("AW4G")).params;
  const ChannelParams& k = aw4g[Pair::kSurgePitch];
  EXPECT_LE(smooth.peak_rate, k.tilt_rate_limit * (1 + 1e-12));
  EXPECT_LE(smooth.peak_accel, 20 * kDegToRad * (1 + 1e-9));
  EXPECT_GT(paper.peak_accel, 20.0 * kDegToRad) << "the paper's tilt rate steps";
  // Both settle at the same tilt (K_t * 2 / g), within a hundredth of a degree.
  EXPECT_NEAR(smooth.final_pitch, paper.final_pitch, 0.01 * kDegToRad);
  std::printf(
      "pilot surge force, largest pass-to-pass change: %.2f m/s^2 (paper) vs %.3f m/s^2 "
      "(20 deg/s^2)\n",
      paper.worst_jump, smooth.worst_jump);
}

}  // namespace
}  // namespace motioncue::washout
