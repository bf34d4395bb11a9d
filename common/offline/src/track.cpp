#include "motioncue/offline/track.hpp"

#include <cmath>
#include <stdexcept>

namespace motioncue::offline {

Track resample(const Track& in, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("rate must be > 0");
  Track out;
  out.dt = 1.0 / rate_hz;
  out.has_flags = in.has_flags;
  if (in.samples.empty()) return out;
  const double t0 = in.samples.front().t, t1 = in.samples.back().t;
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / out.dt + 1e-9)) + 1;
  out.samples.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * out.dt;
    const double x = (t - t0) / in.dt;
    auto i = static_cast<std::size_t>(std::floor(x));
    if (i >= in.samples.size() - 1) i = in.samples.size() - 2;
    const double a = x - static_cast<double>(i);
    const AircraftSample& s0 = in.samples[i];
    const AircraftSample& s1 = in.samples[i + 1];
    AircraftSample s = a < 1.0 ? s0 : s1;  // flags: the earlier sample's
    s.t = t;
    s.f = s0.f + a * (s1.f - s0.f);
    s.w = s0.w + a * (s1.w - s0.w);
    s.turbulence = s0.turbulence + a * (s1.turbulence - s0.turbulence);
    out.samples.push_back(s);
  }
  return out;
}

namespace {

constexpr double kPulseAccel = 2.0;                  // m/s^2
constexpr double kRollAmplitude = 10.0 * kDegToRad;  // rad
constexpr double kRollOmega = 2.0 * kPi / 4.0;       // rad/s (4 s period)
constexpr double kRollCycles = 3.0;
constexpr double kYawRate = 5.0 * kDegToRad;  // rad/s
constexpr double kYawRampTime = 2.0;          // s

// +A on [1, 3) s, -A on [3, 5) s, 0 elsewhere.
double double_pulse(double t) {
  if (t >= 1.0 && t < 3.0) return kPulseAccel;
  if (t >= 3.0 && t < 5.0) return -kPulseAccel;
  return 0.0;
}

AircraftSample at(const std::string& name, double t) {
  AircraftSample s;
  s.t = t;
  if (name == "long-double-pulse") {
    s.f[0] = double_pulse(t);
  } else if (name == "vert-double-pulse") {
    s.f[2] = -kGravity - double_pulse(t);  // up first: upward acceleration is -z
  } else if (name == "uncoordinated-roll") {
    const double tau = t - 1.0, end = kRollCycles * 2.0 * kPi / kRollOmega;
    if (tau >= 0 && tau < end) {
      const double phi = kRollAmplitude * std::sin(kRollOmega * tau);
      s.w[0] = kRollAmplitude * kRollOmega * std::cos(kRollOmega * tau);
      s.f[1] = -kGravity * std::sin(phi);  // no turn, no sideslip correction: gravity only
      s.f[2] = -kGravity * std::cos(phi);
    }
  } else if (name == "yaw-ramp") {
    const double x = (t - 1.0) / kYawRampTime;
    s.w[2] = kYawRate * (x <= 0 ? 0.0 : (x >= 1 ? 1.0 : x));
  }
  return s;
}

}  // namespace

const std::vector<ScenarioInfo>& builtin_scenarios() {
  static const std::vector<ScenarioInfo> list{
      {"long-double-pulse", 20.0, "fx = +2 m/s^2 on [1,3) s, -2 m/s^2 on [3,5) s, else 0; fz = -g"},
      {"vert-double-pulse", 20.0, "fz = -g - 2 m/s^2 on [1,3) s, -g + 2 m/s^2 on [3,5) s, else -g"},
      {"uncoordinated-roll", 20.0,
       "phi_A = 10 deg sin(2 pi (t-1)/4 s) for 3 cycles from t = 1 s; p = dphi_A/dt; "
       "fy = -g sin phi_A, fz = -g cos phi_A"},
      {"yaw-ramp", 30.0, "r ramps from 0 at t = 1 s to 5 deg/s at t = 3 s and stays; fz = -g"},
  };
  return list;
}

Track make_scenario(const std::string& name, double rate_hz) {
  double duration = 0;
  for (const auto& s : builtin_scenarios())
    if (s.name == name) duration = s.duration_s;
  if (duration == 0) throw std::invalid_argument("unknown scenario '" + name + "'");
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("rate must be > 0");
  Track tr;
  tr.dt = 1.0 / rate_hz;
  const auto n = static_cast<std::size_t>(std::llround(duration * rate_hz)) + 1;
  tr.samples.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    tr.samples.push_back(at(name, static_cast<double>(k) * tr.dt));
  return tr;
}

Track with_intensity(const Track& in, double k) {
  Track out = in;
  const Vec3 rest(0, 0, -kGravity);
  for (AircraftSample& s : out.samples) {
    s.f = rest + k * (s.f - rest);
    s.w *= k;
  }
  return out;
}

}  // namespace motioncue::offline
