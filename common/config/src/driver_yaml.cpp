#include "motioncue/config/driver_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <stdexcept>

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

const int kBauds[] = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 921600, 1000000};

// A template text, checked where it stands (FrameTemplate's own message, with its position).
std::string template_text(const YamlDoc& doc, const YAML::Node& n, const std::string& key,
                          const std::string& field, const platform::FieldFormat& f, bool fields) {
  if (!n[key]) {
    if (fields) doc.fail(n, field, "missing key");
    return "";
  }
  const std::string t = n[key].IsNull() ? "" : doc.text(n, key, field);
  try {
    const platform::FrameTemplate ft(t, f);
    if (fields && ft.fields() == 0) doc.fail(n[key], field, "has no field <A1>..<A6>");
    if (!fields && ft.fields() != 0) doc.fail(n[key], field, "takes no field <A1>..<A6>");
  } catch (const std::invalid_argument& e) {
    doc.fail(n[key], field, e.what());
  }
  return t;
}

platform::FieldFormat field_format(const YamlDoc& doc, const YAML::Node& t, const std::string& p) {
  const YAML::Node f = doc.map(t, "field", p + "field");
  doc.reject_unknown(f, {"bits", "signed", "byte_order", "text", "lo", "hi"}, p + "field.");
  platform::FieldFormat out;
  const double bits = bounded(doc, f, "bits", p + "field.bits", 1, 32, 16);
  if (bits != std::floor(bits)) doc.fail(f["bits"], p + "field.bits", "must be a whole number");
  out.bits = static_cast<int>(bits);
  const auto flag = [&](const char* key, bool fallback) {
    if (!f[key]) return fallback;
    const std::string v = doc.text(f, key, p + "field." + key);
    if (v != "true" && v != "false") doc.fail(f[key], p + "field." + key, "must be true or false");
    return v == "true";
  };
  out.is_signed = flag("signed", false);
  out.text = flag("text", false);
  if (f["byte_order"]) {
    const std::string o = doc.text(f, "byte_order", p + "field.byte_order");
    if (o != "big" && o != "little")
      doc.fail(f["byte_order"], p + "field.byte_order", "must be big or little");
    out.big_endian = o == "big";
  }
  out.lo = doc.number(f, "lo", p + "field.lo");
  out.hi = doc.number(f, "hi", p + "field.hi");
  if (!(out.lo < out.hi)) doc.fail(f["hi"], p + "field.hi", "must be above field.lo");
  return out;
}

void template_section(const YamlDoc& doc, const YAML::Node& d, DriverConfig& c) {
  const YAML::Node t = doc.map(d, "template", "driver.template");
  const std::string p = "driver.template.";
  doc.reject_unknown(
      t, {"output", "baud", "rate_hz", "values", "pose_range", "field", "start", "frame", "stop"},
      p);
  c.output = doc.text(t, "output", p + "output");
  if (c.output.rfind("serial:", 0) == 0) {
    if (c.output.size() <= 7) doc.fail(t["output"], p + "output", "serial: needs a device path");
  } else if (c.output.rfind("udp:", 0) != 0 || !is_ipv4_endpoint(c.output.substr(4))) {
    doc.fail(t["output"], p + "output", "must be serial:PATH or udp:ADDR:PORT (IPv4)");
  }
  if (t["baud"]) {
    c.baud = static_cast<int>(doc.number(t, "baud", p + "baud"));
    if (std::find(std::begin(kBauds), std::end(kBauds), c.baud) == std::end(kBauds))
      doc.fail(t["baud"], p + "baud", "must be a standard rate (9600 ... 1000000)");
  }
  c.tmpl.rate_hz = bounded(doc, t, "rate_hz", p + "rate_hz", 1, 1000, c.tmpl.rate_hz);
  const std::string values = t["values"] ? doc.text(t, "values", p + "values") : "lengths";
  if (values != "lengths" && values != "pose")
    doc.fail(t["values"], p + "values", "must be lengths or pose");
  c.tmpl.pose = values == "pose";
  if (c.tmpl.pose) {
    const YAML::Node r = t["pose_range"];
    if (!r || !r.IsSequence() || r.size() != 6)
      doc.fail(r ? r : t, p + "pose_range", "with values: pose, six [lo, hi] pairs (m, rad)");
    for (std::size_t i = 0; i < 6; ++i) {
      const std::string f = p + "pose_range[" + std::to_string(i + 1) + "]";
      if (!r[i].IsSequence() || r[i].size() != 2) doc.fail(r[i], f, "must be [lo, hi]");
      YAML::Node pair;
      pair["lo"] = r[i][0];
      pair["hi"] = r[i][1];
      c.tmpl.pose_range[i] = {doc.number(pair, "lo", f), doc.number(pair, "hi", f)};
      if (!(c.tmpl.pose_range[i].first < c.tmpl.pose_range[i].second))
        doc.fail(r[i], f, "needs lo < hi");
    }
  }
  c.field = field_format(doc, t, p);
  c.frame = template_text(doc, t, "frame", p + "frame", c.field, true);
  c.start = template_text(doc, t, "start", p + "start", c.field, false);
  c.stop = template_text(doc, t, "stop", p + "stop", c.field, false);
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
  doc.reject_unknown(d, {"kind", "moog6dof2000e", "template"}, "driver.");
  c.kind = doc.text(d, "kind", "driver.kind");
  if (c.kind != "simulated" && c.kind != "moog6dof2000e" && c.kind != "template")
    doc.fail(d["kind"], "driver.kind", "must be simulated, moog6dof2000e or template");
  if (c.kind == "template") template_section(doc, d, c);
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
