#include "motioncue/config/scenario_yaml.hpp"

#include "motioncue/config/yaml_util.hpp"
#include "motioncue/offline/csv.hpp"

namespace motioncue::config {

namespace {

double opt(const YamlDoc& doc, const YAML::Node& n, const std::string& key, double def) {
  return n[key] ? doc.number(n, key, key) : def;
}

offline::TurbulenceSpec turbulence(const YamlDoc& doc, const YAML::Node& root) {
  offline::TurbulenceSpec t;
  const YAML::Node n = root["turbulence"];
  if (!n) return t;
  if (!n.IsMap()) doc.fail(n, "turbulence", "must be a mapping");
  doc.reject_unknown(n, {"intensity_mps", "altitude_m", "airspeed_mps", "seed"}, "turbulence.");
  t.intensity = opt(doc, n, "intensity_mps", t.intensity);
  t.altitude = opt(doc, n, "altitude_m", t.altitude);
  t.airspeed = opt(doc, n, "airspeed_mps", t.airspeed);
  const double seed = opt(doc, n, "seed", 1);
  if (seed < 0 || seed != std::floor(seed))
    doc.fail(n["seed"], "turbulence.seed", "must be a whole number >= 0");
  t.seed = static_cast<std::uint64_t>(seed);
  if (!(t.intensity >= 0)) doc.fail(n["intensity_mps"], "turbulence.intensity_mps", "must be >= 0");
  if (!(t.airspeed > 10)) doc.fail(n["airspeed_mps"], "turbulence.airspeed_mps", "must be > 10");
  return t;
}

}  // namespace

FlightScenario load_flight_scenario(const std::string& path, double rate) {
  const YamlDoc doc = YamlDoc::load_file(path);
  const YAML::Node& root = doc.root();
  FlightScenario out;
  out.name = doc.text(root, "name", "name");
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
               "'" + m.kind + "' is not turn-entries or pushover-pullup");
    m.airspeed = opt(doc, root, "airspeed_mps", m.airspeed);
    m.bank = opt(doc, root, "bank_deg", m.bank / kDegToRad) * kDegToRad;
    m.roll_rate = opt(doc, root, "roll_rate_dps", m.roll_rate / kDegToRad) * kDegToRad;
    m.load_delta = opt(doc, root, "load_delta_g", m.load_delta);
    out.flight = offline::make_manoeuvre(m, doc.number(root, "duration_s", "duration_s"), rate);
  } else if (type == "approach") {
    doc.reject_unknown(root, {"name", "type", "duration_s", "turbulence", "start_altitude_m"}, "");
    offline::ApproachSpec a;
    a.turbulence = turbulence(doc, root);
    a.start_altitude = opt(doc, root, "start_altitude_m", a.start_altitude);
    out.flight = offline::make_approach(a, doc.number(root, "duration_s", "duration_s"), rate);
  } else if (type == "touch-and-go") {
    doc.reject_unknown(root,
                       {"name", "type", "turbulence", "approach_s", "flare_s", "sink_rate_mps",
                        "bump_g", "ground_s", "climb_s"},
                       "");
    offline::TouchAndGoSpec tg;
    tg.turbulence = turbulence(doc, root);
    tg.approach_time = opt(doc, root, "approach_s", tg.approach_time);
    tg.flare_time = opt(doc, root, "flare_s", tg.flare_time);
    tg.sink_rate = opt(doc, root, "sink_rate_mps", tg.sink_rate);
    tg.bump = opt(doc, root, "bump_g", tg.bump);
    tg.ground_time = opt(doc, root, "ground_s", tg.ground_time);
    tg.climb_time = opt(doc, root, "climb_s", tg.climb_time);
    if (tg.ground_time < 5)
      doc.fail(root["ground_s"], "ground_s", "must be >= 5 (braking, then take-off)");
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
             "'" + type + "' is not builtin, manoeuvre, approach, touch-and-go or csv");
  }
  return out;
}

}  // namespace motioncue::config
