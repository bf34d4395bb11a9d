// Steady-state frequency response from sampled signals: the ratio of their single-bin DFTs at
// the excitation frequency over a whole number of periods. For a linear filter this is its
// transfer function at that frequency, whatever the input signal is made of.
#pragma once

#include <cmath>
#include <complex>
#include <vector>

namespace motioncue::test {

inline std::complex<double> dft_bin(const std::vector<double>& x, double omega, double dt) {
  std::complex<double> acc{0, 0};
  for (std::size_t k = 0; k < x.size(); ++k)
    acc += x[k] * std::polar(1.0, -omega * static_cast<double>(k) * dt);
  return acc;
}

inline std::complex<double> response(const std::vector<double>& out, const std::vector<double>& in,
                                     double omega, double dt) {
  return dft_bin(out, omega, dt) / dft_bin(in, omega, dt);
}

inline double phase_deg(std::complex<double> z) {
  return std::arg(z) * 180.0 / M_PI;
}

// Wrapped difference of two phases, degrees.
inline double phase_diff_deg(std::complex<double> a, std::complex<double> b) {
  return phase_deg(a / b);
}

}  // namespace motioncue::test
