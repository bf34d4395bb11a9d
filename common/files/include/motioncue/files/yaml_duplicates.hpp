// Duplicate keys in YAML: yaml-cpp keeps both and a lookup finds the first, so a repeated key
// in a configuration file would be ignored silently. Every loader refuses them, by line.
// (Header-only: the includer links yaml-cpp.)
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>

namespace motioncue::files {

struct DuplicateKey {
  std::string key;
  int line = 0, first_line = 0;  // 1-based: the repeat, and the key's first appearance
};

// The first key repeated within one mapping anywhere in `node`, depth first.
inline std::optional<DuplicateKey> find_duplicate_key(const YAML::Node& node) {
  if (node.IsMap()) {
    std::map<std::string, int> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const int line = it->first.Mark().line + 1;
      const auto [at, fresh] =
          seen.emplace(it->first.IsScalar() ? it->first.Scalar() : std::string(), line);
      if (!fresh) return DuplicateKey{at->first, line, at->second};
      if (auto d = find_duplicate_key(it->second)) return d;
    }
  } else if (node.IsSequence()) {
    for (const YAML::Node& n : node)
      if (auto d = find_duplicate_key(n)) return d;
  }
  return std::nullopt;
}

}  // namespace motioncue::files
