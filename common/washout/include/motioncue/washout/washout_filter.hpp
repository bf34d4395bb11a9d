// The hybrid classical/adaptive washout filter (Nahon, Reid and Kirdeikis), all six degrees of
// freedom, as settled in shared/design/ALGORITHM.md. One call of step() is one pass at a fixed
// step dt: scale and limit, transform to the inertial frame, filter three channel pairs
// (surge/pitch, sway/roll, heave/yaw), adapt P by steepest descent on the cost (3)-(4), and
// form the outputs including the specific force at the pilot's head.
//
// Cost: O(1), no allocation; three sin/cos pairs per pass (the attitude's, shared by the
// outputs of one pass and the frame transformation of the next). set_params() is a copy and a
// scan of the weights.
#pragma once

#include <array>
#include <cstdint>

#include "motioncue/math/frames.hpp"
#include "motioncue/washout/params.hpp"

namespace motioncue::washout {

struct WashoutInput {
  Vec3 f_AA = Vec3(0, 0, -kGravity);  // m/s^2: body specific force at the cockpit reference point
  Vec3 w_AA = Vec3::Zero();           // rad/s: body rates p, q, r
};

// Integration states of one channel pair (translation axis c, its rotation axis). Doubles only:
// WashoutFilter::state_finite() sums the three pairs' states as one array.
struct ChannelState {
  double xi = 0;                  // heave pre-filter integrator (heave only)
  double S = 0, Sd = 0, Sdd = 0;  // m, m/s, m/s^2: inertial position of the SRP on this axis
  double bH = 0, bHd = 0;         // rad, rad/s: rotational high-pass output
  double chi = 0;                 // rad s: integral of bH (second-order yaw high-pass)
  double bL = 0, bLd = 0;         // rad, rad/s: tilt low-pass (surge/pitch, sway/roll)
  double bT = 0, bTd = 0;         // rad, rad/s: tilt after the tilt-rate limit
  std::array<double, 3> sig{}, sigd{}, sigdd{};  // dS/dP_i and its rates, i = 1..3
  double eta = 0, etad = 0, zeta = 0;            // d(bH)/dP4, its rate, its integral
  std::array<double, 4> d{};                     // P - P0: the adaptation, zero when G = 0
  std::array<double, 4> P{};                     // adaptive parameters in use
  std::array<double, 4> dJdP{};                  // gradient of J at the last pass
  double J = 0;                                  // cost at the last pass
};

struct WashoutOutput {
  Vec3 S = Vec3::Zero(), S_dot = Vec3::Zero(), S_ddot = Vec3::Zero();  // inertial, m, m/s, m/s^2
  Vec3 beta = Vec3::Zero(), beta_dot = Vec3::Zero();  // simulator Euler angles, rad, rad/s
  Vec3 w_S = Vec3::Zero(), w_S_dot = Vec3::Zero();    // simulator body rates, rad/s, rad/s^2
  Vec3 f_p = Vec3(0, 0, -kGravity);  // m/s^2: specific force at the pilot's head, S axes
  Vec3 a_c = Vec3::Zero();           // m/s^2: inertial acceleration input to the filters
  Vec3 beta_c_dot = Vec3::Zero();    // rad/s: Euler-rate input to the rotational filters
  std::array<std::array<double, 4>, kNumPairs> P{};  // adaptive parameters (x, y, z pairs)
  Vec3 J = Vec3::Zero();                             // cost of each pair
  // The washout's own limiters that acted in this pass (bits): the limit of the scaled specific
  // force increment (kLimitedForce), of the scaled angular rate (kLimitedRate), the tilt-rate
  // limit of (2d) (kLimitedTilt).
  std::uint8_t limited = 0;
};
inline constexpr std::uint8_t kLimitedForce = 1, kLimitedRate = 2, kLimitedTilt = 4;

class WashoutFilter {
 public:
  // pilot_head: the pilot's head from the SRP, simulator axes, m. return_rates: how fast a P
  // whose slope is zero returns to its reference (params.hpp).
  explicit WashoutFilter(const WashoutParams& params, const Vec3& pilot_head = Vec3::Zero(),
                         const ReturnRates& return_rates = schema_return_rates());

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
  // L_IS of output().beta, formed by the pass: the inverse kinematics of the cue path takes it
  // rather than computing the attitude's sines and cosines again.
  const RotationIS& rotation() const { return rot_; }
  const ChannelState& channel(Pair p) const { return ch_[static_cast<std::size_t>(p)]; }
  std::uint64_t rejected_steps() const { return rejected_; }
  std::uint64_t resets() const { return resets_; }

  // Back to neutral at rest, P = P0.
  void reset();

 private:
  template <std::size_t c>
  void step_channel(const Vec3& f1, double dt);
  template <CostOrder N, std::size_t c>
  void adapt(double dt);
  template <CostOrder N>
  void adapt_pairs(double dt);
  void form_outputs(double dt);
  bool state_finite() const;

  WashoutParams params_;
  Vec3 r_p_;
  alignas(16) std::array<ChannelState, kNumPairs> ch_{};  // 16: state_finite() sums it in pairs
  WashoutOutput out_;
  EulerTrig trig_{Vec3::Zero()};  // of out_.beta: formed at the end of a pass, used by the next
  RotationIS rot_{trig_};         // L_IS of trig_, shared the same way
  std::uint64_t rejected_ = 0;
  std::uint64_t resets_ = 0;
  ReturnRates return_rate_{};  // of P - P0 when G = 0, SI/s
  // Formed by set_params(): per pair, bit i set where W_i != 0 and where G_(i+1) != 0; the P
  // and P - P0 a pair of zero slopes holds once no deviation is left.
  std::array<std::uint16_t, kNumPairs> weights_{};
  std::array<std::uint8_t, kNumPairs> slopes_{};
  std::array<std::array<double, 4>, kNumPairs> held_P_{}, held_d_{};
  // A pair of zero weights and slopes whose held P is P0 itself (still_) has nothing to adapt
  // once it holds it (settled_, from its first pass after set_params() or reset()).
  std::array<bool, kNumPairs> still_{}, settled_{};
};

}  // namespace motioncue::washout
