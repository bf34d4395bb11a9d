// Outside text (a field of a file, a name in a DDS sample) as an error message or a status quotes
// it: bounded, printable, and saying how long it was when cut. A 5 MB field or a 1 MB name
// never spreads into a log, a status or the console.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace motioncue::files {

// At most `max` bytes of `s` in single quotes, each byte outside printable ASCII as '?'; a longer
// text is cut and followed by its length: 'abc...' (5000000 bytes).
inline std::string quoted(std::string_view s, std::size_t max = 40) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  out += s.size() > max ? "...' (" + std::to_string(s.size()) + " bytes)" : "'";
  return out;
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

}  // namespace motioncue::files
