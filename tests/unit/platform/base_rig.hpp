// A motion base on the simulated driver, driven tick by tick, with every tick checked: the
// setpoint written is finite and inside the stroke, its speed, acceleration and jerk (finite
// differences over the servo tick) stay within the base's limits, the measured lengths stay
// inside the stroke, and the last clamp never acts. Violations are counted, not asserted, so
// thousands of randomised runs stay fast; the first is described.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/motion_base.hpp"

namespace motioncue::platform::testing {

constexpr double kServoDt = 0.001;  // 1 kHz servo loop
constexpr double kCmdDt = 0.002;    // 500 Hz actuator commands

inline Geometry default_geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

struct Limits {
  double v, a, j;  // what every tick must respect
};

class Monitor {
 public:
  Monitor(const Geometry& g, const BaseStatus& s)
      : g_(g), lim_{g.max_velocity, g.max_acceleration, g.profile.brake_jerk} {
    x_ = s.setpoint;
  }
  // After each step. `ticks_known` grows: jerk is judged once three differences exist.
  void check(const BaseStatus& s) {
    mode_ = s.mode;
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      const double x = s.setpoint[i], m = s.feedback.length[i];
      const double v = (x - x_[i]) / kServoDt;
      const double a = (v - v_[i]) / kServoDt;
      const double j = (a - a_[i]) / kServoDt;
      if (!std::isfinite(x)) fail(i, "setpoint not finite");
      clearance_ = std::min({clearance_, x - g_.min_length, g_.max_length - x});
      measured_clearance_ = std::min({measured_clearance_, m - g_.min_length, g_.max_length - m});
      if (!(x > g_.min_length && x < g_.max_length)) fail(i, "setpoint at an end", x);
      if (!(m > g_.min_length && m < g_.max_length)) fail(i, "measured length at an end", m);
      if (n_ >= 1 && std::abs(v) > lim_.v * (1 + 1e-9)) fail(i, "speed", v);
      if (n_ >= 2 && std::abs(a) > lim_.a * (1 + 1e-6)) fail(i, "acceleration", a);
      if (n_ >= 3 && std::abs(j) > lim_.j * (1 + 1e-6) + 1e-3) fail(i, "jerk", j);
      if (n_ >= 1) peak_v_ = std::max(peak_v_, std::abs(v));
      if (n_ >= 2) peak_a_ = std::max(peak_a_, std::abs(a));
      if (n_ >= 3) peak_j_ = std::max(peak_j_, std::abs(j));
      x_[i] = x;
      v_[i] = v;
      a_[i] = a;
    }
    if (s.clamps != 0) fail(0, "the last clamp acted", static_cast<double>(s.clamps));
    ++n_;
  }
  bool at_rest() const {
    for (std::size_t i = 0; i < kNumActuators; ++i)
      if (v_[i] != 0 || a_[i] != 0) return false;
    return true;
  }
  void reset_peaks() { peak_v_ = peak_a_ = peak_j_ = 0; }
  int violations() const { return violations_; }
  const std::string& first_violation() const { return first_; }
  double clearance() const { return clearance_; }
  double measured_clearance() const { return measured_clearance_; }
  double peak_speed() const { return peak_v_; }
  double peak_acceleration() const { return peak_a_; }
  double peak_jerk() const { return peak_j_; }
  long ticks() const { return n_; }

 private:
  void fail(std::size_t i, const char* what, double value = 0) {
    if (violations_++ == 0) {
      std::ostringstream os;
      os << what << " (" << value << ") at tick " << n_ << ", actuator " << i + 1 << " in "
         << mode_name(mode_);
      first_ = os.str();
    }
  }
  const Geometry& g_;
  Limits lim_;
  Mode mode_ = Mode::kParked;
  Lengths x_{}, v_{}, a_{};
  long n_ = 0;
  int violations_ = 0;
  std::string first_;
  double clearance_ = 1e9, measured_clearance_ = 1e9;
  double peak_v_ = 0, peak_a_ = 0, peak_j_ = 0;
};

// The base with its driver and its monitor.
struct Rig {
  explicit Rig(const Geometry& geom, const Lengths& start)
      : g(geom), drv(g, start), base(g, drv), mon(g, base.status()) {}
  const BaseStatus& tick() {
    const BaseStatus& s = base.step(kServoDt);
    mon.check(s);
    t += kServoDt;
    return s;
  }
  // Ticks until the mode is m (or max_ticks); true if reached.
  bool run_until(Mode m, int max_ticks) {
    for (int k = 0; k < max_ticks && base.status().mode != m; ++k) tick();
    return base.status().mode == m;
  }
  // Engaged at neutral from a driver that starts there: a profile of no length.
  void engage_at_neutral() {
    base.engage();
    run_until(Mode::kEngaged, 100);
  }
  const Geometry& g;
  SimulatedDriver drv;
  MotionBase base;
  Monitor mon;
  double t = 0;  // s: servo time, also the commands' sample time
};

}  // namespace motioncue::platform::testing
