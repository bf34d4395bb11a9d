// Helpers shared by the YAML loaders: every error names the file, the line and the field.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

#include "motioncue/config/config_error.hpp"

namespace motioncue::config {

// Whole file as text; a missing or unreadable file is a ConfigError naming it.
std::string read_text_file(const std::string& path);

class YamlDoc {
 public:
  // Reads and parses the file; a missing file or a syntax error is a ConfigError.
  static YamlDoc load_file(const std::string& path);
  static YamlDoc parse(const std::string& text, const std::string& source);

  const YAML::Node& root() const { return root_; }
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& message) const;
  // A mapping node, or an error naming `field`.
  YAML::Node map(const YAML::Node& parent, const std::string& key, const std::string& field) const;
  double number(const YAML::Node& parent, const std::string& key, const std::string& field) const;
  std::string text(const YAML::Node& parent, const std::string& key,
                   const std::string& field) const;
  // A name shown in statuses, logs and the console: 1 to kMaxName printable ASCII characters.
  static constexpr std::size_t kMaxName = 64;
  std::string name(const YAML::Node& parent, const std::string& key,
                   const std::string& field) const;
  // Keys of `node` that are not in `allowed`: an error at the first of them.
  void reject_unknown(const YAML::Node& node, const std::set<std::string>& allowed,
                      const std::string& prefix) const;
  int line_of(const YAML::Node& parent, const std::string& key) const;

 private:
  YamlDoc(YAML::Node root, std::string source)
      : root_(std::move(root)), source_(std::move(source)) {}
  YAML::Node root_;
  std::string source_;
};

}  // namespace motioncue::config
