#include "motioncue/offline/omct.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "motioncue/math/frames.hpp"
#include "motioncue/platform/actuator_transform.hpp"
#include "motioncue/platform/head_cues.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::offline {

namespace {

using cd = std::complex<double>;

// Outputs: 0..2 body rate p, q, r; 3..5 specific force x, y, z.
constexpr std::array<OmctTest, 10> kTests{{
    {1, "pitch", "pitch rate", "pitch rate", 1, 1},
    {2, "roll", "roll rate", "roll rate", 0, 0},
    {3, "yaw", "yaw rate", "yaw rate", 2, 2},
    {4, "surge", "surge specific force", "surge specific force", 3, 3},
    {5, "sway", "sway specific force", "sway specific force", 4, 4},
    {6, "heave", "heave specific force", "heave specific force", 5, 5},
    {7, "pitch-surge", "pitch rate", "surge specific force", 1, 3},
    {8, "roll-sway", "roll rate", "sway specific force", 0, 4},
    {9, "surge-pitch", "surge specific force", "pitch rate", 3, 1},
    {10, "sway-roll", "sway specific force", "roll rate", 4, 0},
}};

double smoothstep5(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 + u * (-15 + 6 * u));
}

// Least-squares fit of y = m + C cos(wt) + S sin(wt) over samples [from, to): the phasor S + iC
// (y = A sin(wt + phi) gives A e^{i phi}), and the rms of what the fit leaves.
struct Fit {
  cd phasor;
  double residual_rms = 0;
};
Fit fit(const std::vector<double>& t, const std::vector<double>& y, std::size_t from,
        std::size_t to, double w) {
  double a[3][3] = {}, b[3] = {};
  for (std::size_t k = from; k < to; ++k) {
    const double basis[3] = {1, std::cos(w * t[k]), std::sin(w * t[k])};
    for (int i = 0; i < 3; ++i) {
      b[i] += basis[i] * y[k];
      for (int j = 0; j < 3; ++j) a[i][j] += basis[i] * basis[j];
    }
  }
  // Gaussian elimination with partial pivoting on the 3 x 3 normal equations.
  int idx[3] = {0, 1, 2};
  for (int c = 0; c < 3; ++c) {
    int p = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::abs(a[idx[r]][c]) > std::abs(a[idx[p]][c])) p = r;
    std::swap(idx[c], idx[p]);
    for (int r = c + 1; r < 3; ++r) {
      const double f = a[idx[r]][c] / a[idx[c]][c];
      for (int j = c; j < 3; ++j) a[idx[r]][j] -= f * a[idx[c]][j];
      b[idx[r]] -= f * b[idx[c]];
    }
  }
  double x[3];
  for (int c = 2; c >= 0; --c) {
    double s = b[idx[c]];
    for (int j = c + 1; j < 3; ++j) s -= a[idx[c]][j] * x[j];
    x[c] = s / a[idx[c]][c];
  }
  double ss = 0;
  for (std::size_t k = from; k < to; ++k) {
    const double e = y[k] - (x[0] + x[1] * std::cos(w * t[k]) + x[2] * std::sin(w * t[k]));
    ss += e * e;
  }
  return {cd(x[2], x[1]), std::sqrt(ss / static_cast<double>(std::max<std::size_t>(to - from, 1)))};
}

double phase_deg(cd z) {
  return std::arg(z) * 180.0 / kPi;
}

}  // namespace

const std::array<OmctTest, 10>& omct_tests() {
  return kTests;
}

const char* omct_run_name(int run) {
  static const char* names[6] = {"roll", "pitch", "yaw", "surge", "sway", "heave"};
  return run >= 0 && run < 6 ? names[run] : "?";
}

std::array<double, 12> omct_frequencies() {
  std::array<double, 12> f{};
  for (int k = -5; k <= 6; ++k) f[static_cast<std::size_t>(k + 5)] = std::pow(10.0, k / 5.0);
  return f;
}

std::vector<OmctPoint> omct_run(const washout::WashoutParams& params,
                                const platform::Geometry& geometry, int run, double omega,
                                double amplitude, const OmctOptions& options) {
  const double dt = 1.0 / options.rate_hz;
  const int sub = options.washout_only ? 1 : std::max(1, options.servo_per_sample);
  const double h = dt / sub;  // the output's sampling step
  const double period = 2 * kPi / omega;
  const double fade = std::clamp(period, 2.0, 10.0);
  const double settle = std::max(2 * period, 15.0);
  // Whole cycles measured, an even number (two halves for the steadiness check), at least 4 s.
  int cycles = std::max(2, static_cast<int>(std::ceil(4.0 / period)));
  cycles += cycles % 2;
  const double t0 = fade + settle, t1 = t0 + cycles * period;

  washout::WashoutFilter wf(params, geometry.pilot_head);
  platform::ActuatorTransform act(geometry);
  platform::SimulatedDriver drv(geometry, geometry.neutral);
  platform::MotionBase base(geometry, drv);
  platform::ForwardKinematics fk(geometry);
  if (!options.washout_only) base.engage();

  const bool rotation = run < 3;
  const int axis = rotation ? run : run - 3;
  Vec3 att_A = Vec3::Zero();  // the aircraft's attitude (rotation runs), rad
  bool limited = false;
  std::uint64_t brake_overrides = 0;
  // Recorded over [t0 - h, t1 + h]: time, the reference of each output kind, and the pose (or
  // the washout's outputs).
  std::vector<double> ts, u_in, att_in;
  std::vector<Vec3> S_rec, b_rec, w_rec, f_rec;
  double t_cmd = 0;  // the command stream's sample time (runs from the pre-roll on)

  // One pass of the chain on the aircraft sample of time t_in. The washout's output is of that
  // sample's time; each base tick after it ends h later. With each recorded sample, the input's
  // value at that time (u) and the aircraft's attitude about the run's axis (att).
  const auto pass = [&](const washout::WashoutInput& in, bool record_from, double t_in, double u,
                        double att) {
    wf.step(in, dt);
    t_cmd += dt;
    const washout::WashoutOutput& o = wf.output();
    const auto input_at = [&](double t) {
      return amplitude * smoothstep5(t / fade) * std::sin(omega * t);
    };
    if (options.washout_only) {
      if (record_from) {
        ts.push_back(t_in);
        u_in.push_back(u);
        att_in.push_back(att);
        w_rec.push_back(o.w_S);
        f_rec.push_back(o.f_p);
      }
      return;
    }
    const platform::ActuatorOutput& a = act.step({o.S, o.beta}, dt);
    if (record_from && a.command.limited() != 0) limited = true;
    base.command({a.command.length, t_cmd, a.command.fault, 1});
    for (int i = 0; i < sub; ++i) {
      base.step(h);
      if (record_from) {
        const platform::ForwardResult r = fk.solve(base.status().feedback.length);
        const double tk = t_in + (i + 1) * h;
        ts.push_back(tk);
        u_in.push_back(input_at(tk));
        att_in.push_back(att + u * (tk - t_in));
        S_rec.push_back(r.pose.S);
        b_rec.push_back(r.pose.beta);
      }
    }
  };

  // Pre-roll: the base engaged and following at rest, its commands faded in.
  if (!options.washout_only) {
    washout::WashoutInput rest;
    const double until = geometry.profile.engage_fade + 1.5;
    for (double t = 0; t < 30 && !(base.status().mode == platform::Mode::kEngaged && t > until);
         t += dt)
      pass(rest, false, 0, 0, 0);
  }
  const long n = static_cast<long>(std::ceil((t1 + 2 * dt) / dt));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double env = smoothstep5(t / fade);
    const double u = amplitude * env * std::sin(omega * t);
    washout::WashoutInput in;
    if (rotation) {
      in.w_AA[axis] = u;
      const EulerTrig tr(att_A);
      in.f_AA = rotation_is(tr).transpose() * Vec3(0, 0, -kGravity);  // gravity, body axes
    } else {
      in.f_AA[axis] += u;
    }
    const bool record = t >= t0 - 2 * dt && t <= t1 + 2 * dt;
    // The washout's own limits at this input: the scaled increment or rate past its limit, or
    // the tilt rate at its limit.
    if (record) {
      const Vec3 df = in.f_AA - Vec3(0, 0, -kGravity);
      for (std::size_t c = 0; c < washout::kNumPairs; ++c) {
        const washout::ChannelParams& p = params.ch[c];
        if (std::abs(p.K_t * df[static_cast<Eigen::Index>(c)]) > p.f_limit) limited = true;
        const auto r = static_cast<Eigen::Index>(washout::kRotationAxisOfPair[c]);
        if (std::abs(p.K_r * in.w_AA[r]) > p.w_limit) limited = true;
        if (c < 2 && std::abs(wf.channel(static_cast<washout::Pair>(c)).bTd) >=
                         p.tilt_rate_limit * (1 - 1e-9))
          limited = true;
      }
    }
    const std::uint64_t before = base.status().brake_overrides;
    pass(in, record, t, u, att_A[axis]);
    if (record) brake_overrides += base.status().brake_overrides - before;
    if (rotation) att_A[axis] += u * dt;  // one axis from level: Euler rate = body rate
  }
  if (brake_overrides > 0) limited = true;

  // The outputs at the pilot's head, sample by sample (the first and last only feed the
  // derivatives of their neighbours).
  const std::size_t N = ts.size();
  std::vector<std::array<double, 6>> out(N);
  if (options.washout_only) {
    for (std::size_t k = 0; k < N; ++k)
      for (int i = 0; i < 3; ++i) {
        out[k][static_cast<std::size_t>(i)] = w_rec[k][i];
        out[k][static_cast<std::size_t>(3 + i)] = f_rec[k][i];
      }
  } else {
    for (std::size_t k = 1; k + 1 < N; ++k) {  // the station's derivation of the achieved cues
      const platform::HeadCues c =
          platform::head_cues({S_rec[k - 1], b_rec[k - 1]}, {S_rec[k], b_rec[k]},
                              {S_rec[k + 1], b_rec[k + 1]}, h, h, geometry.pilot_head);
      for (int i = 0; i < 3; ++i) {
        out[k][static_cast<std::size_t>(i)] = c.w[i];
        out[k][static_cast<std::size_t>(3 + i)] = c.f[i];
      }
    }
  }

  // The measured window [t0, t1): whole cycles, and its two halves.
  std::size_t from = 0, to = N;
  while (from < N && ts[from] < t0) ++from;
  while (to > from && ts[to - 1] >= t1) --to;
  const std::size_t mid = from + (to - from) / 2;

  std::vector<OmctPoint> points;
  for (const OmctTest& test : kTests) {
    if (test.run != run) continue;
    // The reference the gain is taken against (see omct.hpp).
    std::vector<double> ref(N), y(N);
    for (std::size_t k = 0; k < N; ++k) {
      y[k] = out[k][static_cast<std::size_t>(test.out_axis)];
      const bool cross = test.number >= 7;
      if (!cross) {
        ref[k] = u_in[k];
      } else if (test.number == 7) {
        ref[k] = kGravity * std::sin(att_in[k]);
      } else if (test.number == 8) {
        ref[k] = -kGravity * std::sin(att_in[k]);
      } else {  // 9, 10: the rate of the attitude whose gravity gives this specific force
        const double sign = test.number == 9 ? 1.0 : -1.0;
        ref[k] = sign * amplitude / kGravity * omega * std::cos(omega * ts[k]);
      }
    }
    const Fit fy = fit(ts, y, from, to, omega), fr = fit(ts, ref, from, to, omega);
    const Fit y1 = fit(ts, y, from, mid, omega), r1 = fit(ts, ref, from, mid, omega);
    const Fit y2 = fit(ts, y, mid, to, omega), r2 = fit(ts, ref, mid, to, omega);
    const cd H = fy.phasor / fr.phasor, H1 = y1.phasor / r1.phasor, H2 = y2.phasor / r2.phasor;
    OmctPoint p;
    p.test = test.number;
    p.frequency = omega;
    p.gain = std::abs(H);
    p.phase_deg = phase_deg(H);
    p.steady =
        std::abs(std::abs(H1) / std::abs(H2) - 1) <= 0.01 && std::abs(phase_deg(H1 / H2)) <= 1.0;
    const double amp = std::abs(fy.phasor);
    p.distortion = amp > 0 ? fy.residual_rms / (amp / std::sqrt(2.0)) : 0;
    p.limited = limited;
    points.push_back(p);
  }
  return points;
}

}  // namespace motioncue::offline
