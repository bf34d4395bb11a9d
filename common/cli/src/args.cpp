#include "motioncue/cli/args.hpp"

#include <cstdio>
#include <stdexcept>

#include "motioncue/files/read_file.hpp"
#include "motioncue/files/yaml_duplicates.hpp"
#include "motioncue/text/quote.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "motioncue/cli/version.hpp"

#include <yaml-cpp/yaml.h>

namespace motioncue::cli {

Args::Args(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {
  flag("--help", "show this help and exit");
  flag("--version", "show the version and exit");
}

Args& Args::option(const std::string& name, const std::string& metavar, const std::string& help,
                   std::optional<std::string> default_value) {
  order_.push_back(name);
  opts_[name] = {metavar, help, std::move(default_value), false, std::nullopt};
  return *this;
}

Args& Args::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  opts_[name] = {"", help, std::nullopt, true, std::nullopt};
  return *this;
}

Args& Args::positionals(const std::string& metavar, const std::string& help) {
  pos_metavar_ = metavar;
  pos_help_ = help;
  return *this;
}

bool Args::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || !rest_.empty()) {
      if (pos_metavar_.empty()) throw UsageError("unexpected argument " + text::quoted(a));
      rest_.push_back(a);
      continue;
    }
    std::string value;
    bool inline_value = false;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      inline_value = true;
    }
    const auto it = opts_.find(a);
    if (it == opts_.end()) throw UsageError("unknown option " + text::quoted(a) + " (see --help)");
    if (it->second.is_flag) {
      if (inline_value) throw UsageError(a + " takes no value");
      values_[a] = "1";
    } else {
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError(a + " needs a value " + it->second.metavar);
        value = argv[++i];
      }
      values_[a] = value;
    }
  }
  if (has("--help")) {
    std::cout << help();
    return false;
  }
  if (has("--version")) {
    std::cout << program_ << " " << kVersion << "\n";
    return false;
  }
  return true;
}

void Args::apply_config_file(const std::string& path) {
  YAML::Node root;
  std::string text;
  try {
    text = files::read_regular_file(path, files::kMaxConfigBytes);
  } catch (const std::runtime_error& e) {
    throw FileError(e.what());
  }
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) throw FileError(path + ":1: the file must be a YAML mapping");
  if (const auto d = files::find_duplicate_key(root))
    throw FileError(path + ":" + std::to_string(d->line) + ": " + text::quoted(d->key) +
                    ": duplicate key (first on line " + std::to_string(d->first_line) + ")");
  for (auto it = root.begin(); it != root.end(); ++it) {
    // A key is echoed only as a name it could be: an unknown one, quoted in part (a file that
    // is no configuration, /etc/shadow say, is not shown).
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
    const std::string at = path + ":" + std::to_string(it->first.Mark().line + 1) + ": ";
    const auto o = opts_.find("--" + key);
    if (o == opts_.end() || key == "help" || key == "version" || key == "config")
      throw FileError(at + text::quoted(key) + ": unknown key");
    if (!it->second.IsScalar()) throw FileError(at + key + ": must be a single value");
    if (values_.count(o->first)) continue;  // the command line wins
    const std::string v = it->second.Scalar();
    origins_[o->first] = at + key;
    if (o->second.is_flag) {
      if (v == "true")
        values_[o->first] = "1";
      else if (v != "false")
        throw FileError(at + key + ": must be true or false");
    } else {
      values_[o->first] = v;
    }
  }
}

bool Args::has(const std::string& name) const {
  return values_.count(name) > 0;
}

std::string Args::get(const std::string& name) const {
  if (const auto v = values_.find(name); v != values_.end()) return v->second;
  const auto o = opts_.find(name);
  if (o != opts_.end() && o->second.def) return *o->second.def;
  throw UsageError("missing " + name + (o != opts_.end() ? " " + o->second.metavar : ""));
}

std::string Args::where(const std::string& name) const {
  const auto it = origins_.find(name);
  return it != origins_.end() ? it->second : name;
}

void Args::fail(const std::string& name, const std::string& message) const {
  if (origins_.count(name)) throw FileError(where(name) + ": " + message);
  throw UsageError(where(name) + ": " + message);
}

Args& Args::range(const std::string& name, double lo, double hi, const std::string& unit,
                  bool lo_open) {
  const auto o = opts_.find(name);
  if (o == opts_.end() || o->second.is_flag)
    throw std::logic_error("range() for " + name + ", which is no option taking a value");
  o->second.range = Range{lo, hi, unit, lo_open};
  return *this;
}

std::string Args::Range::text() const {
  const auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return std::string(buf);
  };
  return (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + "]" + (unit.empty() ? "" : " " + unit);
}

double Args::get_double(const std::string& name) const {
  const std::string s = get(name);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
    fail(name, text::quoted(s) + " is not a finite number");
  const auto o = opts_.find(name);
  if (o != opts_.end() && o->second.range) {
    const Range& r = *o->second.range;
    if (!((r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi)) fail(name, "must be in " + r.text());
  }
  return v;
}

long Args::get_int(const std::string& name, long lo, long hi) const {
  const std::string s = get(name);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0 || v < lo || v > hi)
    fail(name, text::quoted(s) + " is not a whole number in [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  return v;
}

std::string Args::help() const {
  std::string h = "usage: " + program_ + " [options]" +
                  (pos_metavar_.empty() ? "" : " " + pos_metavar_) + "\n" + summary_ + "\n\n";
  if (!pos_help_.empty()) h += pos_help_ + "\n\n";
  h += "options:\n";
  for (const auto& n : order_) {
    const Opt& o = opts_.at(n);
    std::string left = "  " + n + (o.is_flag ? "" : " " + o.metavar);
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "  ";
    h += left + o.help + (o.range ? ", in " + o.range->text() : "") +
         (o.def ? " (default " + *o.def + ")" : "") + "\n";
  }
  return h;
}

int tool_main(const char* program, int argc, char** argv,
              const std::function<int(int, char**)>& run) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace motioncue::cli
