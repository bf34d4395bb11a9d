// CW (every slope zero): each channel's gain and phase against its analytic transfer function
// (ALGORITHM.md step 3) from 0.1 to 15.8 rad/s.
#include <gtest/gtest.h>

#include <complex>
#include <functional>

#include "config_files.hpp"
#include "frequency_response.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

using cd = std::complex<double>;
// A probe reads one signal after a pass, from the filter or the input it was given.
using Pick = std::function<double(const WashoutFilter&, const WashoutInput&)>;

const std::vector<double> kOmegas{0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 15.8};

struct Excitation {
  int axis;  // 0..2: specific force x, y, z; 3..5: body rate p, q, r
  double amplitude;
};

// Runs the filter with a sinusoid on one input, lets transients die, and returns the measured
// response out/in at omega over whole periods.
cd measure(const WashoutParams& params, double omega, Excitation ex, const Pick& in,
           const Pick& out) {
  const double dt = std::min(1e-3, 1e-3 / omega);  // omega * dt <= 1e-3: discretisation ~0.1%
  const double period = 2 * M_PI / omega;
  const double settle = std::max(40.0, 2 * period);
  const int periods = std::max(1, static_cast<int>(std::ceil(10.0 / period)));
  const auto n_settle = static_cast<long>(settle / dt);
  const auto n_measure = static_cast<long>(std::llround(periods * period / dt));
  const double dt_exact = periods * period / static_cast<double>(n_measure);

  WashoutFilter f(params);
  std::vector<double> xs, ys;
  xs.reserve(static_cast<std::size_t>(n_measure));
  ys.reserve(static_cast<std::size_t>(n_measure));
  for (long k = 0; k < n_settle + n_measure; ++k) {
    const double t = static_cast<double>(k) * dt_exact;
    WashoutInput u;
    const double v = ex.amplitude * std::sin(omega * t);
    if (ex.axis < 3)
      u.f_AA[ex.axis] += v;
    else
      u.w_AA[ex.axis - 3] = v;
    EXPECT_TRUE(f.step(u, dt_exact));
    if (k >= n_settle) {
      xs.push_back(in(f, u));
      ys.push_back(out(f, u));
    }
  }
  return test::response(ys, xs, omega, dt_exact);
}

void expect_matches(cd measured, cd analytic, double omega, const char* what) {
  EXPECT_NEAR(std::abs(measured) / std::abs(analytic), 1.0, 5e-3)
      << what << " gain at " << omega << " rad/s: " << std::abs(measured) << " vs "
      << std::abs(analytic);
  EXPECT_NEAR(test::phase_diff_deg(measured, analytic), 0.0, 0.3)
      << what << " phase at " << omega << " rad/s: " << test::phase_deg(measured) << " vs "
      << test::phase_deg(analytic) << " deg";
}

class TransferFunctions : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    params_ = config::load_param_set(test::washout_config("CW")).params;
    if (GetParam() == "CW-variant") {
      // A second, differently damped set, so the test is not tuned to one set of numbers.
      for (auto& c : params_.ch) {
        c.P0 = {0.8, 9.0, 3.0, 0.7};
        c.K3 = 0.5;
        c.K1 = 16;
        c.K2 = 5.6;
      }
      params_[Pair::kHeaveYaw].K3 = 1.4;
      params_[Pair::kHeaveYaw].K4 = 0.49;
      params_[Pair::kHeaveYaw].Kzb = 0.6;
    }
  }
  WashoutParams params_;
};

TEST_P(TransferFunctions, SurgeAndSwayHighPassIsSecondOrder) {
  for (std::size_t a : {0u, 1u}) {
    const ChannelParams& c = params_.ch[a];
    for (double w : kOmegas) {
      const cd s(0, w);
      const cd H = c.P0[0] * s * s / (s * s + c.P0[2] * s + c.P0[1]);  // S_ddot / a_c
      const cd m = measure(
          params_, w, {static_cast<int>(a), 0.05},
          [a](const WashoutFilter& f, const WashoutInput&) {
            return f.output().a_c[static_cast<long>(a)];
          },
          [a](const WashoutFilter& f, const WashoutInput&) {
            return f.output().S_ddot[static_cast<long>(a)];
          });
      expect_matches(m, H, w, a == 0 ? "surge" : "sway");
    }
  }
}

TEST_P(TransferFunctions, HeaveHighPassIsThirdOrder) {
  const ChannelParams& c = params_[Pair::kHeaveYaw];
  for (double w : kOmegas) {
    const cd s(0, w);
    const cd H = c.P0[0] * s * s * s / ((s + c.Kzb) * (s * s + c.P0[2] * s + c.P0[1]));
    const cd m = measure(
        params_, w, {2, 0.05},
        [](const WashoutFilter& f, const WashoutInput&) { return f.output().a_c[2]; },
        [](const WashoutFilter& f, const WashoutInput&) { return f.output().S_ddot[2]; });
    expect_matches(m, H, w, "heave");
  }
}

TEST_P(TransferFunctions, RollAndPitchHighPassIsFirstOrder) {
  for (Pair p : {Pair::kSwayRoll, Pair::kSurgePitch}) {
    const ChannelParams& c = params_[p];
    const auto r = static_cast<long>(kRotationAxisOfPair[static_cast<std::size_t>(p)]);
    for (double w : kOmegas) {
      const cd s(0, w);
      const cd H = c.P0[3] * s / (s + c.K3);  // beta_H / beta_c
      const cd m = measure(
          params_, w, {3 + static_cast<int>(r), 0.02},
          [r](const WashoutFilter& f, const WashoutInput&) { return f.output().beta_c_dot[r]; },
          [p](const WashoutFilter& f, const WashoutInput&) { return f.channel(p).bHd; });
      expect_matches(m, H, w, p == Pair::kSwayRoll ? "roll" : "pitch");
    }
  }
}

TEST_P(TransferFunctions, YawHighPassIsSecondOrder) {
  const ChannelParams& c = params_[Pair::kHeaveYaw];
  for (double w : kOmegas) {
    const cd s(0, w);
    const cd H = c.P0[3] * s * s / (s * s + c.K3 * s + c.K4);
    const cd m = measure(
        params_, w, {5, 0.02},
        [](const WashoutFilter& f, const WashoutInput&) { return f.output().beta_c_dot[2]; },
        [](const WashoutFilter& f, const WashoutInput&) { return f.channel(Pair::kHeaveYaw).bHd; });
    expect_matches(m, H, w, "yaw");
  }
}

TEST_P(TransferFunctions, TiltCoordinationIsSecondOrderLowPass) {
  // Small enough that the tilt-rate limit is never reached: the limiter is then the identity.
  for (std::size_t a : {0u, 1u}) {
    const Pair p = a == 0 ? Pair::kSurgePitch : Pair::kSwayRoll;
    const ChannelParams& c = params_[p];
    const double sign = a == 0 ? 1.0 : -1.0;  // nose up for +x, roll left for +y
    for (double w : kOmegas) {
      const cd s(0, w);
      const cd H = c.K1 / (s * s + c.K2 * s + c.K1);  // beta_T / (f_1 / g)
      const double K = c.K_t;
      const cd m = measure(
          params_, w, {static_cast<int>(a), 0.01},
          [a, K, sign](const WashoutFilter&, const WashoutInput& u) {
            return sign * K * u.f_AA[static_cast<long>(a)] / kGravity;  // f_1 / g, signed
          },
          [p](const WashoutFilter& f, const WashoutInput&) { return f.channel(p).bT; });
      expect_matches(m, H, w, a == 0 ? "pitch tilt" : "roll tilt");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sets, TransferFunctions, ::testing::Values("CW", "CW-variant"));

}  // namespace
}  // namespace motioncue::washout
