#include "motioncue/config/washout_yaml.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>

#include "motioncue/config/yaml_util.hpp"
#include "motioncue/text/quote.hpp"
#include "motioncue/washout/param_schema.hpp"

namespace motioncue::config {

using washout::ParamSchema;

std::string format_exact(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

ParamSetFile parse_param_set(const std::string& text, const std::string& source, double loop_dt) {
  const YamlDoc doc = YamlDoc::parse(text, source);
  const YAML::Node& root = doc.root();
  const ParamSchema& schema = ParamSchema::instance();

  std::set<std::string> top{"configuration", "cost_order"};
  for (const auto& g : ParamSchema::groups()) top.insert(g);
  doc.reject_unknown(root, top, "");

  ParamSetFile out;
  out.configuration = doc.name(root, "configuration", "configuration");
  const std::string order = doc.text(root, "cost_order", "cost_order");
  const auto parsed_order = washout::parse_cost_order(order);
  if (!parsed_order)
    doc.fail(root["cost_order"], "cost_order", text::quoted(order) + " is not 2, 4, 6 or PL");
  out.params.cost_order = *parsed_order;

  std::map<std::string, YAML::Node> sections;
  for (const auto& g : ParamSchema::groups()) {
    sections[g] = doc.map(root, g, g);
    std::set<std::string> keys;
    for (const auto& s : schema.specs())
      if (s.group == g) keys.insert(s.key);
    doc.reject_unknown(sections[g], keys, g + ".");
  }
  for (const auto& s : schema.specs()) {
    const YAML::Node& sec = sections[s.group];
    const double v = doc.number(sec, s.key, s.name);
    if (v < s.min || v > s.max)
      doc.fail(sec[s.key], s.name,
               format_exact(v) + " " + s.unit + " is outside [" + format_exact(s.min) + ", " +
                   format_exact(s.max) + "]");
    s.ref(out.params) = s.from_file(v);
  }
  const auto issues = washout::validate(out.params, loop_dt);
  if (!issues.empty()) {
    const auto* spec = schema.find(issues.front().name);
    doc.fail(sections[spec->group][spec->key], issues.front().name, issues.front().message);
  }
  return out;
}

ParamSetFile load_param_set(const std::string& path, double loop_dt) {
  return parse_param_set(read_text_file(path), path, loop_dt);
}

std::string dump_param_set(const ParamSetFile& set) {
  const ParamSchema& schema = ParamSchema::instance();
  std::string out = "# motioncue washout parameter set (written by motioncue)\n";
  for (const std::string& n : set.notes) out += "# " + n + "\n";
  out += "configuration: " + set.configuration + "\n";
  out += "cost_order: " + std::string(washout::cost_order_name(set.params.cost_order)) + "\n";
  for (const auto& g : ParamSchema::groups()) {
    out += g + ":\n";
    for (const auto& s : schema.specs()) {
      if (s.group != g) continue;
      out += "  " + s.key + ": " + s.file_text(s.get(set.params));
      out += "  # " + s.symbol + ", " + s.unit + ": " + s.description + "\n";
    }
  }
  return out;
}

void store_param_set(const std::string& path, const ParamSetFile& set) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw ConfigError(path + ": cannot write file");
    f << dump_param_set(set);
    if (!f.flush()) throw ConfigError(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw ConfigError(path + ": cannot replace file");
  }
}

}  // namespace motioncue::config
