#include "motioncue/config/yaml_util.hpp"

#include "motioncue/files/read_file.hpp"
#include "motioncue/files/yaml_duplicates.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include "motioncue/text/quote.hpp"

namespace motioncue::config {

std::string read_text_file(const std::string& path) {
  try {
    return files::read_regular_file(path, files::kMaxConfigBytes);
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
}

YamlDoc YamlDoc::load_file(const std::string& path) {
  return parse(read_text_file(path), path);
}

YamlDoc YamlDoc::parse(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) throw ConfigError(source + ":1: the file must be a YAML mapping");
    if (const auto d = files::find_duplicate_key(root))
      throw ConfigError(source + ":" + std::to_string(d->line) + ": " + d->key +
                        ": duplicate key (first on line " + std::to_string(d->first_line) + ")");
    return YamlDoc(root, source);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
}

void YamlDoc::fail(const YAML::Node& at, const std::string& field,
                   const std::string& message) const {
  const int line = at.IsDefined() && at.Mark().line >= 0 ? at.Mark().line + 1 : 1;
  throw ConfigError(source_ + ":" + std::to_string(line) + ": " + field + ": " + message);
}

int YamlDoc::line_of(const YAML::Node& parent, const std::string& key) const {
  for (auto it = parent.begin(); it != parent.end(); ++it)
    if (it->first.Scalar() == key) return it->first.Mark().line + 1;
  return parent.Mark().line + 1;
}

YAML::Node YamlDoc::map(const YAML::Node& parent, const std::string& key,
                        const std::string& field) const {
  const YAML::Node n = parent[key];
  if (!n) fail(parent, field, "missing section");
  if (!n.IsMap()) fail(n, field, "must be a mapping of keys to values");
  return n;
}

double YamlDoc::number(const YAML::Node& parent, const std::string& key,
                       const std::string& field) const {
  const YAML::Node n = parent[key];
  if (!n) fail(parent, field, "missing key");
  if (!n.IsScalar()) fail(n, field, "must be a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, field, text::quoted(n.Scalar()) + " is not a number");
  }
  if (!std::isfinite(v)) fail(n, field, text::quoted(n.Scalar()) + " is not a finite number");
  return v;
}

std::string YamlDoc::text(const YAML::Node& parent, const std::string& key,
                          const std::string& field) const {
  const YAML::Node n = parent[key];
  if (!n) fail(parent, field, "missing key");
  if (!n.IsScalar()) fail(n, field, "must be a single value");
  return n.Scalar();
}

std::string YamlDoc::name(const YAML::Node& parent, const std::string& key,
                          const std::string& field) const {
  std::string s = text(parent, key, field);
  if (!text::plain_name(s, kMaxName))
    fail(parent[key], field,
         text::quoted(s) + " is not a name: 1 to " + std::to_string(kMaxName) +
             " printable ASCII characters");
  return s;
}

void YamlDoc::reject_unknown(const YAML::Node& node, const std::set<std::string>& allowed,
                             const std::string& prefix) const {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!allowed.count(k))
      fail(it->first, prefix + (text::plain_name(k) ? k : text::quoted(k)), "unknown key");
  }
}

}  // namespace motioncue::config
