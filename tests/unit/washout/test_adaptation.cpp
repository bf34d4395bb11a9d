#include <gtest/gtest.h>

#include <cmath>

#include "config_files.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/washout/param_schema.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::washout {
namespace {

constexpr double kDt = 1.0 / 500;

// All six inputs busy at once: a few incommensurate sines and pulses, 30 s.
WashoutInput rich_input(double t) {
  WashoutInput u;
  u.f_AA += Vec3(1.5 * std::sin(0.7 * t) + (t > 5 && t < 7 ? 2.0 : 0.0),
                 1.2 * std::sin(1.3 * t + 0.4), 1.0 * std::sin(2.1 * t) * std::exp(-0.05 * t));
  u.w_AA = Vec3(0.15 * std::sin(0.9 * t), 0.1 * std::sin(1.7 * t + 1.0),
                (t > 3 ? 0.08 : 0.0) + 0.05 * std::sin(0.4 * t));
  return u;
}

WashoutParams load(const std::string& name) {
  return config::load_param_set(test::washout_config(name)).params;
}

class EveryAdaptiveSet : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAdaptiveSet, WithEverySlopeZeroPStaysAtItsReferenceBitForBit) {
  WashoutParams p = load(GetParam());
  for (auto& c : p.ch) c.G = {0, 0, 0, 0};
  WashoutFilter f(p);
  for (int k = 0; k < 15000; ++k) {
    ASSERT_TRUE(f.step(rich_input(k * kDt), kDt));
    for (std::size_t c = 0; c < kNumPairs; ++c)
      for (std::size_t i = 0; i < 4; ++i)
        ASSERT_EQ(f.output().P[c][i], p.ch[c].P0[i])
            << "pair " << c << " P" << i + 1 << " step " << k;
  }
}

TEST_P(EveryAdaptiveSet, WithEverySlopeZeroWeightsAndCostOrderDoNotAffectMotion) {
  WashoutParams a = load(GetParam());
  for (auto& c : a.ch) c.G = {0, 0, 0, 0};
  WashoutParams b = a;
  b.cost_order = a.cost_order == CostOrder::kSix ? CostOrder::kTwo : CostOrder::kSix;
  for (auto& c : b.ch)
    for (auto& w : c.W) w = w * 3 + 1;
  WashoutFilter fa(a), fb(b);
  for (int k = 0; k < 10000; ++k) {
    fa.step(rich_input(k * kDt), kDt);
    fb.step(rich_input(k * kDt), kDt);
    ASSERT_EQ(fa.output().S, fb.output().S) << "step " << k;
    ASSERT_EQ(fa.output().beta, fb.output().beta) << "step " << k;
  }
}

TEST_P(EveryAdaptiveSet, WithItsOwnSlopesPAdaptsAndStaysWithinItsBounds) {
  const WashoutParams p = load(GetParam());
  WashoutFilter f(p);
  bool moved = false;
  for (int k = 0; k < 15000; ++k) {
    ASSERT_TRUE(f.step(rich_input(k * kDt), kDt));
    for (std::size_t c = 0; c < kNumPairs; ++c) {
      const auto& P = f.output().P[c];
      const auto& ch = p.ch[c];
      for (std::size_t i = 0; i < 4; ++i) {
        ASSERT_TRUE(std::isfinite(P[i]));
        if (ch.G[i] == 0) {
          ASSERT_EQ(P[i], ch.P0[i]);
        }
        if (P[i] != ch.P0[i]) moved = true;
      }
      ASSERT_GE(P[0], 0.0);
      ASSERT_LE(P[0], ch.P0[0]);
      ASSERT_GE(P[3], 0.0);
      ASSERT_LE(P[3], ch.P0[3]);
      ASSERT_GE(P[1], ch.band_lo * ch.P0[1]);
      ASSERT_LE(P[1], ch.band_hi * ch.P0[1]);
      ASSERT_GE(P[2], ch.band_lo * ch.P0[2]);
      ASSERT_LE(P[2], ch.band_hi * ch.P0[2]);
    }
    ASSERT_TRUE(f.output().S.allFinite());
  }
  EXPECT_TRUE(moved) << GetParam() << ": no adaptive parameter ever moved";
}

INSTANTIATE_TEST_SUITE_P(Sets, EveryAdaptiveSet,
                         ::testing::ValuesIn(test::adaptive_configurations()));

TEST(Classical, CwKeepsPAtItsReference) {
  const WashoutParams p = load("CW");
  WashoutFilter f(p);
  for (int k = 0; k < 5000; ++k) {
    f.step(rich_input(k * kDt), kDt);
    for (std::size_t c = 0; c < kNumPairs; ++c) ASSERT_EQ(f.output().P[c], p.ch[c].P0);
  }
}

// Peak |output| / amplitude over a double pulse of the given amplitude on one input.
double peak_ratio(const WashoutParams& p, int axis, double amplitude, bool angle) {
  WashoutFilter f(p);
  double peak = 0;
  for (int k = 0; k < 20 * 500; ++k) {
    const double t = k * kDt;
    const double v = t >= 1 && t < 3 ? amplitude : (t >= 3 && t < 5 ? -amplitude : 0.0);
    WashoutInput u;
    if (axis < 3)
      u.f_AA[axis] += v;
    else
      u.w_AA[axis - 3] = v;
    f.step(u, kDt);
    const double y = angle ? f.output().beta[axis - 3] : f.output().S[axis];
    peak = std::max(peak, std::abs(y));
  }
  return peak / amplitude;
}

TEST(Adaptive, LargeInputsAreAttenuatedMoreThanSmallOnes) {
  for (const char* name : {"AW2G", "AW4G", "AW6G"}) {
    const WashoutParams aw = load(name), cw = load("CW");
    // Heave is free of tilt and frame coupling: CW is exactly linear there.
    const double cw_small = peak_ratio(cw, 2, 0.2, false), cw_large = peak_ratio(cw, 2, 3.0, false);
    EXPECT_NEAR(cw_small, cw_large, 1e-9 * cw_small) << "CW must be linear in heave";
    const double small = peak_ratio(aw, 2, 0.2, false), large = peak_ratio(aw, 2, 3.0, false);
    EXPECT_LT(large, 0.97 * small) << name << " heave: large " << large << " small " << small;
    // Roll-rate pulse through the adaptive rotational gain P4.
    const double rs = peak_ratio(aw, 3, 0.02, true), rl = peak_ratio(aw, 3, 0.5, true);
    EXPECT_LT(rl, 0.97 * rs) << name << " roll: large " << rl << " small " << rs;
  }
}

TEST(Adaptive, ASustainedInputLowersTheGainFurtherThanABriefOne) {
  const WashoutParams p = load("AW4G");
  auto final_p1 = [&](double duration) {
    WashoutFilter f(p);
    for (int k = 0; k < 30 * 500; ++k) {
      const double t = k * kDt;
      WashoutInput u;
      u.f_AA[2] += (t >= 1 && t < 1 + duration) ? -2.0 : 0.0;
      f.step(u, kDt);
      if (t > 1 + duration) return f.output().P[2][0];
    }
    return f.output().P[2][0];
  };
  EXPECT_LT(final_p1(4.0), final_p1(0.5));
}

TEST(Filter, NonFiniteInputOrStepIsRejectedAndChangesNothing) {
  WashoutFilter f(load("AW4G"));
  for (int k = 0; k < 100; ++k) f.step(rich_input(k * kDt), kDt);
  const WashoutOutput before = f.output();
  WashoutInput bad = rich_input(0.3);
  bad.f_AA[1] = std::nan("");
  EXPECT_FALSE(f.step(bad, kDt));
  bad = rich_input(0.3);
  bad.w_AA[2] = INFINITY;
  EXPECT_FALSE(f.step(bad, kDt));
  EXPECT_FALSE(f.step(rich_input(0.3), 0.0));
  EXPECT_FALSE(f.step(rich_input(0.3), std::nan("")));
  EXPECT_EQ(f.rejected_steps(), 4u);
  EXPECT_EQ(f.output().S, before.S);
  EXPECT_EQ(f.output().beta, before.beta);
  EXPECT_EQ(f.output().P, before.P);
}

// The supervisor switches sets live: from an adaptive set to CW the slopes ramp to zero. Then
// P must go back to P0 (a zero slope leaves no gradient to bring it there), through the eq. (5)
// limiter at the rate declared for P_i0, and land on it exactly: the filter is the classical
// one again.
TEST(Adaptive, ASwitchToZeroSlopesReturnsPToItsReferenceAtTheDeclaredRate) {
  const WashoutParams aw = load("AW4G");
  WashoutFilter f(aw);
  for (int k = 0; k < 10 * 500; ++k) f.step(rich_input(k * kDt), kDt);
  const auto adapted = f.output().P;
  ASSERT_LT(adapted[1][0], aw.ch[1].P0[0] - 0.01) << "the input should have lowered P_y1";
  WashoutParams zero = aw;
  for (auto& c : zero.ch) c.G = {0, 0, 0, 0};
  f.set_params(zero);
  const auto& schema = ParamSchema::instance();
  const double rate_p1 = schema.find("sway_roll.P10")->rate_limit;  // 1/s, to_si 1
  auto prev = f.output().P;
  int k = 0;
  for (; k < 60 * 500; ++k) {
    f.step(rich_input(10 + k * kDt), kDt);
    const auto& P = f.output().P;
    for (std::size_t c = 0; c < kNumPairs; ++c)
      for (std::size_t i = 0; i < 4; ++i) {
        const double r =
            schema.find(ParamSchema::groups()[c] + ".P" + std::to_string(i + 1) + "0")->rate_limit;
        ASSERT_LE(std::abs(P[c][i] - prev[c][i]), r * kDt * (1 + 1e-9)) << c << " " << i;
      }
    prev = P;
    bool home = true;
    for (std::size_t c = 0; c < kNumPairs; ++c) home = home && P[c] == aw.ch[c].P0;
    if (home) break;
  }
  for (std::size_t c = 0; c < kNumPairs; ++c) EXPECT_EQ(f.output().P[c], aw.ch[c].P0) << c;
  // As fast as the limit allows: the largest deviation over its rate, within a step.
  const double need = (aw.ch[1].P0[0] - adapted[1][0]) / rate_p1;
  EXPECT_GE(k * kDt, need - 2 * kDt);
}

// What a classical set skips: a pair of zero weights computes no cost and a pair of zero slopes
// holds P0 without the descent, but the sensitivities are integrated always. So a live switch
// from CW to an adaptive set adapts from the same sensitivities, and to the same P, bit for bit,
// as a filter that computed the cost and gradient of every pass before the switch.
TEST(Adaptive, ASwitchFromTheClassicalSetAdaptsFromExactSensitivities) {
  const WashoutParams cw = load("CW"), aw = load("AW4G");
  WashoutParams weighted_cw = cw;  // CW (G = 0), but every cost term of AW4G computed
  for (std::size_t c = 0; c < kNumPairs; ++c) weighted_cw.ch[c].W = aw.ch[c].W;
  WashoutFilter skipping(cw), computing(weighted_cw);
  for (int k = 0; k < 4 * 500; ++k) {
    skipping.step(rich_input(k * kDt), kDt);
    computing.step(rich_input(k * kDt), kDt);
  }
  const ChannelState& x = skipping.channel(Pair::kSurgePitch);
  ASSERT_NE(x.sig[0], 0.0) << "the sensitivities should have moved";
  EXPECT_EQ(x.sig, computing.channel(Pair::kSurgePitch).sig);
  EXPECT_EQ(x.sigd, computing.channel(Pair::kSurgePitch).sigd);
  EXPECT_EQ(x.J, 0.0);  // nothing weighted in CW
  skipping.set_params(aw);
  computing.set_params(aw);
  for (int k = 4 * 500; k < 10 * 500; ++k) {
    skipping.step(rich_input(k * kDt), kDt);
    computing.step(rich_input(k * kDt), kDt);
    ASSERT_EQ(skipping.output().P, computing.output().P) << k;
    ASSERT_EQ(skipping.output().f_p, computing.output().f_p) << k;
    ASSERT_EQ(skipping.output().J, computing.output().J) << k;
  }
  EXPECT_LT(skipping.output().P[1][0], aw.ch[1].P0[0] - 0.01) << "it should have adapted";
}

// Only a set that validate() refuses can drive the state non-finite (here, for one pass, an
// unlimited input scaled by 1e300: inf - inf in the gradient). The filter then resets to neutral
// and counts it: no NaN stays in its state, and it works again at once.
TEST(Filter, ANonFiniteStateResetsTheFilterToNeutral) {
  const WashoutParams p = load("AW4G");
  WashoutParams bad = p;
  bad[Pair::kSurgePitch].f_limit = INFINITY;  // refused by validate(), not by the filter
  bad[Pair::kSurgePitch].K_t = 1e300;
  WashoutFilter f(p);
  for (int k = 0; k < 100; ++k) f.step(rich_input(k * kDt), kDt);
  EXPECT_EQ(f.resets(), 0u);
  f.set_params(bad);
  WashoutInput huge = rich_input(0.2);
  huge.f_AA[0] = WashoutFilter::kMaxSpecificForce;
  EXPECT_TRUE(f.step(huge, kDt));
  EXPECT_EQ(f.resets(), 1u);
  f.set_params(p);
  EXPECT_EQ(f.output().S, Vec3::Zero());
  EXPECT_EQ(f.output().beta, Vec3::Zero());
  for (std::size_t c = 0; c < kNumPairs; ++c) EXPECT_EQ(f.output().P[c], p.ch[c].P0);
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(f.step(rich_input(k * kDt), kDt));
    ASSERT_TRUE(f.output().S.allFinite() && f.output().beta.allFinite());
  }
  EXPECT_EQ(f.resets(), 1u);
}

}  // namespace
}  // namespace motioncue::washout
