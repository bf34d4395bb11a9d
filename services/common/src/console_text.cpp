#include "motioncue/service/console_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace motioncue::service {

namespace {

constexpr std::string_view kSep = " | ";

std::size_t bar_width(const std::vector<BarItem>& items, const std::vector<int>& state) {
  std::size_t w = 0, n = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (state[i] == 2) continue;
    w += (state[i] == 0 ? items[i].full : items[i].brief).size();
    ++n;
  }
  return w + (n > 1 ? (n - 1) * kSep.size() : 0);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool starts_with(std::string_view s, std::string_view p) {
  return s.size() >= p.size() && s.compare(0, p.size(), p) == 0;
}

bool ends_with(std::string_view s, std::string_view p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

// Levenshtein distance, stopping early once it exceeds `limit`.
std::size_t edits(std::string_view a, std::string_view b, std::size_t limit) {
  if (a.size() > b.size() + limit || b.size() > a.size() + limit) return limit + 1;
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    std::size_t best = row[0];
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
      best = std::min(best, row[j]);
    }
    if (best > limit) return limit + 1;
  }
  return row[b.size()];
}

std::string fit(std::string s, std::size_t width) {
  if (s.size() > width) s = s.substr(0, width > 3 ? width - 3 : width) + (width > 3 ? "..." : "");
  return s;
}

}  // namespace

std::string fit_bar(const std::vector<BarItem>& items, std::size_t width) {
  std::vector<int> state(items.size(), 0);  // 0 full, 1 brief, 2 dropped
  const auto has_brief = [&](std::size_t i) {
    return !items[i].brief.empty() && items[i].brief != items[i].full;
  };
  const auto can_shrink = [&](std::size_t i) {
    if (state[i] == 2) return false;
    return items[i].rank > 0 || (state[i] == 0 && has_brief(i));
  };
  while (bar_width(items, state) > width) {
    // The least important item not yet at its shortest (the later of equals): brief, then gone.
    std::size_t pick = items.size();
    for (std::size_t i = 0; i < items.size(); ++i)
      if (can_shrink(i) && (pick == items.size() || items[i].rank >= items[pick].rank)) pick = i;
    if (pick == items.size()) break;
    state[pick] = state[pick] == 0 && has_brief(pick) ? 1 : 2;
  }
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (state[i] == 2) continue;
    if (!out.empty()) out += kSep;
    out += state[i] == 0 ? items[i].full : items[i].brief;
  }
  return fit(out, width);
}

std::string unit_label(const std::string& unit) {
  return unit == "-" ? "dimensionless" : unit;
}

std::string format_value(double v) {
  char buf[40];
  // Plain notation for whole-number magnitudes up to 15 digits (50, not 5e+01).
  const double a = std::abs(v);
  const int whole = a >= 1 && a < 1e15 ? static_cast<int>(std::floor(std::log10(a))) + 1 : 1;
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", std::max(p, whole), v);
    const double back = std::strtod(buf, nullptr);
    if (back == v || (p >= 15 && std::abs(back - v) <= 1e-12 * a)) break;
  }
  return buf;
}

std::string wrap(const std::string& text, std::size_t width) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    std::string_view line(text.data() + start, nl - start);
    std::size_t room = std::max<std::size_t>(width, 8);
    while (line.size() > room) {
      std::size_t cut = line.rfind(' ', room);
      if (cut == std::string_view::npos || cut == 0) cut = room;  // a word longer than a line
      out.append(line.substr(0, cut));
      out += "\n    ";  // a continuation, indented by four
      line.remove_prefix(std::min(line.size(), cut + (cut < line.size() && line[cut] == ' ')));
      room = std::max<std::size_t>(width, 8) - 4;
    }
    out.append(line);
    if (nl < text.size()) out += '\n';
    start = nl + 1;
  }
  return out;
}

NameMatch match_param(std::string_view typed, std::size_t max) {
  const auto& schema = washout::ParamSchema::instance();
  NameMatch m;
  if (const auto* s = schema.find(typed)) {
    m.spec = s;
    return m;
  }
  const std::string t = lower(typed);
  if (t.empty()) return m;
  std::vector<const washout::ParamSpec*> begin, others;
  for (const auto& s : schema.specs()) {
    const std::string n = lower(s.name);
    if (n == t) {
      m.spec = &s;
      return m;
    }
    if (starts_with(n, t))
      begin.push_back(&s);
    else if (ends_with(n, "." + t) || lower(s.symbol) == t || edits(n, t, 2) <= 2)
      others.push_back(&s);
  }
  if (begin.size() == 1 && others.empty()) {
    m.spec = begin.front();
    return m;
  }
  for (const auto* s : begin.empty() ? others : begin)
    if (m.suggestions.size() < max) m.suggestions.push_back(s->name);
  return m;
}

std::optional<double> parse_value(std::string_view text, const washout::ParamSpec& s,
                                  std::string* why) {
  const auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return std::nullopt;
  };
  const std::string t(text);
  // A plain decimal: sign, digits with at most one point, an optional exponent.
  std::size_t i = 0, digits = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  bool point = false;
  for (; i < t.size() && (std::isdigit(static_cast<unsigned char>(t[i])) || t[i] == '.'); ++i) {
    if (t[i] == '.') {
      if (point) break;
      point = true;
    } else {
      ++digits;
    }
  }
  if (digits > 0 && i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < t.size() && (t[j] == '+' || t[j] == '-')) ++j;
    std::size_t exp_digits = 0;
    for (; j < t.size() && std::isdigit(static_cast<unsigned char>(t[j])); ++j) ++exp_digits;
    if (exp_digits > 0) i = j;
  }
  if (t.empty() || digits == 0 || i != t.size())
    return fail("'" + t.substr(0, 40) + "' is not a number");
  errno = 0;
  const double v = std::strtod(t.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(v)) {
    bool zero = true;  // a literal zero is fine; 1e-400 is not zero
    for (char c : t) {
      if (c == 'e' || c == 'E') break;
      if (c >= '1' && c <= '9') zero = false;
    }
    if (!zero || !std::isfinite(v)) return fail("'" + t.substr(0, 40) + "' cannot be represented");
  }
  if (!(v >= s.min && v <= s.max))
    return fail(format_value(v) + " is outside " + s.name + "'s bounds, " + format_value(s.min) +
                " to " + format_value(s.max) + " " + unit_label(s.unit) + ": not sent");
  return v;
}

std::string describe_param(const washout::ParamSpec& s, std::optional<double> present,
                           std::optional<double> target) {
  const std::string unit = unit_label(s.unit);
  const std::string per = s.unit == "-" ? "per second" : s.unit + " per second";
  const auto value = [](std::optional<double> v) { return v ? format_value(*v) : "unknown"; };
  std::string out = fit(s.name + "  (" + s.symbol + ")  " + s.description, 79) + "\n";
  out += "  unit     " + unit + "\n";
  out += "  bounds   " + format_value(s.min) + " to " + format_value(s.max) + "\n";
  out += "  rate     " + format_value(s.rate_limit) + " " + per + " (live changes ramp at it)\n";
  out += "  present  " + value(present) + "    target  " + value(target) + "\n";
  return out;
}

std::string list_line(const washout::ParamSpec& s, std::size_t width) {
  return fit(fmt::format(FMT_STRING("{:<27} {:<9} {:<8} {}"), s.name, s.symbol,
                         s.unit == "-" ? "(none)" : s.unit, s.description),
             width);
}

}  // namespace motioncue::service
