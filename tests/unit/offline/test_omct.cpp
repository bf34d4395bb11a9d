// The OMCT measurement against the analytic transfer functions of ALGORITHM.md (CW, small
// amplitude, washout only): tests 1, 2, 3 and 6 within 1% in gain and 1 deg in phase at every
// one of the twelve frequencies. And the achieved motion of the whole chain is measured too.
#include "motioncue/offline/omct.hpp"

#include <gtest/gtest.h>

#include <complex>

#include "config_files.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"

namespace motioncue::offline {
namespace {

using cd = std::complex<double>;

platform::Geometry geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

// ALGORITHM.md step 3, linearised at rest (small amplitude: no limit acts). In the pitch and
// roll runs the aircraft's gravity turns with it, and the tilt coordination adds its rate:
// rate out / rate in = K_r P4 s/(s + K3) + K_t K1/(s^2 + K2 s + K1).
cd analytic(const washout::WashoutParams& p, int test, double w) {
  const cd s(0, w);
  const auto& x = p.ch[0];  // surge / pitch
  const auto& y = p.ch[1];  // sway / roll
  const auto& z = p.ch[2];  // heave / yaw
  switch (test) {
    case 1:
      return x.K_r * x.P0[3] * s / (s + x.K3) + x.K_t * x.K1 / (s * s + x.K2 * s + x.K1);
    case 2:
      return y.K_r * y.P0[3] * s / (s + y.K3) + y.K_t * y.K1 / (s * s + y.K2 * s + y.K1);
    case 3:
      return z.K_r * z.P0[3] * s * s / (s * s + z.K3 * s + z.K4);
    case 6:
      return z.K_t * z.P0[0] * s * s * s / ((s + z.Kzb) * (s * s + z.P0[2] * s + z.P0[1]));
  }
  return 0;
}

TEST(Omct, TheWashoutAloneMatchesItsTransferFunctionsAtEveryFrequency) {
  const washout::WashoutParams cw = config::load_param_set(test::washout_config("CW")).params;
  const platform::Geometry g = geometry();
  OmctOptions o;
  o.washout_only = true;
  // Small inputs: 0.05 deg/s and 0.05 m/s^2 (nothing near a limit, angles far from nonlinear).
  const std::pair<int, int> runs[] = {{1, 1}, {2, 0}, {3, 2}, {6, 5}};
  for (const auto& [test, run] : runs) {
    for (double w : omct_frequencies()) {
      const double amp = run < 3 ? 0.05 * kDegToRad : 0.05;
      const auto points = omct_run(cw, g, run, w, amp, o);
      const OmctPoint* p = nullptr;
      for (const auto& q : points)
        if (q.test == test) p = &q;
      ASSERT_NE(p, nullptr);
      const cd h = analytic(cw, test, w);
      EXPECT_NEAR(p->gain / std::abs(h), 1.0, 0.01) << "test " << test << " at " << w << " rad/s";
      double dphi = p->phase_deg - std::arg(h) * 180 / kPi;
      dphi = std::remainder(dphi, 360.0);
      EXPECT_NEAR(dphi, 0.0, 1.0) << "test " << test << " at " << w << " rad/s: " << p->phase_deg;
      EXPECT_TRUE(p->steady) << test << " " << w;
      EXPECT_FALSE(p->limited) << test << " " << w;
      EXPECT_LT(p->distortion, 0.01) << test << " " << w;
    }
  }
}

// The achieved motion: the servos' lag and the base's own reference add phase at high
// frequency, but at 1 rad/s the chain gives what the washout gives within a few percent; a big
// input is flagged as limited.
TEST(Omct, TheAchievedMotionFollowsTheWashoutAtMidBandAndFlagsLimiting) {
  const washout::WashoutParams cw = config::load_param_set(test::washout_config("CW")).params;
  const platform::Geometry g = geometry();
  OmctOptions washout_only, achieved;
  washout_only.washout_only = true;
  for (int run : {1, 3, 5}) {
    const double amp = run < 3 ? 1 * kDegToRad : 0.3;
    const auto a = omct_run(cw, g, run, 1.0, amp, achieved);
    const auto b = omct_run(cw, g, run, 1.0, amp, washout_only);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a[i].gain / b[i].gain, 1.0, 0.05) << "test " << a[i].test;
      EXPECT_NEAR(a[i].phase_deg, b[i].phase_deg, 5.0) << "test " << a[i].test;
      EXPECT_TRUE(a[i].steady) << "test " << a[i].test;
      EXPECT_FALSE(a[i].limited) << "test " << a[i].test;
    }
  }
  // 4 m/s^2 of surge at 1 rad/s: a tilt of 12 deg at 12 deg/s, past the 3 deg/s tilt-rate limit.
  const auto big = omct_run(cw, g, 3, 1.0, 4.0, achieved);
  ASSERT_FALSE(big.empty());
  EXPECT_TRUE(big[0].limited);
}

}  // namespace
}  // namespace motioncue::offline
