// The single declaration of every washout parameter: name, paper symbol, unit, bounds and the
// rate limit for live changes. The table is declared in configs/schema/washout.yaml and
// generated from it at build time. YAML loading and storing, validation, the console's listing,
// the supervisory rate limiter and the adaptive P's return rates are all driven by it.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motioncue/washout/params.hpp"

namespace motioncue::washout {

struct ParamSpec {
  std::string name;         // full name, "group.key", e.g. "sway_roll.G1"
  std::string group;        // YAML section: surge_pitch, sway_roll, heave_yaw
  std::string key;          // YAML key inside the section
  std::string symbol;       // the paper's symbol, e.g. "G_y1"
  std::string unit;         // unit of the value as written in files and on the console
  double to_si;             // SI value = file value * to_si
  double min, max;          // bounds, file units
  double rate_limit;        // file units per second, eq. (5)
  std::string description;  // one line for the console and the docs
  std::size_t pair;         // channel pair index
  double ChannelParams::*field = nullptr;  // scalar member, or
  std::array<double, 10> ChannelParams::*array10 = nullptr;
  std::array<double, 4> ChannelParams::*array4 = nullptr;
  std::size_t index = 0;  // element of the array member

  double& ref(WashoutParams& p) const;
  double get(const WashoutParams& p) const;  // SI

  // The one conversion between SI (inside, and on the wire) and the file unit (files, the
  // console, the supervisor's log).
  double from_file(double file_value) const { return file_value * to_si; }
  // The file value that gives back exactly `si` through from_file().
  double to_file(double si) const;
  // The shortest decimal of up to 15 digits whose from_file() is exactly `si`, else the
  // shortest that is at all (17 digits at most): what a file or a log writes.
  std::string file_text(double si) const;
};

class ParamSchema {
 public:
  static const ParamSchema& instance();

  const std::vector<ParamSpec>& specs() const { return specs_; }
  std::size_t size() const { return specs_.size(); }
  const ParamSpec* find(std::string_view name) const;
  const ParamSpec* find(std::string_view group, std::string_view key) const;
  static const std::vector<std::string>& groups();

  // The declared rate limits of the references P_i0, SI per second (params.hpp).
  const ReturnRates& return_rates() const { return return_rates_; }

  // Values in SI units, in schema order, and back.
  std::vector<double> flatten(const WashoutParams& p) const;
  void unflatten(const std::vector<double>& values, WashoutParams& p) const;

 private:
  ParamSchema();
  std::vector<ParamSpec> specs_;
  ReturnRates return_rates_{};
};

std::string_view cost_order_name(CostOrder o);  // "2", "4", "6", "PL"
std::optional<CostOrder> parse_cost_order(std::string_view s);

// One problem with a parameter set: the parameter's full name and what is wrong.
struct ParamIssue {
  std::string name;
  std::string message;
};

// Attitude ceilings of a set (the project's choices; the paper gives none). The washout's own
// attitude feeds T_S, which divides by cos(pitch): a set must keep it well away from 90 deg,
// whatever the input, for the filter's math to mean anything (the base's soft limiting keeps
// the real platform inside its reach of about 20 deg anyway).
// - Tilt coordination alone (2b): |beta_L| <= f_limit / g * ||h||_1, where ||h||_1 is the L1
//   norm of the low-pass K1 / (s^2 + K2 s + K1) (1 when critically damped or more,
//   coth(pi zeta / (2 sqrt(1 - zeta^2))) below), and the rate limiter only slows it.
// - Tilt plus the rotational high-pass's response to a sustained rate at its limit (2c):
//   f_limit / g * ||h||_1 + P40 * w_limit / K3 (own axis; the T_S cross-coupling is left out).
inline constexpr double kTiltCeilingDeg = 35.0;
inline constexpr double kAttitudeCeilingDeg = 75.0;

// Checks a whole set: every value finite and inside its bounds, and the relations between
// parameters, including discrete stability of every filter at loop step dt (semi-implicit
// Euler) over the whole band the adaptive P2, P3 may reach, and the attitude ceilings above.
// Empty when the set is valid.
std::vector<ParamIssue> validate(const WashoutParams& p, double dt);

}  // namespace motioncue::washout
