#include "motioncue/config/supervisor_yaml.hpp"

#include "motioncue/config/yaml_util.hpp"
#include "motioncue/text/quote.hpp"

namespace motioncue::config {

std::string relative_to(const std::string& file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const auto slash = file.rfind('/');
  return (slash == std::string::npos ? std::string() : file.substr(0, slash + 1)) + path;
}

supervisor::Schedule load_schedule(const std::string& path, double loop_dt) {
  const YamlDoc doc = YamlDoc::load_file(path);
  const YAML::Node& root = doc.root();
  doc.reject_unknown(root, {"sets", "rules", "default"}, "");
  supervisor::Schedule s;
  const YAML::Node sets = doc.map(root, "sets", "sets");
  for (auto it = sets.begin(); it != sets.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (!text::plain_name(key, YamlDoc::kMaxName))
      doc.fail(it->first, "sets", text::quoted(key) + " is not a set name");
    if (!it->second.IsScalar()) doc.fail(it->second, "sets." + key, "must be a file name");
    const ParamSetFile f = load_param_set(relative_to(path, it->second.Scalar()), loop_dt);
    s.sets[key] = {f.configuration, f.params};
  }
  s.default_set = doc.name(root, "default", "default");
  if (!s.sets.count(s.default_set))
    doc.fail(root["default"], "default", text::quoted(s.default_set) + " is not in sets");
  const YAML::Node rules = root["rules"];
  if (!rules || !rules.IsSequence()) doc.fail(root, "rules", "must be a list of rules");
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const YAML::Node r = rules[i];
    const std::string f = "rules[" + std::to_string(i + 1) + "]";
    if (!r.IsMap()) doc.fail(r, f, "must be a mapping");
    doc.reject_unknown(r, {"phase", "on_ground", "touchdown", "turbulence_at_least", "set"},
                       f + ".");
    supervisor::ScheduleRule rule;
    rule.phase = doc.text(r, "phase", f + ".phase");
    rule.set = doc.name(r, "set", f + ".set");
    if (!s.sets.count(rule.set))
      doc.fail(r["set"], f + ".set", text::quoted(rule.set) + " is not in sets");
    for (const char* flag : {"on_ground", "touchdown"}) {
      if (!r[flag]) continue;
      const std::string v = doc.text(r, flag, f + "." + flag);
      if (v != "true" && v != "false") doc.fail(r[flag], f + "." + flag, "must be true or false");
      (std::string(flag) == "on_ground" ? rule.on_ground : rule.touchdown) = v == "true";
    }
    if (r["turbulence_at_least"])
      rule.turbulence_at_least = doc.number(r, "turbulence_at_least", f + ".turbulence_at_least");
    if (!rule.on_ground && !rule.touchdown && !rule.turbulence_at_least)
      doc.fail(r, f, "names no condition: it would always match");
    s.rules.push_back(rule);
  }
  return s;
}

PilotProfile load_pilot(const std::string& path) {
  const YamlDoc doc = YamlDoc::load_file(path);
  const YAML::Node& root = doc.root();
  doc.reject_unknown(root, {"pilot", "params", "schedule"}, "");
  PilotProfile p;
  p.pilot = doc.name(root, "pilot", "pilot");
  p.params = relative_to(path, doc.text(root, "params", "params"));
  read_text_file(p.params);  // exists: an error names the file now, not at the session's start
  if (root["schedule"]) p.schedule = relative_to(path, doc.text(root, "schedule", "schedule"));
  return p;
}

}  // namespace motioncue::config
