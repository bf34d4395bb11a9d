#include "motioncue/washout/washout_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <utility>

#include "motioncue/washout/cost.hpp"

namespace motioncue::washout {

namespace {

constexpr std::size_t kX = 0, kY = 1, kZ = 2;

// Every component within [-m, m] (false for NaN too).
bool within(const Vec3& v, double m) {
  return std::abs(v[0]) <= m && std::abs(v[1]) <= m && std::abs(v[2]) <= m;
}

// The tilt x (rate v) following the tilt low-pass y (rate yd) within a rate limit r and an
// acceleration limit a: it closes the gap no faster than it can stop (sqrt(2 a |e|) relative to
// the target), and its rate changes by at most a dt a pass. Returns the new rate.
double accel_limited_step(double& x, double v, double y, double yd, double r, double a, double dt) {
  const double e = y - x;
  const double w = std::copysign(std::min(std::abs(e) / dt, std::sqrt(2 * a * std::abs(e))), e);
  const double v_des = std::clamp(yd + w, -r, r);
  const double v_new = v + std::clamp(v_des - v, -a * dt, a * dt);
  x += dt * v_new;
  return v_new;
}

// f(0), f(1), ... f(N - 1) with each index a compile-time constant: the short loops of a pass
// unrolled, so a term's weight test is one branch and its values stay in registers.
template <typename F, std::size_t... I>
inline void unrolled(F&& f, std::index_sequence<I...>) {
  (f(std::integral_constant<std::size_t, I>{}), ...);
}
template <std::size_t N, typename F>
inline void unrolled(F&& f) {
  unrolled(std::forward<F>(f), std::make_index_sequence<N>{});
}

// Bounds of P1..P4 (ALGORITHM.md, one pass): gains within [0, reference], P2 and P3 within
// their band around their references.
std::pair<std::array<double, 4>, std::array<double, 4>> bounds(const ChannelParams& k) {
  return {{0, k.band_lo * k.P0[1], k.band_lo * k.P0[2], 0},
          {k.P0[0], k.band_hi * k.P0[1], k.band_hi * k.P0[2], k.P0[3]}};
}

}  // namespace

WashoutFilter::WashoutFilter(const WashoutParams& params, const Vec3& pilot_head,
                             const ReturnRates& return_rates)
    : r_p_(pilot_head), return_rate_(return_rates) {
  set_params(params);
  reset();
}

void WashoutFilter::reset() {
  settled_ = {};
  ch_ = {};
  out_ = WashoutOutput{};
  trig_ = EulerTrig(out_.beta);
  rot_ = RotationIS(trig_);
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    ch_[c].P = params_.ch[c].P0;
    out_.P[c] = ch_[c].P;
  }
}

void WashoutFilter::set_params(const WashoutParams& params) {
  params_ = params;
  const auto nonzero = [](double v) { return v != 0; };
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    const ChannelParams& k = params_.ch[c];
    weights_[c] = 0;
    for (std::size_t i = 0; i < 10; ++i)
      if (nonzero(k.W[i])) weights_[c] |= static_cast<std::uint16_t>(1u << i);
    slopes_[c] = 0;
    for (std::size_t i = 0; i < 4; ++i)
      if (nonzero(k.G[i])) slopes_[c] |= static_cast<std::uint8_t>(1u << i);
    const auto [lo, hi] = bounds(k);
    for (std::size_t i = 0; i < 4; ++i) {
      held_P_[c][i] = std::clamp(k.P0[i] + 0.0, lo[i], hi[i]);  // as adapt() with d = +0
      held_d_[c][i] = held_P_[c][i] - k.P0[i];
    }
    const auto& hd = held_d_[c];
    still_[c] = weights_[c] == 0 && slopes_[c] == 0 && std::none_of(hd.begin(), hd.end(), nonzero);
    settled_[c] = false;
  }
}

template <CostOrder N>
void WashoutFilter::adapt_pairs(double dt) {
  adapt<N, kX>(dt);
  adapt<N, kY>(dt);
  adapt<N, kZ>(dt);
}

bool WashoutFilter::step(const WashoutInput& in, double dt) {
  if (!within(in.f_AA, kMaxSpecificForce) || !within(in.w_AA, kMaxRate) || !std::isfinite(dt) ||
      !(dt > 0)) {
    ++rejected_;
    return false;
  }

  // 1. Scale and limit the increment over level flight, not the whole vector, so no
  //    (1 - K) g stands in the heave channel.
  Vec3 f1, w1;
  out_.limited = 0;
  unrolled<3>([&](auto a) {
    const ChannelParams& tp = params_.ch[a];
    constexpr double rest = a == kZ ? -kGravity : 0.0;
    const double df = tp.K_t * (in.f_AA[a] - rest);
    f1[a] = rest + clamp_abs(df, tp.f_limit);
    constexpr std::size_t r = kRotationAxisOfPair[a];  // pair a's rotation
    const double dw = tp.K_r * in.w_AA[r];
    w1[r] = clamp_abs(dw, tp.w_limit);
    if (std::abs(df) > tp.f_limit) out_.limited |= kLimitedForce;
    if (std::abs(dw) > tp.w_limit) out_.limited |= kLimitedRate;
  });

  // 2. To the inertial frame with the attitude of the previous pass: a_c = L_IS f_1 + g_I
  //    (1a generalised), beta_c_dot = T_S omega_1 (1b generalised).
  out_.a_c = rot_ * f1 + Vec3(0, 0, kGravity);
  out_.beta_c_dot = euler_rates_from_body_rates(trig_, w1);

  // 3-5. Channel pairs, then adaptation with the states of this pass (a pair's adaptation
  //      reads only its own pair), each pair and the cost's order fixed at compile time.
  step_channel<kX>(f1, dt);
  step_channel<kY>(f1, dt);
  step_channel<kZ>(f1, dt);
  switch (params_.cost_order) {
    case CostOrder::kTwo:
      adapt_pairs<CostOrder::kTwo>(dt);
      break;
    case CostOrder::kFour:
      adapt_pairs<CostOrder::kFour>(dt);
      break;
    case CostOrder::kSix:
      adapt_pairs<CostOrder::kSix>(dt);
      break;
    case CostOrder::kPiecewiseLinear:
      adapt_pairs<CostOrder::kPiecewiseLinear>(dt);
      break;
  }
  form_outputs(dt);
  if (!state_finite()) {
    reset();
    ++resets_;
  }
  return true;
}

bool WashoutFilter::state_finite() const {
  // One sum: a NaN or an infinity anywhere makes it non-finite (as would finite values near
  // 1e308, of a filter long diverged). It holds every value of every pair's state and the
  // outputs that do not pass through them: the states two at a time (GCC's vector extension,
  // each lane the IEEE sum of its own values on any target) in two chains, half the
  // instructions of summing them one by one.
  using V2 = double __attribute__((vector_size(16)));
  static_assert(
      std::is_trivially_copyable_v<ChannelState> && sizeof(ChannelState) % (2 * sizeof(V2)) == 0,
      "ChannelState holds doubles only (each is summed), a multiple of four of them");
  constexpr std::size_t kPairs = sizeof(ch_) / sizeof(V2);
  const auto* p = static_cast<const unsigned char*>(__builtin_assume_aligned(ch_.data(), 16));
  V2 a = {}, b = {};
#pragma GCC unroll 64
  for (std::size_t i = 0; i < kPairs; i += 2) {
    V2 u, v;
    std::memcpy(&u, p + i * sizeof(V2), sizeof(V2));
    std::memcpy(&v, p + (i + 1) * sizeof(V2), sizeof(V2));
    a += u;
    b += v;
  }
  const V2 t = a + b;
  const double o = (out_.w_S[0] + out_.w_S[1]) + (out_.w_S[2] + out_.w_S_dot[0]) +
                   ((out_.w_S_dot[1] + out_.w_S_dot[2]) + (out_.f_p[0] + out_.f_p[1])) +
                   out_.f_p[2];
  return std::isfinite((t[0] + t[1]) + o);
}

template <std::size_t c>
void WashoutFilter::step_channel(const Vec3& f1, double dt) {
  const ChannelParams& k = params_.ch[c];
  ChannelState& s = ch_[c];
  constexpr std::size_t r = kRotationAxisOfPair[c];
  const auto& P = s.P;  // from the previous pass (step 5)

  // Translational high-pass (2a). Heave first passes a fixed first-order high-pass.
  double u = out_.a_c[c];
  if constexpr (c == kZ) {
    u = out_.a_c[kZ] - k.Kzb * s.xi;  // h = a_c^z - K_zb xi
    s.xi += dt * u;                   // xi_dot = h
  }
  // Sensitivity forcing [u, -S, -S_dot] uses the same (old) states as S_ddot below, so the
  // sensitivities are the exact derivatives of this discrete scheme with P held constant.
  const double forcing[3] = {u, -s.S, -s.Sd};
  s.Sdd = P[0] * u - P[1] * s.S - P[2] * s.Sd;  // (2a)
  s.Sd += dt * s.Sdd;                           // ABC: rate first,
  s.S += dt * s.Sd;                             // then position with the new rate
  unrolled<3>([&](auto i) {
    s.sigdd[i] = forcing[i] - P[1] * s.sig[i] - P[2] * s.sigd[i];
    s.sigd[i] += dt * s.sigdd[i];
    s.sig[i] += dt * s.sigd[i];
  });

  // Rotational high-pass (2c); second order for yaw through K4 (zero for roll and pitch).
  const double bcd = out_.beta_c_dot[r];
  s.bHd = P[3] * bcd - k.K3 * s.bH - k.K4 * s.chi;  // (2c)
  s.bH += dt * s.bHd;
  s.chi += dt * s.bH;
  s.etad = bcd - k.K3 * s.eta - k.K4 * s.zeta;  // d/dP4 of (2c)
  s.eta += dt * s.etad;
  s.zeta += dt * s.eta;

  // Tilt coordination (2b), fixed, with the tracking tilt-rate limit of eq. (5) (2d).
  if constexpr (c != kZ) {
    // Nose up for +x, roll left for +y: gravity then presses the pilot as acceleration would.
    const double target = c == kX ? k.K1 * f1[kX] / kGravity : -k.K1 * f1[kY] / kGravity;
    const double bLdd = target - k.K1 * s.bL - k.K2 * s.bLd;  // (2b)
    s.bLd += dt * bLdd;
    s.bL += dt * s.bLd;
    if (k.tilt_accel_limit > 0)  // the project's smooth alternative: rate and acceleration
      s.bTd =
          accel_limited_step(s.bT, s.bTd, s.bL, s.bLd, k.tilt_rate_limit, k.tilt_accel_limit, dt);
    else
      s.bTd = rate_limit_step(s.bT, s.bL, k.tilt_rate_limit, dt);  // LIM in (2d)
    if (std::abs(s.bTd) >= k.tilt_rate_limit) out_.limited |= kLimitedTilt;
  }

  out_.beta[r] = s.bT + s.bH;  // (2d)
  out_.beta_dot[r] = s.bTd + s.bHd;
}

template <CostOrder N, std::size_t c>
void WashoutFilter::adapt(double dt) {
  if (settled_[c]) return;  // a classical pair: P, J and the gradient are what they were
  const ChannelParams& k = params_.ch[c];
  ChannelState& s = ch_[c];
  constexpr std::size_t r = kRotationAxisOfPair[c];

  double J = 0;
  if (weights_[c] != 0) {
    // Errors of the pair from the states of this pass (ALGORITHM.md step 4).
    std::array<double, 10> e;
    e[0] = out_.a_c[c] - s.Sdd;                    // a_ref - S_ddot
    e[1] = out_.beta_c_dot[r] - out_.beta_dot[r];  // rate error
    e[2] = s.Sd;
    e[3] = s.S;
    e[4] = out_.beta_dot[r];
    e[5] = out_.beta[r];
    unrolled<4>([&](auto i) { e[6 + i] = s.P[i] - k.P0[i]; });

    // A term of zero weight adds +0 to J and a zero to each slope sum, which leaves every sum as
    // it was (but for the sign of an all-zero gradient, and a step of G times a zero moves no d):
    // it is skipped, so a classical set (every W zero) pays for no cost at all. step_channel()
    // integrates the sensitivities whatever the weights: a live switch to G != 0 adapts from
    // exact ones (Adaptive.ASwitchFromTheClassicalSetAdaptsFromExactSensitivities).
    std::array<double, 10> cp{};  // W_k c'(e_k)
    unrolled<10>([&](auto i) {
      if (!(weights_[c] & (1u << i))) return;
      const CostTerm t = cost_term<N>(e[i]);
      J += k.W[i] * t.value;  // (3)
      cp[i] = k.W[i] * t.slope;
    });
    unrolled<3>([&](auto i) {
      s.dJdP[i] = -cp[0] * s.sigdd[i] + cp[2] * s.sigd[i] + cp[3] * s.sig[i] + cp[6 + i];
    });
    s.dJdP[3] = -cp[1] * s.etad + cp[4] * s.etad + cp[5] * s.eta + cp[9];
  } else {
    s.dJdP = {};
  }
  s.J = J;

  // A pair without adaptation (every G zero) and no deviation left holds P = P0 limited by its
  // bounds, formed once by set_params() with the very operations below.
  if (slopes_[c] == 0 && s.d[0] == 0 && s.d[1] == 0 && s.d[2] == 0 && s.d[3] == 0) {
    s.P = held_P_[c];
    s.d = held_d_[c];
    out_.P[c] = held_P_[c];
    out_.J[c] = J;
    settled_[c] = still_[c];  // then the next passes would write the same values again
    return;
  }

  // Steepest descent (4) on the deviation from the reference, then the limiting blocks.
  // With G_i = 0 the deviation returns to zero through the eq. (5) limiter at the rate declared
  // for P_i0: a set switched live to G = 0 becomes the classical filter again, and one that
  // starts at G = 0 holds P_i = P_i0 bit for bit (nothing is added to a zero deviation).
  const auto [lo, hi] = bounds(k);
  unrolled<4>([&](auto i) {
    if (slopes_[c] & (1u << i)) {
      s.d[i] -= dt * k.G[i] * s.dJdP[i];  // (4)
    } else if (s.d[i] != 0) {
      rate_limit_step(s.d[i], 0.0, return_rate_[c][i], dt);  // (5)
    }
    const double P = std::clamp(k.P0[i] + s.d[i], lo[i], hi[i]);
    s.P[i] = P;
    s.d[i] = P - k.P0[i];
    out_.P[c][i] = P;  // element by element: a copy of the array would wait on these stores
  });
  out_.J[c] = J;
}

void WashoutFilter::form_outputs(double dt) {
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    out_.S[c] = ch_[c].S;
    out_.S_dot[c] = ch_[c].Sd;
    out_.S_ddot[c] = ch_[c].Sdd;
  }
  trig_ = EulerTrig(out_.beta);
  rot_ = RotationIS(trig_);
  const Vec3 w = body_rates_from_euler_rates(trig_, out_.beta_dot);
  const Vec3 wd = (w - out_.w_S) / dt;  // backward difference: the filter has no beta_ddot
  out_.w_S_dot = wd;
  out_.w_S = w;
  // Specific force at the pilot's head, simulator axes (ALGORITHM.md step 6):
  // f_p = L_IS^T (S_ddot - g) + w_dot x r_p + w x (w x r_p), written out element by element in
  // the order of the vector expression, from the channel states rather than read back from out_.
  const Vec3 a = rot_.transpose_times(Vec3(ch_[kX].Sdd, ch_[kY].Sdd, ch_[kZ].Sdd - kGravity));
  const Vec3& r = r_p_;
  const double wr0 = w[1] * r[2] - w[2] * r[1], wr1 = w[2] * r[0] - w[0] * r[2],
               wr2 = w[0] * r[1] - w[1] * r[0];  // w x r_p
  out_.f_p = Vec3(a[0] + (wd[1] * r[2] - wd[2] * r[1]) + (w[1] * wr2 - w[2] * wr1),
                  a[1] + (wd[2] * r[0] - wd[0] * r[2]) + (w[2] * wr0 - w[0] * wr2),
                  a[2] + (wd[0] * r[1] - wd[1] * r[0]) + (w[0] * wr1 - w[1] * wr0));
}

}  // namespace motioncue::washout
