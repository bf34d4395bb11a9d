#include "reference_washout.hpp"

#include <algorithm>
#include <cmath>

#include "motioncue/washout/param_schema.hpp"

namespace motioncue::reference {

using washout::ParamSchema;
using washout::ParamSpec;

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

}  // namespace

ReferenceWashout::ReferenceWashout(const WashoutParams& params, const Vec3& pilot_head)
    : params_(params), r_p_(pilot_head) {
  // A P whose slope is zero returns to its reference at the rate declared for that reference.
  const ParamSchema& schema = ParamSchema::instance();
  for (std::size_t c = 0; c < kNumPairs; ++c)
    for (std::size_t i = 0; i < 4; ++i) {
      const ParamSpec* s = schema.find(ParamSchema::groups()[c], "P" + std::to_string(i + 1) + "0");
      return_rate_[c][i] = s->rate_limit * s->to_si;
    }
  reset();
}

void ReferenceWashout::reset() {
  ch_ = {};
  out_ = WashoutOutput{};
  trig_ = EulerTrig(out_.beta);
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    ch_[c].P = params_.ch[c].P0;
    out_.P[c] = ch_[c].P;
  }
}

void ReferenceWashout::set_params(const WashoutParams& params) {
  params_ = params;
}

bool ReferenceWashout::step(const WashoutInput& in, double dt) {
  if (!within(in.f_AA, kMaxSpecificForce) || !within(in.w_AA, kMaxRate) || !std::isfinite(dt) ||
      !(dt > 0)) {
    ++rejected_;
    return false;
  }

  // 1. Scale and limit the increment over level flight, not the whole vector, so no
  //    (1 - K) g stands in the heave channel.
  Vec3 f1, w1;
  for (std::size_t a = 0; a < 3; ++a) {
    const ChannelParams& tp = params_.ch[a];
    const double rest = a == kZ ? -kGravity : 0.0;
    f1[a] = rest + clamp_abs(tp.K_t * (in.f_AA[a] - rest), tp.f_limit);
  }
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    const std::size_t r = kRotationAxisOfPair[c];
    w1[r] = clamp_abs(params_.ch[c].K_r * in.w_AA[r], params_.ch[c].w_limit);
  }

  // 2. To the inertial frame with the attitude of the previous pass: a_c = L_IS f_1 + g_I
  //    (1a generalised), beta_c_dot = T_S omega_1 (1b generalised).
  out_.a_c = rotation_is(trig_) * f1 + Vec3(0, 0, kGravity);
  out_.beta_c_dot = euler_rates_from_body_rates(trig_, w1);

  // 3-5. Channel pairs, then adaptation with the states of this pass.
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    step_channel(c, f1, dt);
    adapt(c, dt);
  }
  form_outputs(dt);
  if (!state_finite()) {
    reset();
    ++resets_;
  }
  return true;
}

bool ReferenceWashout::state_finite() const {
  // One sum: a NaN or an infinity anywhere makes it non-finite. Every state reaches the outputs,
  // the cost or the gradient within the pass (the sensitivities through dJ/dP).
  double sum = 0;
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    const ChannelState& s = ch_[c];
    sum += s.xi + s.S + s.Sd + s.bH + s.bHd + s.chi + s.bL + s.bLd + s.bT + s.J;
    for (std::size_t i = 0; i < 4; ++i) sum += s.P[i] + s.dJdP[i];
    for (std::size_t i = 0; i < 3; ++i) sum += s.sig[i] + s.sigd[i];
    sum += s.eta + s.zeta;
  }
  return std::isfinite(sum + out_.w_S.sum() + out_.w_S_dot.sum() + out_.f_p.sum());
}

void ReferenceWashout::step_channel(std::size_t c, const Vec3& f1, double dt) {
  const ChannelParams& k = params_.ch[c];
  ChannelState& s = ch_[c];
  const std::size_t r = kRotationAxisOfPair[c];
  const auto& P = s.P;  // from the previous pass (step 5)

  // Translational high-pass (2a). Heave first passes a fixed first-order high-pass.
  double u = out_.a_c[c];
  if (c == kZ) {
    u = out_.a_c[kZ] - k.Kzb * s.xi;  // h = a_c^z - K_zb xi
    s.xi += dt * u;                   // xi_dot = h
  }
  // Sensitivity forcing [u, -S, -S_dot] uses the same (old) states as S_ddot below, so the
  // sensitivities are the exact derivatives of this discrete scheme with P held constant.
  const double forcing[3] = {u, -s.S, -s.Sd};
  s.Sdd = P[0] * u - P[1] * s.S - P[2] * s.Sd;  // (2a)
  s.Sd += dt * s.Sdd;                           // ABC: rate first,
  s.S += dt * s.Sd;                             // then position with the new rate
  for (std::size_t i = 0; i < 3; ++i) {
    s.sigdd[i] = forcing[i] - P[1] * s.sig[i] - P[2] * s.sigd[i];
    s.sigd[i] += dt * s.sigdd[i];
    s.sig[i] += dt * s.sigd[i];
  }

  // Rotational high-pass (2c); second order for yaw through K4 (zero for roll and pitch).
  const double bcd = out_.beta_c_dot[r];
  s.bHd = P[3] * bcd - k.K3 * s.bH - k.K4 * s.chi;  // (2c)
  s.bH += dt * s.bHd;
  s.chi += dt * s.bH;
  s.etad = bcd - k.K3 * s.eta - k.K4 * s.zeta;  // d/dP4 of (2c)
  s.eta += dt * s.etad;
  s.zeta += dt * s.eta;

  // Tilt coordination (2b), fixed, with the tracking tilt-rate limit of eq. (5) (2d).
  if (c != kZ) {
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
  }

  out_.beta[r] = s.bT + s.bH;  // (2d)
  out_.beta_dot[r] = s.bTd + s.bHd;
}

void ReferenceWashout::adapt(std::size_t c, double dt) {
  const ChannelParams& k = params_.ch[c];
  ChannelState& s = ch_[c];
  const std::size_t r = kRotationAxisOfPair[c];
  const CostOrder N = params_.cost_order;

  // Errors of the pair from the states of this pass (ALGORITHM.md step 4).
  std::array<double, 10> e;
  e[0] = out_.a_c[c] - s.Sdd;                    // a_ref - S_ddot
  e[1] = out_.beta_c_dot[r] - out_.beta_dot[r];  // rate error
  e[2] = s.Sd;
  e[3] = s.S;
  e[4] = out_.beta_dot[r];
  e[5] = out_.beta[r];
  for (std::size_t i = 0; i < 4; ++i) e[6 + i] = s.P[i] - k.P0[i];

  std::array<double, 10> cp;  // W_k c'(e_k)
  double J = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    J += k.W[i] * cost_value(N, e[i]);  // (3)
    cp[i] = k.W[i] * cost_slope(N, e[i]);
  }
  s.J = J;
  for (std::size_t i = 0; i < 3; ++i)
    s.dJdP[i] = -cp[0] * s.sigdd[i] + cp[2] * s.sigd[i] + cp[3] * s.sig[i] + cp[6 + i];
  s.dJdP[3] = -cp[1] * s.etad + cp[4] * s.etad + cp[5] * s.eta + cp[9];

  // Steepest descent (4) on the deviation from the reference, then the limiting blocks.
  // With G_i = 0 the deviation returns to zero through the eq. (5) limiter at the rate declared
  // for P_i0: a set switched live to G = 0 becomes the classical filter again, and one that
  // starts at G = 0 holds P_i = P_i0 bit for bit (nothing is added to a zero deviation).
  const double lo[4] = {0, k.band_lo * k.P0[1], k.band_lo * k.P0[2], 0};
  const double hi[4] = {k.P0[0], k.band_hi * k.P0[1], k.band_hi * k.P0[2], k.P0[3]};
  for (std::size_t i = 0; i < 4; ++i) {
    if (k.G[i] != 0) {
      s.d[i] -= dt * k.G[i] * s.dJdP[i];  // (4)
    } else if (s.d[i] != 0) {
      rate_limit_step(s.d[i], 0.0, return_rate_[c][i], dt);  // (5)
    }
    s.P[i] = std::clamp(k.P0[i] + s.d[i], lo[i], hi[i]);
    s.d[i] = s.P[i] - k.P0[i];
  }
  out_.P[c] = s.P;
  out_.J[c] = J;
}

void ReferenceWashout::form_outputs(double dt) {
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    out_.S[c] = ch_[c].S;
    out_.S_dot[c] = ch_[c].Sd;
    out_.S_ddot[c] = ch_[c].Sdd;
  }
  trig_ = EulerTrig(out_.beta);
  const Vec3 w = body_rates_from_euler_rates(trig_, out_.beta_dot);
  out_.w_S_dot = (w - out_.w_S) / dt;  // backward difference: the filter has no beta_ddot
  out_.w_S = w;
  // Specific force at the pilot's head, simulator axes (ALGORITHM.md step 6).
  out_.f_p = rotation_is(trig_).transpose() * (out_.S_ddot - Vec3(0, 0, kGravity)) +
             out_.w_S_dot.cross(r_p_) + w.cross(w.cross(r_p_));
}

}  // namespace motioncue::reference
