// A readable reference model of the hybrid washout filter: the straightforward implementation
// as it stood at 777cb57 (one loop per channel pair, the cost functions as plain functions),
// before the filter was optimised (templates per cost order, settled pairs skipped, the state
// checked as one array). Test-only: the shipped filter is compared with it value for value on
// every shipped set (tests/unit/washout/test_reference.cpp), so readers have a readable version
// and any later change to the filter an oracle. Equation numbers are the paper's.
#pragma once

#include <array>
#include <cstdint>

#include "motioncue/math/frames.hpp"
#include "motioncue/washout/params.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::reference {

using washout::ChannelParams;
using washout::ChannelState;
using washout::CostOrder;
using washout::kNumPairs;
using washout::kRotationAxisOfPair;
using washout::Pair;
using washout::WashoutInput;
using washout::WashoutOutput;
using washout::WashoutParams;

// The cost functions (3), as they were.
class PiecewiseLinearCost {
 public:
  static constexpr int kSegments = 100;
  static constexpr double kLo = -2.0, kHi = 2.0;
  static constexpr double kWidth = (kHi - kLo) / kSegments;

  static const PiecewiseLinearCost& instance();
  double value(double e) const;
  double slope(double e) const { return slopes_[segment(e)]; }
  static double knot_value(double e) { return e * e * e * e / 8.0; }

 private:
  PiecewiseLinearCost();
  static int segment(double e);
  std::array<double, kSegments> slopes_{};
};

inline double cost_value(CostOrder order, double e) {
  switch (order) {
    case CostOrder::kTwo:
      return e * e / 2.0;
    case CostOrder::kFour:
      return e * e * e * e / 8.0;
    case CostOrder::kSix: {
      const double e2 = e * e;
      return e2 * e2 * e2 / 32.0;
    }
    case CostOrder::kPiecewiseLinear:
      return PiecewiseLinearCost::instance().value(e);
  }
  return 0.0;
}

inline double cost_slope(CostOrder order, double e) {
  switch (order) {
    case CostOrder::kTwo:
      return e;  // 2 e / 2
    case CostOrder::kFour:
      return e * e * e / 2.0;  // 4 e^3 / 8
    case CostOrder::kSix:
      return 6.0 * e * e * e * e * e / 32.0;
    case CostOrder::kPiecewiseLinear:
      return PiecewiseLinearCost::instance().slope(e);
  }
  return 0.0;
}

class ReferenceWashout {
 public:
  // pilot_head: the pilot's head from the SRP, simulator axes, m.
  explicit ReferenceWashout(const WashoutParams& params, const Vec3& pilot_head = Vec3::Zero());

  // Takes effect from the next pass; states and the adaptation P - P0 are kept, so a change of
  // a reference P0 carries P along. Callers ramp values through eq. (5) (ParamRateLimiter).
  void set_params(const WashoutParams& params);
  const WashoutParams& params() const { return params_; }
  void set_pilot_head(const Vec3& r_p) { r_p_ = r_p; }

  // Inputs beyond these are no aircraft's (10 g; 570 deg/s): refused like non-finite ones, so a
  // wild upstream value (turbulence of 1e300 m/s) never reaches the filter's state.
  static constexpr double kMaxSpecificForce = 100;  // m/s^2, each axis
  static constexpr double kMaxRate = 10;            // rad/s, each axis

  // One pass. Returns false, and changes nothing, if an input is not finite or beyond the bounds
  // above, or dt is not finite or dt <= 0.
  // A pass whose state comes out non-finite (only parameters that validate() refuses can do
  // that) resets the filter to neutral and counts it in resets(): the state never holds a NaN.
  bool step(const WashoutInput& in, double dt);

  const WashoutOutput& output() const { return out_; }
  const ChannelState& channel(Pair p) const { return ch_[static_cast<std::size_t>(p)]; }
  std::uint64_t rejected_steps() const { return rejected_; }
  std::uint64_t resets() const { return resets_; }

  // Back to neutral at rest, P = P0.
  void reset();

 private:
  void step_channel(std::size_t c, const Vec3& f1, double dt);
  void adapt(std::size_t c, double dt);
  void form_outputs(double dt);
  bool state_finite() const;

  WashoutParams params_;
  Vec3 r_p_;
  std::array<ChannelState, kNumPairs> ch_{};
  WashoutOutput out_;
  EulerTrig trig_{Vec3::Zero()};  // of out_.beta: formed at the end of a pass, used by the next
  std::uint64_t rejected_ = 0;
  std::uint64_t resets_ = 0;
  std::array<std::array<double, 4>, kNumPairs> return_rate_{};  // of P - P0 when G = 0, SI/s
};

}  // namespace motioncue::reference
