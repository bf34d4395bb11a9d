#include "motioncue/config/scenario_yaml.hpp"

#include "motioncue/config/yaml_util.hpp"
#include "motioncue/offline/csv.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include "motioncue/text/quote.hpp"

namespace motioncue::config {

namespace {

// Every number a scenario file may give, declared once: its key, unit and bounds (closed
// interval). Longer than kMaxDuration is refused: a track is generated whole before it is flown
// (500 Hz: 0.9 M samples, about 90 MB, for 30 min); a session repeats a shorter one.
struct Field {
  const char* key;
  const char* unit;
  double lo, hi;
};
constexpr double kMaxDuration = 1800;
constexpr Field kFields[] = {
    {"duration_s", "s", 1, kMaxDuration},
    {"airspeed_mps", "m/s", 20, 350},
    {"bank_deg", "deg", -80, 80},
    {"roll_rate_dps", "deg/s", 0.1, 60},
    {"load_delta_g", "g", -2, 2},
    {"start_altitude_m", "m", 10, 3000},
    {"approach_s", "s", 0, 600},
    {"flare_s", "s", 0.5, 30},
    {"sink_rate_mps", "m/s", 0, 5},
    {"bump_g", "g", 0, 3},
    {"ground_s", "s", 5, 300},  // braking, then take-off
    {"climb_s", "s", 0, 600},
    // Dryden turbulence: sigma_w of severe turbulence is about 7 m/s (MIL-F-8785C).
    {"intensity_mps", "m/s", 0, 10},
    {"altitude_m", "m", 1, 3000},
    {"seed", "", 0, 9007199254740992.0},  // 2^53: every whole number up to it is exact
};

const Field& field_of(const std::string& key) {
  for (const Field& f : kFields)
    if (key == f.key) return f;
  throw std::logic_error("scenario field not declared: " + key);
}

// The number at `key` of `n` (or `def` when absent) within its declared bounds.
double number(const YamlDoc& doc, const YAML::Node& n, const std::string& key, double def,
              const std::string& prefix = "") {
  const Field& f = field_of(key);
  if (!n[key]) return def;
  const double v = doc.number(n, key, prefix + key);
  if (!(v >= f.lo && v <= f.hi)) {
    std::ostringstream os;
    os << std::setprecision(17) << "must be in [" << f.lo << ", " << f.hi << "]"
       << (*f.unit ? " " : "") << f.unit;
    doc.fail(n[key], prefix + key, os.str());
  }
  return v;
}

double required(const YamlDoc& doc, const YAML::Node& n, const std::string& key) {
  if (!n[key]) doc.fail(n, key, "missing key");
  return number(doc, n, key, 0);
}

offline::TurbulenceSpec turbulence(const YamlDoc& doc, const YAML::Node& root) {
  offline::TurbulenceSpec t;
  const YAML::Node n = root["turbulence"];
  if (!n) return t;
  if (!n.IsMap()) doc.fail(n, "turbulence", "must be a mapping");
  doc.reject_unknown(n, {"intensity_mps", "altitude_m", "airspeed_mps", "seed"}, "turbulence.");
  t.intensity = number(doc, n, "intensity_mps", t.intensity, "turbulence.");
  t.altitude = number(doc, n, "altitude_m", t.altitude, "turbulence.");
  t.airspeed = number(doc, n, "airspeed_mps", t.airspeed, "turbulence.");
  const double seed = number(doc, n, "seed", 1, "turbulence.");
  if (seed != std::floor(seed)) doc.fail(n["seed"], "turbulence.seed", "must be a whole number");
  t.seed = static_cast<std::uint64_t>(seed);
  return t;
}

}  // namespace

FlightScenario load_flight_scenario(const std::string& path, double rate) {
  const YamlDoc doc = YamlDoc::load_file(path);
  const YAML::Node& root = doc.root();
  FlightScenario out;
  out.name = doc.name(root, "name", "name");
  const std::string type = doc.text(root, "type", "type");
  if (type == "builtin") {
    doc.reject_unknown(root, {"name", "type", "formula"}, "");
    const std::string f = doc.text(root, "formula", "formula");
    try {
      out.flight = offline::with_still_info(offline::make_scenario(f, rate));
    } catch (const std::invalid_argument& e) {
      doc.fail(root["formula"], "formula", e.what());
    }
  } else if (type == "manoeuvre") {
    doc.reject_unknown(root,
                       {"name", "type", "manoeuvre", "duration_s", "airspeed_mps", "bank_deg",
                        "roll_rate_dps", "load_delta_g"},
                       "");
    offline::ManoeuvreSpec m;
    m.kind = doc.text(root, "manoeuvre", "manoeuvre");
    if (m.kind != "turn-entries" && m.kind != "pushover-pullup")
      doc.fail(root["manoeuvre"], "manoeuvre",
               text::quoted(m.kind) + " is not turn-entries or pushover-pullup");
    m.airspeed = number(doc, root, "airspeed_mps", m.airspeed);
    m.bank = number(doc, root, "bank_deg", m.bank / kDegToRad) * kDegToRad;
    m.roll_rate = number(doc, root, "roll_rate_dps", m.roll_rate / kDegToRad) * kDegToRad;
    m.load_delta = number(doc, root, "load_delta_g", m.load_delta);
    out.flight = offline::make_manoeuvre(m, required(doc, root, "duration_s"), rate);
  } else if (type == "approach") {
    doc.reject_unknown(root, {"name", "type", "duration_s", "turbulence", "start_altitude_m"}, "");
    offline::ApproachSpec a;
    a.turbulence = turbulence(doc, root);
    a.start_altitude = number(doc, root, "start_altitude_m", a.start_altitude);
    out.flight = offline::make_approach(a, required(doc, root, "duration_s"), rate);
  } else if (type == "touch-and-go") {
    doc.reject_unknown(root,
                       {"name", "type", "turbulence", "approach_s", "flare_s", "sink_rate_mps",
                        "bump_g", "ground_s", "climb_s"},
                       "");
    offline::TouchAndGoSpec tg;
    tg.turbulence = turbulence(doc, root);
    tg.approach_time = number(doc, root, "approach_s", tg.approach_time);
    tg.flare_time = number(doc, root, "flare_s", tg.flare_time);
    tg.sink_rate = number(doc, root, "sink_rate_mps", tg.sink_rate);
    tg.bump = number(doc, root, "bump_g", tg.bump);
    tg.ground_time = number(doc, root, "ground_s", tg.ground_time);
    tg.climb_time = number(doc, root, "climb_s", tg.climb_time);
    out.flight = offline::make_touch_and_go(tg, rate);
  } else if (type == "csv") {
    doc.reject_unknown(root, {"name", "type", "file"}, "");
    std::string file = doc.text(root, "file", "file");
    if (!file.empty() && file[0] != '/') {
      const auto slash = path.rfind('/');
      file = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + file;
    }
    offline::Track t = offline::read_track_csv(file);  // errors name that file and line
    out.flight = offline::with_still_info(
        std::abs(1.0 / t.dt - rate) > 1e-9 * rate ? offline::resample(t, rate) : t);
  } else {
    doc.fail(root["type"], "type",
             text::quoted(type) + " is not builtin, manoeuvre, approach, touch-and-go or csv");
  }
  return out;
}

}  // namespace motioncue::config
