#include "motioncue/washout/param_schema.hpp"

#include <cmath>
#include <sstream>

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

namespace {

// Per-pair symbol suffix as in the paper (x: surge/pitch, y: sway/roll, z: heave/yaw).
constexpr const char* kPairSuffix[kNumPairs] = {"x", "y", "z"};
constexpr const char* kRotName[kNumPairs] = {"theta", "phi", "psi"};

}  // namespace

const std::vector<std::string>& ParamSchema::groups() {
  static const std::vector<std::string> g{"surge_pitch", "sway_roll", "heave_yaw"};
  return g;
}

ParamSchema::ParamSchema() {
  // Bounds and rate limits are the project's choices (the paper gives none): wide enough for
  // every configuration of Tables 1 and 2, rates slow enough that a full set change takes a
  // few seconds. Discrete stability is checked separately by validate().
  for (std::size_t c = 0; c < kNumPairs; ++c) {
    const std::string grp = groups()[c];
    const std::string sfx = kPairSuffix[c];
    auto add = [&](std::string key, std::string symbol, std::string unit, double to_si, double lo,
                   double hi, double rate, std::string desc) -> ParamSpec& {
      ParamSpec s;
      s.name = grp + "." + key;
      s.group = grp;
      s.key = std::move(key);
      s.symbol = std::move(symbol);
      s.unit = std::move(unit);
      s.to_si = to_si;
      s.min = lo;
      s.max = hi;
      s.rate_limit = rate;
      s.description = std::move(desc);
      s.pair = c;
      specs_.push_back(std::move(s));
      return specs_.back();
    };
    const bool tilted = c != static_cast<std::size_t>(Pair::kHeaveYaw);
    const bool heave_yaw = !tilted;

    add("K_A_t", std::string("K_A^") + kPairSuffix[c], "-", 1, 0, 2, 0.1,
        "scale of the specific-force increment")
        .field = &ChannelParams::K_t;
    add("K_A_r", std::string("K_A^") + kRotName[c], "-", 1, 0, 2, 0.1, "scale of the angular rate")
        .field = &ChannelParams::K_r;
    add("f_limit_mps2", "LIM_f", "m/s^2", 1, 0, 20, 1,
        "limit of the scaled specific-force increment")
        .field = &ChannelParams::f_limit;
    add("w_limit_dps", "LIM_w", "deg/s", kDegToRad, 0, 120, 10, "limit of the scaled angular rate")
        .field = &ChannelParams::w_limit;

    const char* p_unit[4] = {"-", "1/s^2", "1/s", "-"};
    const double p_max[4] = {2, 400, 100, 2};
    const double p_rate[4] = {0.1, 2, 1, 0.1};
    const char* p_desc[4] = {"reference translational gain", "reference translational w_n^2",
                             "reference translational 2 zeta w_n", "reference rotational gain"};
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string n = std::to_string(i + 1);
      add("P" + n + "0", "P_" + sfx + n + "0", p_unit[i], 1, i == 1 || i == 2 ? 0.01 : 0, p_max[i],
          p_rate[i], p_desc[i])
          .array4 = &ChannelParams::P0;
      specs_.back().index = i;
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string n = std::to_string(i + 1);
      add("G" + n, "G_" + sfx + n, "-", 1, 0, 1e5, 100, "steepest-descent slope of P" + n).array4 =
          &ChannelParams::G;
      specs_.back().index = i;
    }
    for (std::size_t k = 0; k < 10; ++k) {
      const std::string n = std::to_string(k);
      add("W" + n, "W_" + sfx + n, "-", 1, 0, 1e5, 50, "cost weight of error e" + n).array10 =
          &ChannelParams::W;
      specs_.back().index = k;
    }
    if (tilted) {
      add("K1", "K_" + sfx + "1", "1/s^2", 1, 0.01, 400, 5, "tilt low-pass w_n^2").field =
          &ChannelParams::K1;
      add("K2", "K_" + sfx + "2", "1/s", 1, 0.01, 100, 2, "tilt low-pass 2 zeta w_n").field =
          &ChannelParams::K2;
      // Not zero: a zero limit freezes the tilt wherever it stands.
      add("tilt_rate_limit_dps", "LIM", "deg/s", kDegToRad, 0.1, 10, 1, "tilt-rate limit").field =
          &ChannelParams::tilt_rate_limit;
      // Not the paper's: 0 keeps its behaviour. Above 0, the tilt rate changes no faster than
      // this, so that the pilot's head does not feel the rate limit let go (omega_dot x r_p).
      add("tilt_accel_limit_dps2", "LIM_a", "deg/s^2", kDegToRad, 0, 1000, 10,
          "tilt angular-acceleration limit (0: none)")
          .field = &ChannelParams::tilt_accel_limit;
    }
    add("K3", "K_" + sfx + "3", "1/s", 1, 0.001, 50, 0.2, "rotational high-pass break frequency")
        .field = &ChannelParams::K3;
    if (heave_yaw) {
      add("K4", "K_z4", "1/s^2", 1, 0, 100, 0.2, "yaw high-pass w_n^2 (second order)").field =
          &ChannelParams::K4;
      add("Kzb", "K_zb", "1/s", 1, 0.001, 50, 0.2, "heave pre-filter break frequency").field =
          &ChannelParams::Kzb;
    }
    add("P23_band_lo", "-", "-", 1, 0.01, 1, 0.5, "lowest P2, P3 as a fraction of reference")
        .field = &ChannelParams::band_lo;
    add("P23_band_hi", "-", "-", 1, 1, 100, 0.5, "highest P2, P3 as a multiple of reference")
        .field = &ChannelParams::band_hi;
  }
}

const ParamSchema& ParamSchema::instance() {
  static const ParamSchema schema;
  return schema;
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
    const double v = s.get(p) / s.to_si;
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
