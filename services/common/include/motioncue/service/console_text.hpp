// What the instructor station writes, as plain functions (no terminal, no DDS): the status bar
// fitted to the terminal's width, parameter names matched and suggested, values parsed strictly
// and checked against the schema before anything is sent, units labelled.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motioncue/washout/param_schema.hpp"

namespace motioncue::service {

// One item of the status bar. Items keep their order on the bar; when the bar is too wide, the
// least important (highest rank) is shortened to `brief` first, then dropped (rank 0 items are
// never dropped, only cut at the end as a last resort).
struct BarItem {
  std::string full;
  std::string brief;  // the same item shorter ("" for: drop it at once)
  int rank = 0;       // 0: the most important
};

// The items joined by " | " in at most `width` characters.
std::string fit_bar(const std::vector<BarItem>& items, std::size_t width);

// "dimensionless" for the schema's "-", else the unit.
std::string unit_label(const std::string& unit);

// A value for display: the shortest of 1 to 15 significant digits that gives back `v` to 1e-12
// (relative), so 29.999999999999996 reads 30.
std::string format_value(double v);

// Text broken at spaces so that no line is wider than `width` (continuations indented by four).
std::string wrap(const std::string& text, std::size_t width);

// What a typed parameter name is: the parameter (exact, in any letter case, or the one name the
// text begins), or up to `max` suggestions (names that begin with it, end with it, or lie within
// two edits of it).
struct NameMatch {
  const washout::ParamSpec* spec = nullptr;
  std::vector<std::string> suggestions;
};
NameMatch match_param(std::string_view typed, std::size_t max = 8);

// A value typed for `s`, in its file unit: a plain decimal number (no hex, no inf or nan, no
// underflow to zero) inside the schema's bounds. Otherwise nullopt and the reason in `why`.
std::optional<double> parse_value(std::string_view text, const washout::ParamSpec& s,
                                  std::string* why);

// The parameter screen: name, symbol and description, then labelled unit, bounds, rate, present
// and target values, each line within 80 columns.
std::string describe_param(const washout::ParamSpec& s, std::optional<double> present,
                           std::optional<double> target);

// One line of a parameter listing (name, symbol, unit, description), at most `width` wide.
std::string list_line(const washout::ParamSpec& s, std::size_t width);

}  // namespace motioncue::service
