// Command-line options, declared once per executable: parsing, --help and --version come from
// the declaration. Errors are thrown as UsageError with a message for the user.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace motioncue::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// An error in --config's file (or a value taken from it): bad configuration, not bad usage (exit
// 1, not 2). Its message names the file, the line and the key.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(std::string program, std::string summary);

  // An option taking a value ("--rate HZ") or a flag ("--list-scenarios").
  Args& option(const std::string& name, const std::string& metavar, const std::string& help,
               std::optional<std::string> default_value = std::nullopt);
  Args& flag(const std::string& name, const std::string& help);
  // The bounds of a numeric option, checked in one place: get_double() refuses a value outside
  // them, "must be in [LO, HI] UNIT" (an open lower bound: "(LO, HI]"), and the help shows them.
  Args& range(const std::string& name, double lo, double hi, const std::string& unit = "",
              bool lo_open = false);
  // Words after the options (subcommands and their arguments), allowed when declared.
  Args& positionals(const std::string& metavar, const std::string& help);

  // Returns false when --help or --version was printed (exit 0). Throws UsageError.
  bool parse(int argc, char** argv);
  // Fills options not given on the command line from a YAML mapping whose keys are the option
  // names without "--" (a flag takes true or false). Unknown keys and bad values are errors
  // "FILE:LINE: KEY: message" (UsageError).
  void apply_config_file(const std::string& path);

  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;  // value or default; UsageError if neither
  double get_double(const std::string& name) const;
  long get_int(const std::string& name, long lo, long hi) const;
  const std::vector<std::string>& rest() const { return rest_; }
  // How to name an option in an error about its value: "FILE:LINE: key" when the value came
  // from --config's file, else "--name".
  std::string where(const std::string& name) const;
  // Throws the error for option `name`'s value: "WHERE: message", a FileError when the value came
  // from --config's file, else a UsageError.
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;
  std::string help() const;

 private:
  struct Range {
    double lo, hi;
    std::string unit;
    bool lo_open;
    std::string text() const;  // "[100, 10000] Hz"
  };
  struct Opt {
    std::string metavar, help;
    std::optional<std::string> def;
    bool is_flag;
    std::optional<Range> range;
  };
  std::string program_, summary_, pos_metavar_, pos_help_;
  std::vector<std::string> order_;
  std::map<std::string, Opt> opts_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> origins_;  // option -> "FILE:LINE: key" (from a file)
  std::vector<std::string> rest_;
};

// The main of a tool without DDS: runs `run`, and says "PROGRAM: message" for an error: exit 2
// for bad usage, 1 for any other (configuration and input errors name file, line and field).
int tool_main(const char* program, int argc, char** argv,
              const std::function<int(int, char**)>& run);

}  // namespace motioncue::cli
