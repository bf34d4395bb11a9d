#include "motioncue/config/driver_yaml.hpp"

#include <cstdlib>

#include "motioncue/config/yaml_util.hpp"

namespace motioncue::config {

namespace {

double bounded(const YamlDoc& doc, const YAML::Node& n, const std::string& key,
               const std::string& field, double lo, double hi, double fallback) {
  if (!n[key]) return fallback;
  const double v = doc.number(n, key, field);
  if (!(v >= lo && v <= hi))
    doc.fail(n[key], field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

std::string endpoint(const YamlDoc& doc, const YAML::Node& n, const std::string& key,
                     const std::string& field, const std::string& fallback) {
  if (!n[key]) {
    if (fallback.empty()) doc.fail(n, field, "missing key");
    return fallback;
  }
  const std::string v = doc.text(n, key, field);
  if (!is_ipv4_endpoint(v)) doc.fail(n[key], field, "must be ADDR:PORT (an IPv4 address)");
  return v;
}

}  // namespace

bool is_ipv4_endpoint(const std::string& s) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || colon + 1 == s.size() || s.size() - colon > 6) return false;
  for (std::size_t i = colon + 1; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  if (std::atol(s.c_str() + colon + 1) > 65535) return false;
  int parts = 0, digits = 0, value = 0;
  for (std::size_t i = 0; i <= colon; ++i) {
    const char c = i == colon ? '.' : s[i];
    if (c == '.') {
      if (digits == 0 || value > 255) return false;
      ++parts;
      digits = value = 0;
    } else if (c >= '0' && c <= '9' && digits < 3) {
      value = 10 * value + (c - '0');
      ++digits;
    } else {
      return false;
    }
  }
  return parts == 4;
}

DriverConfig parse_driver(const std::string& text, const std::string& source) {
  const YamlDoc doc = YamlDoc::parse(text, source);
  DriverConfig c;
  const YAML::Node& root = doc.root();
  if (!root.IsMap() || !root["driver"]) return c;
  const YAML::Node d = doc.map(root, "driver", "driver");
  doc.reject_unknown(d, {"kind", "moog6dof2000e"}, "driver.");
  c.kind = doc.text(d, "kind", "driver.kind");
  if (c.kind != "simulated" && c.kind != "moog6dof2000e")
    doc.fail(d["kind"], "driver.kind", "must be simulated or moog6dof2000e");
  if (c.kind != "moog6dof2000e") return c;
  const YAML::Node m = doc.map(d, "moog6dof2000e", "driver.moog6dof2000e");
  const std::string p = "driver.moog6dof2000e.";
  doc.reject_unknown(
      m, {"base", "bind", "rate_hz", "silent_s", "engage_timeout_s", "park_timeout_s"}, p);
  c.base = endpoint(doc, m, "base", p + "base", "");
  c.bind = endpoint(doc, m, "bind", p + "bind", c.bind);
  c.moog.rate_hz = bounded(doc, m, "rate_hz", p + "rate_hz", 10, 500, c.moog.rate_hz);
  c.moog.silent_s = bounded(doc, m, "silent_s", p + "silent_s", 0.05, 5, c.moog.silent_s);
  c.moog.engage_timeout_s =
      bounded(doc, m, "engage_timeout_s", p + "engage_timeout_s", 1, 600, c.moog.engage_timeout_s);
  c.moog.park_timeout_s =
      bounded(doc, m, "park_timeout_s", p + "park_timeout_s", 1, 600, c.moog.park_timeout_s);
  return c;
}

DriverConfig load_driver(const std::string& path) {
  return parse_driver(read_text_file(path), path);
}

}  // namespace motioncue::config
