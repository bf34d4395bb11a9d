#include "motioncue/offline/flight_scenarios.hpp"

#include <cmath>
#include <random>

namespace motioncue::offline {

namespace {

std::size_t samples_for(double duration, double rate) {
  return static_cast<std::size_t>(std::llround(duration * rate)) + 1;
}

// Smooth 0 -> 1 over [t0, t0 + T] (quintic smoothstep), for manoeuvre shapes.
double smooth(double t, double t0, double T) {
  const double u = std::clamp((t - t0) / T, 0.0, 1.0);
  return u * u * u * (10 + u * (-15 + 6 * u));
}
double smooth_rate(double t, double t0, double T) {
  const double u = (t - t0) / T;
  if (u <= 0 || u >= 1) return 0;
  return 30 * u * u * (1 - u) * (1 - u) / T;
}

// Specific force and body rates of a coordinated turn at bank phi, bank rate phid, speed V.
void coordinated(double phi, double phid, double V, AircraftSample& s) {
  const double psid = kGravity * std::tan(phi) / V;  // turn rate
  s.w = Vec3(phid, psid * std::sin(phi), psid * std::cos(phi));
  s.f = Vec3(0, 0, -kGravity / std::cos(phi));  // load factor 1/cos(phi), no side force
}

}  // namespace

FlightTrack with_still_info(Track t) {
  FlightTrack f;
  f.info.assign(t.samples.size(), InfoSample{});
  f.track = std::move(t);
  return f;
}

FlightTrack make_manoeuvre(const ManoeuvreSpec& m, double duration, double rate) {
  FlightTrack out;
  out.track.dt = 1.0 / rate;
  const std::size_t n = samples_for(duration, rate);
  const double roll_T = 1.875 * m.bank / m.roll_rate;  // smoothstep peak rate = roll_rate
  double heading = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * out.track.dt;
    AircraftSample s;
    s.t = t;
    InfoSample info;
    info.airspeed = m.airspeed;
    info.altitude = 1000;
    if (m.kind == "turn-entries") {
      // Wings level 2 s; then +bank, -bank, +bank, each held 8 s; back to level at the end.
      const double T = roll_T, hold = 8;
      double phi = 0, phid = 0;
      const double starts[4] = {2, 2 + T + hold, 2 + 2 * (T + hold), 2 + 3 * (T + hold)};
      const double to[4] = {m.bank, -m.bank, m.bank, 0};
      double from = 0;
      for (int i = 0; i < 4; ++i) {
        if (t >= starts[i]) {
          phi = from + (to[i] - from) * smooth(t, starts[i], i == 0 || i == 3 ? T : 2 * T);
          phid = (to[i] - from) * smooth_rate(t, starts[i], i == 0 || i == 3 ? T : 2 * T);
        }
        from = to[i];
      }
      coordinated(phi, phid, m.airspeed, s);
      heading += out.track.dt * kGravity * std::tan(phi) / m.airspeed;
      info.attitude = Vec3(phi, 0, heading);
    } else {  // pushover-pullup: load factor 1 - d, then 1 + d, smoothly, 4 s each
      const double d = m.load_delta;
      const double n_load =
          1 - d * (smooth(t, 2, 2) - smooth(t, 6, 2)) + d * (smooth(t, 10, 2) - smooth(t, 14, 2));
      s.f = Vec3(0, 0, -kGravity * n_load);
      s.w = Vec3(0, kGravity * (n_load - 1) / m.airspeed, 0);  // flight-path curvature
      info.attitude = Vec3(0, 0, 0);
    }
    out.track.samples.push_back(s);
    out.info.push_back(info);
  }
  return out;
}

std::vector<Vec3> dryden_gusts(const TurbulenceSpec& s, std::size_t n, double dt) {
  // MIL-F-8785C low altitude (lengths in feet in the standard, here converted): L_w = h,
  // L_u = L_v = h / (0.177 + 0.000823 h)^1.2; sigma_u = sigma_v = sigma_w / (0.177 + 0.000823
  // h)^0.4.
  const double h_ft = std::max(s.altitude, 3.0) / 0.3048;
  const double k = 0.177 + 0.000823 * h_ft;
  const double Lw = h_ft * 0.3048, Lu = h_ft / std::pow(k, 1.2) * 0.3048, Lv = Lu;
  const double sw = s.intensity, su = sw / std::pow(k, 0.4), sv = su;
  const double V = s.airspeed;
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> white(0.0, 1.0);
  // The Dryden forms below give variance sigma^2 for white noise of one-sided spectral density
  // 1 (two-sided pi); sampled at dt, that is variance pi / dt.
  const double scale = std::sqrt(kPi / dt);
  // u: first order, H = su sqrt(2 Lu / (pi V)) / (1 + (Lu/V) s).
  // v, w: H = sigma sqrt(L / (pi V)) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2, as two stages.
  double xu = 0, v1 = 0, v2 = 0, w1 = 0, w2 = 0;
  std::vector<Vec3> out;
  out.reserve(n);
  auto second = [dt](double& x1, double& x2, double in, double L_over_V) {
    // x1' = (in - x1)/tau; x2' = (x1 + sqrt(3) tau x1' - x2)/tau: the lead-lag pair.
    const double tau = L_over_V;
    const double x1d = (in - x1) / tau;
    x1 += dt * x1d;
    const double x2d = (x1 + std::sqrt(3.0) * tau * x1d - x2) / tau;
    x2 += dt * x2d;
    return x2;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double nu = white(rng) * scale, nv = white(rng) * scale, nw = white(rng) * scale;
    xu += dt * (su * std::sqrt(2 * Lu / (kPi * V)) * nu - xu) / (Lu / V);
    const double vg = second(v1, v2, sv * std::sqrt(Lv / (kPi * V)) * nv, Lv / V);
    const double wg = second(w1, w2, sw * std::sqrt(Lw / (kPi * V)) * nw, Lw / V);
    out.emplace_back(xu, vg, wg);
  }
  return out;
}

namespace {

// Adds the gusts' effect to a sample: lift change in heave, side force, and roll.
void add_gust(const TurbulenceSpec& s, const Vec3& g, AircraftSample& out) {
  out.f[2] -= s.lift_response * g[2];  // an up-gust (w_g < 0, z down) pushes the aircraft up
  out.f[1] += s.side_response * g[1];
  out.w[0] += s.roll_response * g[1];  // the gust itself: its derivative carries white noise
  out.turbulence = s.intensity;
}

}  // namespace

FlightTrack make_approach(const ApproachSpec& a, double duration, double rate) {
  FlightTrack out;
  out.track.dt = 1.0 / rate;
  const std::size_t n = samples_for(duration, rate);
  const auto gusts = dryden_gusts(a.turbulence, n, out.track.dt);
  for (std::size_t k = 0; k < n; ++k) {
    AircraftSample s;
    s.t = static_cast<double>(k) * out.track.dt;
    add_gust(a.turbulence, gusts[k], s);
    InfoSample info;
    info.airspeed = a.turbulence.airspeed + gusts[k][0];
    info.altitude =
        std::max(0.0, a.start_altitude - a.turbulence.airspeed * std::sin(a.glide_slope) * s.t);
    info.attitude = Vec3(0, 2 * kDegToRad, 0);
    out.track.samples.push_back(s);
    out.info.push_back(info);
  }
  return out;
}

FlightTrack make_touch_and_go(const TouchAndGoSpec& tg, double rate) {
  FlightTrack out;
  out.track.dt = 1.0 / rate;
  const double t_flare = tg.approach_time, t_td = t_flare + tg.flare_time;
  const double t_rot = t_td + tg.ground_time - 3, t_lo = t_td + tg.ground_time;
  const double duration = t_lo + tg.climb_time;
  const std::size_t n = samples_for(duration, rate);
  const auto gusts = dryden_gusts(tg.turbulence, n, out.track.dt);
  std::mt19937_64 rumble_rng(tg.turbulence.seed + 1);
  std::normal_distribution<double> rumble(0.0, 0.25);  // m/s^2: runway roughness
  double altitude = tg.turbulence.airspeed * std::sin(3 * kDegToRad) * t_flare + 15;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * out.track.dt;
    AircraftSample s;
    s.t = t;
    InfoSample info;
    info.airspeed = tg.turbulence.airspeed;
    if (t < t_flare) {  // final approach in light turbulence
      add_gust(tg.turbulence, gusts[k], s);
      altitude -= out.track.dt * tg.turbulence.airspeed * std::sin(3 * kDegToRad);
      info.attitude = Vec3(0, 2 * kDegToRad, 0);
    } else if (t < t_td) {  // flare: pull up gently, sink rate falls to the touchdown value
      const double q = 1.5 * kDegToRad * smooth_rate(t, t_flare, tg.flare_time);
      s.w[1] = q;
      s.f[2] = -kGravity * (1 + 0.05 * std::sin(kPi * (t - t_flare) / tg.flare_time));
      altitude = std::max(0.0, altitude - out.track.dt * tg.sink_rate);
      info.attitude = Vec3(0, (2 + 1.5 * smooth(t, t_flare, tg.flare_time)) * kDegToRad, 0);
    } else if (t < t_lo) {  // on the runway: the bump, rumble, then take-off acceleration
      s.on_ground = true;
      s.touchdown = t < t_td + 0.5;
      const double tau = t - t_td;
      // Gear compression: a damped 3 Hz oscillation whose first peak is the bump.
      s.f[2] = -kGravity * (1 + tg.bump * std::exp(-3 * tau) * std::sin(2 * kPi * 3 * tau + 0.3) /
                                    std::sin(0.3 + 0.45));
      s.f[2] += rumble(rumble_rng);
      s.w[1] = -2 * kDegToRad * smooth_rate(t, t_td, 1.0);  // de-rotation onto the nose gear
      s.f[0] = t < t_rot - 4 ? -1.5 : 2.5 * smooth(t, t_rot - 4, 1.0);      // brake, then power
      if (t >= t_rot) s.w[1] = 8 * kDegToRad * smooth_rate(t, t_rot, 3.0);  // rotation
      altitude = 0;
      info.attitude = Vec3(0, 8 * kDegToRad * smooth(t, t_rot, 3.0), 0);
    } else {  // climb-out
      s.f = Vec3(1.0, 0, -kGravity * 1.05);
      add_gust(tg.turbulence, gusts[k], s);
      altitude += out.track.dt * 5.0;
      info.attitude = Vec3(0, 8 * kDegToRad, 0);
    }
    info.altitude = altitude;
    out.track.samples.push_back(s);
    out.info.push_back(info);
  }
  out.track.has_flags = true;
  return out;
}

}  // namespace motioncue::offline
