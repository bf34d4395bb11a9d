// The sensitivity-state gradient dJ/dP equals a central finite difference of the cost along a
// trajectory (P held constant: every slope zero, reference perturbed).
#include <gtest/gtest.h>

#include <cmath>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

constexpr double kDt = 1.0 / 500;
constexpr int kSteps = 4000;

struct Run {
  std::vector<double> J, grad;
};

Run run(WashoutParams p, Pair pair, std::size_t i, double dP,
        const std::function<WashoutInput(double)>& in) {
  const auto c = static_cast<std::size_t>(pair);
  p.ch[c].P0[i] += dP;
  WashoutFilter f(p);
  Run r;
  for (int k = 0; k < kSteps; ++k) {
    f.step(in(k * kDt), kDt);
    r.J.push_back(f.channel(pair).J);
    r.grad.push_back(f.channel(pair).dJdP[i]);
  }
  return r;
}

void check(const WashoutParams& p, Pair pair, std::size_t i,
           const std::function<WashoutInput(double)>& in) {
  const double h = 1e-5 * std::max(1.0, p.ch[static_cast<std::size_t>(pair)].P0[i]);
  const Run base = run(p, pair, i, 0, in), up = run(p, pair, i, h, in),
            down = run(p, pair, i, -h, in);
  double worst = 0, scale = 0;
  for (int k = 0; k < kSteps; ++k) {
    const double fd =
        (up.J[static_cast<std::size_t>(k)] - down.J[static_cast<std::size_t>(k)]) / (2 * h);
    worst = std::max(worst, std::abs(fd - base.grad[static_cast<std::size_t>(k)]));
    scale = std::max(scale, std::abs(fd));
  }
  ASSERT_GT(scale, 1e-10) << "the trajectory must excite P" << i + 1;
  EXPECT_LT(worst, 1e-5 * scale) << "P" << i + 1 << ": max |gradient - finite difference| " << worst
                                 << " against max |dJ/dP| " << scale;
}

WashoutParams with_weights(CostOrder order) {
  WashoutParams p = config::load_param_set(test::washout_config("AW4G")).params;
  p.cost_order = order;
  for (auto& c : p.ch) {
    c.G = {0, 0, 0, 0};                          // P held constant along the trajectory
    c.W = {0.7, 0.5, 20, 50, 4, 3, 3, 1, 1, 2};  // W0 non-zero here to exercise its term
  }
  return p;
}

WashoutInput sway_and_roll(double t) {
  WashoutInput u;
  u.f_AA[1] = 1.5 * std::sin(1.1 * t) + (t > 2 && t < 4 ? 1.0 : 0.0);
  u.w_AA[0] = 0.2 * std::sin(0.8 * t + 0.3);
  return u;
}

WashoutInput heave_and_yaw(double t) {
  WashoutInput u;
  u.f_AA[2] += 2.0 * std::sin(1.7 * t) + (t > 1 && t < 3 ? -1.5 : 0.0);
  u.w_AA[2] = 0.1 * std::sin(0.6 * t) + (t > 4 ? 0.05 : 0.0);
  return u;
}

class Gradient : public ::testing::TestWithParam<CostOrder> {};

// P1..P3 act on the translation only, which never feeds back into the attitude: exact.
TEST_P(Gradient, TranslationalParametersMatchFiniteDifferences) {
  const WashoutParams p = with_weights(GetParam());
  for (std::size_t i = 0; i < 3; ++i) {
    check(p, Pair::kSwayRoll, i, sway_and_roll);
    check(p, Pair::kHeaveYaw, i, heave_and_yaw);
  }
}

// P4 moves the attitude, which feeds a_c through L_IS; ALGORITHM.md neglects that path, so the
// check uses the rotational terms only (W0, W2, W3 zero) and rotation about one axis.
TEST_P(Gradient, RotationalGainMatchesFiniteDifferencesOfTheRotationalCost) {
  WashoutParams p = with_weights(GetParam());
  for (auto& c : p.ch) c.W[0] = c.W[2] = c.W[3] = 0;
  auto roll_only = [](double t) {
    WashoutInput u;
    u.w_AA[0] = 0.2 * std::sin(0.8 * t + 0.3) + (t > 3 ? 0.05 : 0.0);
    return u;
  };
  auto yaw_only = [](double t) {
    WashoutInput u;
    u.w_AA[2] = 0.1 * std::sin(0.6 * t) + (t > 4 ? 0.05 : 0.0);
    return u;
  };
  check(p, Pair::kSwayRoll, 3, roll_only);
  check(p, Pair::kHeaveYaw, 3, yaw_only);
}

INSTANTIATE_TEST_SUITE_P(Orders, Gradient,
                         ::testing::Values(CostOrder::kTwo, CostOrder::kFour, CostOrder::kSix));

}  // namespace
}  // namespace motioncue::washout
