// Outside text (a field of a file, a name in a DDS sample) as an error message or a status quotes
// it: bounded, printable, and saying how long it was when cut. A 5 MB field or a 1 MB name
// never spreads into a log, a status or the console.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

namespace motioncue::text {

// At most `max` bytes of `s`, each byte outside printable ASCII (and the backslash) escaped as
// \xHH, so that no control character (ESC, BEL, a newline that would start a forged log line)
// reaches a log, a state or a terminal; a longer text is cut and followed by "..." and its
// length: abc... (5000000 bytes). The one helper for outside text: every other form calls it.
inline std::string escaped(std::string_view s, std::size_t max = 40) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    }
  }
  if (s.size() > max) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

// The same in single quotes: 'abc...' (5000000 bytes).
inline std::string quoted(std::string_view s, std::size_t max = 40) {
  const std::string out = "'" + escaped(s.substr(0, std::min(s.size(), max)), max);
  if (s.size() <= max) return out + "'";
  return out + "...' (" + std::to_string(s.size()) + " bytes)";
}

// A name fit to be echoed as it is: 1 to `max` bytes, each printable ASCII.
inline bool plain_name(std::string_view s, std::size_t max = 64) {
  if (s.empty() || s.size() > max) return false;
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) return false;
  }
  return true;
}

}  // namespace motioncue::text
