#include "motioncue/washout/cost.hpp"

#include <cmath>

namespace motioncue::washout {

PiecewiseLinearCost::PiecewiseLinearCost() {
  for (int j = 0; j < kSegments; ++j) {
    const double a = kLo + j * kWidth, b = kLo + (j + 1) * kWidth;
    slopes_[static_cast<std::size_t>(j)] = (knot_value(b) - knot_value(a)) / kWidth;
  }
}

const PiecewiseLinearCost& PiecewiseLinearCost::instance() {
  static const PiecewiseLinearCost table;
  return table;
}

int PiecewiseLinearCost::segment(double e) {
  if (!(e >= kLo)) return 0;             // also NaN: the caller's state is already invalid
  if (!(e < kHi)) return kSegments - 1;  // before the cast: floor of a huge e is no int
  const int j = static_cast<int>(std::floor((e - kLo) / kWidth));
  return j >= kSegments ? kSegments - 1 : j;
}

double PiecewiseLinearCost::value(double e) const {
  const int j = segment(e);
  const double a = kLo + j * kWidth;
  return knot_value(a) + slopes_[static_cast<std::size_t>(j)] * (e - a);
}

}  // namespace motioncue::washout
