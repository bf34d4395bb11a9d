// Washout parameter set files (configs/washout/*.yaml), read and written through the schema.
#pragma once

#include <string>
#include <vector>

#include "motioncue/washout/params.hpp"

namespace motioncue::config {

inline constexpr double kNominalLoopDt = 1.0 / 500.0;  // s: the suite's default washout rate

struct ParamSetFile {
  std::string configuration;  // name, e.g. "AW4G"
  washout::WashoutParams params;
  std::vector<std::string> notes;  // written as comments at the top (who stored it, when, ...)
};

// Every schema key of every section is required; unknown keys, values out of bounds, and sets
// whose filters are unstable at loop step loop_dt are errors "FILE:LINE: FIELD: message".
ParamSetFile load_param_set(const std::string& path, double loop_dt = kNominalLoopDt);
ParamSetFile parse_param_set(const std::string& text, const std::string& source,
                             double loop_dt = kNominalLoopDt);

// YAML text holding every parameter, numbers written so that they read back bit for bit.
std::string dump_param_set(const ParamSetFile& set);
// Writes to a temporary file next to `path` and renames it: never half a file.
void store_param_set(const std::string& path, const ParamSetFile& set);

// Shortest text that reads back as exactly v.
std::string format_exact(double v);

}  // namespace motioncue::config
