// Washout parameters, in SI units (radians inside the code). Filled from a parameter set file
// through the schema (param_schema.hpp), which declares every field once.
#pragma once

#include <array>
#include <cstddef>

namespace motioncue::washout {

// The three channel pairs of the hybrid filter: a translation and the rotation tilted with it.
enum class Pair : std::size_t { kSurgePitch = 0, kSwayRoll = 1, kHeaveYaw = 2 };
inline constexpr std::size_t kNumPairs = 3;
// Rotation axis index (0 roll, 1 pitch, 2 yaw) of each pair; translation axis index = pair.
inline constexpr std::array<std::size_t, kNumPairs> kRotationAxisOfPair{1, 0, 2};

// Order N of the cost function c(e) = e^N / 2^(N-1), or the piecewise linear form.
enum class CostOrder { kTwo = 2, kFour = 4, kSix = 6, kPiecewiseLinear = 0 };

struct ChannelParams {
  double K_t = 0;               // K_A^{x,y,z}: scale of the specific-force increment (-)
  double K_r = 0;               // K_A^{theta,phi,psi}: scale of the angular rate (-)
  double f_limit = 0;           // m/s^2: limit of the scaled specific-force increment
  double w_limit = 0;           // rad/s: limit of the scaled angular rate
  std::array<double, 4> P0{};   // P_c10..P_c40 references: gain (-), w_n^2 (1/s^2), 2 zeta w_n
                                // (1/s), rotational gain (-)
  std::array<double, 4> G{};    // steepest-descent slopes, eq. (4)
  std::array<double, 10> W{};   // cost weights W_c0..W_c9, eq. (3)
  double K1 = 0;                // 1/s^2: tilt low-pass w_n^2 (surge/pitch, sway/roll only), (2b)
  double K2 = 0;                // 1/s: tilt low-pass 2 zeta w_n, (2b)
  double tilt_rate_limit = 0;   // rad/s: tilt-rate limit, LIM in (2d)
  double tilt_accel_limit = 0;  // rad/s^2: tilt angular-acceleration limit; 0: none (the paper's
                                // tilt-rate limit alone, whose rate steps when it lets go)
  double K3 = 0;                // 1/s: rotational high-pass break frequency, (2c)
  double K4 = 0;                // 1/s^2: second-order term of the yaw high-pass (0 roll/pitch)
  double Kzb = 0;               // 1/s: heave first-order pre-filter break frequency
  double band_lo = 0;           // P2, P3 lower bound as a fraction of their reference (-)
  double band_hi = 0;           // P2, P3 upper bound as a multiple of their reference (-)
};

struct WashoutParams {
  CostOrder cost_order = CostOrder::kFour;
  std::array<ChannelParams, kNumPairs> ch{};

  ChannelParams& operator[](Pair p) { return ch[static_cast<std::size_t>(p)]; }
  const ChannelParams& operator[](Pair p) const { return ch[static_cast<std::size_t>(p)]; }
};

// The rate (SI per second) at which an adaptive P_i whose slope is zero returns to its
// reference P_i0, [pair][i] for P1..P4. The schema's are the declared rate limits of the
// references (configs/schema/washout.yaml): schema_return_rates().
using ReturnRates = std::array<std::array<double, 4>, kNumPairs>;
const ReturnRates& schema_return_rates();

bool operator==(const ChannelParams& a, const ChannelParams& b);
inline bool operator!=(const ChannelParams& a, const ChannelParams& b) {
  return !(a == b);
}
bool operator==(const WashoutParams& a, const WashoutParams& b);
inline bool operator!=(const WashoutParams& a, const WashoutParams& b) {
  return !(a == b);
}

}  // namespace motioncue::washout
