// Cost function of one error term, eq. (3): c(e) = e^N / 2^(N-1), and its slope c'(e).
//
// Piecewise linear (the paper's Fig. 5 gives no numbers; this is the project's choice): 100
// equal segments over -2 <= e <= 2 interpolating e^4/8 at their end points, the end segments'
// slopes continued outside. Its slope is constant on each segment (the source of the ringing
// the paper reports); at a knot the segment on its right is used.
//
// The filter takes value and slope together (cost_term<N>): one segment lookup, one e^3.
#pragma once

#include <array>
#include <cmath>

#include "motioncue/washout/params.hpp"

namespace motioncue::washout {

struct CostTerm {
  double value;  // c(e)
  double slope;  // c'(e)
};

class PiecewiseLinearCost {
 public:
  static constexpr int kSegments = 100;
  static constexpr double kLo = -2.0, kHi = 2.0;
  static constexpr double kWidth = (kHi - kLo) / kSegments;

  // The table is a compile-time constant (kPiecewiseLinearCost): no guard, no call to reach it.
  constexpr PiecewiseLinearCost() {
    for (int j = 0; j < kSegments; ++j) {
      Segment& g = segments_[static_cast<std::size_t>(j)];
      g.start = kLo + j * kWidth;
      g.start_value = knot_value(g.start);
      g.slope = (knot_value(kLo + (j + 1) * kWidth) - g.start_value) / kWidth;
    }
  }
  static const PiecewiseLinearCost& instance();

  CostTerm term(double e) const {
    const Segment& g = segments_[static_cast<std::size_t>(segment(e))];
    return {g.start_value + g.slope * (e - g.start), g.slope};
  }
  double value(double e) const { return term(e).value; }
  double slope(double e) const { return segments_[static_cast<std::size_t>(segment(e))].slope; }
  static constexpr double knot_value(double e) { return e * e * e * e / 8.0; }

  // floor((e - kLo) / kWidth), within [0, kSegments - 1]. A product by the reciprocal differs
  // from that quotient by a few ulps, so only within 1e-9 of a knot can their floors differ:
  // there the division decides, as it does for the table.
  static int segment(double e) {
    // A zero error is common (a parameter at its reference, where the bounds hold it) and sits
    // on a knot: its segment is a constant, not a division.
    constexpr int kZeroSegment = static_cast<int>((0.0 - kLo) / kWidth);
    if (e == 0) return kZeroSegment;
    if (!(e >= kLo)) return 0;             // also NaN: the caller's state is already invalid
    if (!(e < kHi)) return kSegments - 1;  // before the cast: a huge e is no int
    const double q = (e - kLo) * (1.0 / kWidth);
    const auto j = static_cast<int>(q);  // q >= 0: truncation is the floor
    const double f = q - j;
    if (f >= 1e-9 && f <= 1 - 1e-9) return j;  // so j <= 99: a q of 100 has f = 0
    const auto exact = static_cast<int>(std::floor((e - kLo) / kWidth));
    return exact >= kSegments ? kSegments - 1 : exact;
  }

 private:
  struct Segment {
    double start = 0, start_value = 0, slope = 0;  // e at its left knot, c there, slope
  };
  std::array<Segment, kSegments> segments_{};
};

inline constexpr PiecewiseLinearCost kPiecewiseLinearCost{};

inline const PiecewiseLinearCost& PiecewiseLinearCost::instance() {
  return kPiecewiseLinearCost;
}

// Value and slope of one term, each operation in the order of the plain formulas e^N / 2^(N-1)
// and N e^(N-1) / 2^(N-1) (the results of the separate formulas bit for bit).
template <CostOrder N>
inline CostTerm cost_term(double e) {
  if constexpr (N == CostOrder::kTwo) {
    return {e * e / 2.0, e};  // slope 2 e / 2
  } else if constexpr (N == CostOrder::kFour) {
    const double e3 = e * e * e;
    return {e3 * e / 8.0, e3 / 2.0};  // slope 4 e^3 / 8
  } else if constexpr (N == CostOrder::kSix) {
    const double e2 = e * e;
    return {e2 * e2 * e2 / 32.0, 6.0 * e * e * e * e * e / 32.0};
  } else {
    return kPiecewiseLinearCost.term(e);
  }
}

inline CostTerm cost_term(CostOrder order, double e) {
  switch (order) {
    case CostOrder::kTwo:
      return cost_term<CostOrder::kTwo>(e);
    case CostOrder::kFour:
      return cost_term<CostOrder::kFour>(e);
    case CostOrder::kSix:
      return cost_term<CostOrder::kSix>(e);
    case CostOrder::kPiecewiseLinear:
      return cost_term<CostOrder::kPiecewiseLinear>(e);
  }
  return {0.0, 0.0};
}

inline double cost_value(CostOrder order, double e) {
  return cost_term(order, e).value;
}
inline double cost_slope(CostOrder order, double e) {
  return cost_term(order, e).slope;
}

}  // namespace motioncue::washout
