// Cost function of one error term, eq. (3): c(e) = e^N / 2^(N-1), and its slope c'(e).
//
// Piecewise linear (the paper's Fig. 5 gives no numbers; this is the project's choice): 100
// equal segments over -2 <= e <= 2 interpolating e^4/8 at their end points, the end segments'
// slopes continued outside. Its slope is constant on each segment (the source of the ringing
// the paper reports); at a knot the segment on its right is used.
#pragma once

#include <array>

#include "motioncue/washout/params.hpp"

namespace motioncue::washout {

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

}  // namespace motioncue::washout
