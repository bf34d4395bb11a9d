#include "motioncue/washout/param_schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "motioncue/math/frames.hpp"

namespace motioncue::washout {

bool operator==(const ChannelParams& a, const ChannelParams& b) {
  return a.K_t == b.K_t && a.K_r == b.K_r && a.f_limit == b.f_limit && a.w_limit == b.w_limit &&
         a.P0 == b.P0 && a.G == b.G && a.W == b.W && a.K1 == b.K1 && a.K2 == b.K2 &&
         a.tilt_rate_limit == b.tilt_rate_limit && a.tilt_accel_limit == b.tilt_accel_limit &&
         a.K3 == b.K3 && a.K4 == b.K4 && a.Kzb == b.Kzb && a.band_lo == b.band_lo &&
         a.band_hi == b.band_hi;
}

bool operator==(const WashoutParams& a, const WashoutParams& b) {
  return a.cost_order == b.cost_order && a.ch == b.ch;
}

double& ParamSpec::ref(WashoutParams& p) const {
  ChannelParams& c = p.ch[pair];
  if (array10 != nullptr) return (c.*array10)[index];
  if (array4 != nullptr) return (c.*array4)[index];
  return c.*field;
}

double ParamSpec::get(const WashoutParams& p) const {
  return ref(const_cast<WashoutParams&>(p));  // ref() does not modify; one accessor, not two
}

double ParamSpec::to_file(double si) const {
  double x = si / to_si;
  for (int i = 0; i < 8 && from_file(x) != si; ++i) {
    const double up = std::nextafter(x, HUGE_VAL), down = std::nextafter(x, -HUGE_VAL);
    x = std::abs(from_file(up) - si) < std::abs(from_file(down) - si) ? up : down;
  }
  return x;
}

std::string ParamSpec::file_text(double si) const {
  const double x = to_file(si), a = std::abs(x);
  // Plain notation for whole-number magnitudes up to 15 digits (30, not 3e+01).
  const int whole = a >= 1 && a < 1e15 ? static_cast<int>(std::floor(std::log10(a))) + 1 : 1;
  char buf[32];
  for (int digits = 1; digits <= 15; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", std::max(digits, whole), x);
    if (from_file(std::strtod(buf, nullptr)) == si) return buf;
  }
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

namespace {

// Where a parameter lives in ChannelParams: a scalar member, or an element of an array member.
struct Binding {
  double ChannelParams::*field = nullptr;
  std::array<double, 10> ChannelParams::*array10 = nullptr;
  std::array<double, 4> ChannelParams::*array4 = nullptr;
  std::size_t index = 0;
};
// An element past the array's end fails the build (a throw is not a constant expression).
constexpr Binding place(double ChannelParams::*m) {
  return {m, nullptr, nullptr, 0};
}
constexpr Binding place(std::array<double, 4> ChannelParams::*m, std::size_t i) {
  return i < 4 ? Binding{nullptr, nullptr, m, i} : throw std::out_of_range("past P0 or G");
}
constexpr Binding place(std::array<double, 10> ChannelParams::*m, std::size_t i) {
  return i < 10 ? Binding{nullptr, m, nullptr, i} : throw std::out_of_range("past W");
}

// One row of the table that the build generates from configs/schema/washout.yaml.
struct SchemaRow {
  std::size_t pair;
  const char* key;
  const char* symbol;
  const char* unit;
  double to_si;
  double min, max, rate_limit;
  const char* description;
  Binding at;
};

#include "param_table.inc"

static_assert(std::size(kSchemaPairs) == kNumPairs, "the schema declares one section a pair");

}  // namespace

const std::vector<std::string>& ParamSchema::groups() {
  static const std::vector<std::string> g(std::begin(kSchemaPairs), std::end(kSchemaPairs));
  return g;
}

ParamSchema::ParamSchema() {
  for (const SchemaRow& row : kSchemaRows) {
    ParamSpec s;
    s.group = kSchemaPairs[row.pair];
    s.key = row.key;
    s.name = s.group + "." + s.key;
    s.symbol = row.symbol;
    s.unit = row.unit;
    s.to_si = row.to_si;
    s.min = row.min;
    s.max = row.max;
    s.rate_limit = row.rate_limit;
    s.description = row.description;
    s.pair = row.pair;
    s.field = row.at.field;
    s.array10 = row.at.array10;
    s.array4 = row.at.array4;
    s.index = row.at.index;
    specs_.push_back(std::move(s));
  }
  for (std::size_t c = 0; c < kNumPairs; ++c)
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string key = "P" + std::to_string(i + 1) + "0";
      const ParamSpec* s = find(groups()[c], key);
      return_rates_[c][i] = s->from_file(s->rate_limit);
    }
}

const ParamSchema& ParamSchema::instance() {
  static const ParamSchema schema;
  return schema;
}

const ReturnRates& schema_return_rates() {
  return ParamSchema::instance().return_rates();
}

const ParamSpec* ParamSchema::find(std::string_view name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

const ParamSpec* ParamSchema::find(std::string_view group, std::string_view key) const {
  for (const auto& s : specs_)
    if (s.group == group && s.key == key) return &s;
  return nullptr;
}

std::vector<double> ParamSchema::flatten(const WashoutParams& p) const {
  std::vector<double> v;
  v.reserve(specs_.size());
  for (const auto& s : specs_) v.push_back(s.get(p));
  return v;
}

void ParamSchema::unflatten(const std::vector<double>& values, WashoutParams& p) const {
  for (std::size_t i = 0; i < specs_.size() && i < values.size(); ++i) specs_[i].ref(p) = values[i];
}

std::string_view cost_order_name(CostOrder o) {
  switch (o) {
    case CostOrder::kTwo:
      return "2";
    case CostOrder::kFour:
      return "4";
    case CostOrder::kSix:
      return "6";
    case CostOrder::kPiecewiseLinear:
      return "PL";
  }
  return "?";
}

std::optional<CostOrder> parse_cost_order(std::string_view s) {
  if (s == "2") return CostOrder::kTwo;
  if (s == "4") return CostOrder::kFour;
  if (s == "6") return CostOrder::kSix;
  if (s == "PL" || s == "pl") return CostOrder::kPiecewiseLinear;
  return std::nullopt;
}

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Semi-implicit Euler of x'' = -b x - a x' is stable iff a > 0, b > 0, a dt < 2 and
// b dt^2 + 2 a dt < 4 (Jury test on its 2x2 transition matrix, det = 1 - a dt).
std::string second_order_unstable(double a, double b, double dt) {
  if (!(a > 0) || !(b > 0)) return "needs positive coefficients";
  if (!(a * dt < 2) || !(b * dt * dt + 2 * a * dt < 4))
    return "unstable at dt = " + fmt(dt) + " s (needs a*dt < 2 and b*dt^2 + 2*a*dt < 4)";
  return {};
}

// L1 norm of the impulse response of K1 / (s^2 + K2 s + K1): the largest output for an input
// bounded by 1. Each half cycle of an underdamped response is q times the one before.
double low_pass_l1(double K1, double K2) {
  const double zeta = K2 / (2 * std::sqrt(K1));
  if (zeta >= 1) return 1.0;
  const double q = std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta));
  return (1 + q) / (1 - q);
}

std::string first_order_unstable(double k, double dt) {
  if (!(k > 0)) return "needs a positive break frequency";
  if (!(k * dt < 2)) return "unstable at dt = " + fmt(dt) + " s (needs k*dt < 2)";
  return {};
}

}  // namespace

std::vector<ParamIssue> validate(const WashoutParams& p, double dt) {
  std::vector<ParamIssue> issues;
  const ParamSchema& schema = ParamSchema::instance();
  for (const auto& s : schema.specs()) {
    const double v = s.to_file(s.get(p));
    if (!std::isfinite(v)) {
      issues.push_back({s.name, "is not a finite number"});
    } else if (v < s.min || v > s.max) {
      issues.push_back(
          {s.name, fmt(v) + " " + s.unit + " is outside [" + fmt(s.min) + ", " + fmt(s.max) + "]"});
    }
  }
  if (!issues.empty()) return issues;  // relations are meaningless on out-of-range values

  const auto& groups = ParamSchema::groups();
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    const ChannelParams& ch = p.ch[c];
    const std::string g = groups[c] + ".";
    // The adaptive P2, P3 may move anywhere in their band when their slopes are non-zero.
    const double p2 = ch.G[1] != 0 ? ch.P0[1] * ch.band_hi : ch.P0[1];
    const double p3 = ch.G[2] != 0 ? ch.P0[2] * ch.band_hi : ch.P0[2];
    if (auto m = second_order_unstable(p3, p2, dt); !m.empty())
      issues.push_back({g + "P20", "translational high-pass (P2, P3) " + m});
    if (c != static_cast<std::size_t>(Pair::kHeaveYaw)) {
      if (auto m = second_order_unstable(ch.K2, ch.K1, dt); !m.empty())
        issues.push_back({g + "K1", "tilt low-pass (K1, K2) " + m});
      if (auto m = first_order_unstable(ch.K3, dt); !m.empty())
        issues.push_back({g + "K3", "rotational high-pass " + m});
      const double tilt = ch.f_limit / kGravity * low_pass_l1(ch.K1, ch.K2) / kDegToRad;
      const double held = ch.P0[3] * ch.w_limit / ch.K3 / kDegToRad;
      auto deg = [](double d) { return fmt(std::round(10 * d) / 10) + " deg"; };
      if (tilt > kTiltCeilingDeg) {
        issues.push_back({g + "f_limit_mps2",
                          "tilt coordination can reach " + deg(tilt) + " (f_limit_mps2 / g " +
                              "through the tilt low-pass K1, K2): above the ceiling of " +
                              deg(kTiltCeilingDeg)});
      } else if (tilt + held > kAttitudeCeilingDeg) {
        issues.push_back(
            {g + "P40", "tilt (" + deg(tilt) + ") plus the high-pass held by a sustained " +
                            "rate at w_limit_dps (P40 * w_limit / K3 = " + deg(held) +
                            ") is above the attitude ceiling of " + deg(kAttitudeCeilingDeg)});
      }
    } else {
      if (auto m = first_order_unstable(ch.Kzb, dt); !m.empty())
        issues.push_back({g + "Kzb", "heave pre-filter " + m});
      auto m =
          ch.K4 > 0 ? second_order_unstable(ch.K3, ch.K4, dt) : first_order_unstable(ch.K3, dt);
      if (!m.empty()) issues.push_back({g + "K3", "yaw high-pass (K3, K4) " + m});
    }
  }
  return issues;
}

}  // namespace motioncue::washout
