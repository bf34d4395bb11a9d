#include "motioncue/platform/frame_template.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motioncue::platform {

namespace {

[[noreturn]] void bad(std::size_t at, const std::string& what) {
  throw std::invalid_argument("template, at character " + std::to_string(at + 1) + ": " + what);
}

}  // namespace

FrameTemplate::FrameTemplate(std::string_view text, const FieldFormat& format) : f_(format) {
  if (f_.bits < 1 || f_.bits > 32) throw std::invalid_argument("a field has 1 to 32 bits");
  if (!(f_.lo < f_.hi) || !std::isfinite(f_.lo) || !std::isfinite(f_.hi))
    throw std::invalid_argument("a field's range needs finite lo < hi");
  if (!f_.text && f_.bits % 8 != 0)
    throw std::invalid_argument("a binary field is 8, 16, 24 or 32 bits");
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '<') {
      if (pieces_.empty() || pieces_.back().field >= 0) pieces_.push_back({});
      pieces_.back().bytes += text[i];
      continue;
    }
    const std::size_t close = text.find('>', i);
    if (close == std::string_view::npos) bad(i, "'<' is not closed");
    const std::string_view in = text.substr(i + 1, close - i - 1);
    if (in.size() == 2 && in[0] == 'A' && in[1] >= '1' && in[1] <= '6') {
      pieces_.push_back({in[1] - '1', {}});
      ++fields_;
    } else if (!in.empty() && in.size() <= 3 && in.find_first_not_of("0123456789") == in.npos) {
      const int b = std::stoi(std::string(in));
      if (b > 255) bad(i, "<" + std::string(in) + "> is not a byte (0 to 255)");
      if (pieces_.empty() || pieces_.back().field >= 0) pieces_.push_back({});
      pieces_.back().bytes += static_cast<char>(b);
    } else {
      bad(i, "<" + std::string(in) + "> is neither a byte <0>..<255> nor a field <A1>..<A6>");
    }
    i = close;
  }
}

std::int64_t FrameTemplate::code(double value) const {
  const double u = std::clamp((value - f_.lo) / (f_.hi - f_.lo), 0.0, 1.0);
  const double span = std::ldexp(1.0, f_.bits) - 1;  // 2^bits - 1 steps
  const auto c = static_cast<std::int64_t>(std::llround(u * span));
  return f_.is_signed ? c - (std::int64_t{1} << (f_.bits - 1)) : c;
}

double FrameTemplate::value_of(std::int64_t code) const {
  const double span = std::ldexp(1.0, f_.bits) - 1;
  const double c =
      static_cast<double>(f_.is_signed ? code + (std::int64_t{1} << (f_.bits - 1)) : code);
  return f_.lo + (f_.hi - f_.lo) * c / span;
}

bool FrameTemplate::parse(const std::uint8_t* data, std::size_t size, std::array<double, 6>& values,
                          std::size_t& used) const {
  values.fill(0);
  const std::int64_t lo = f_.is_signed ? -(std::int64_t{1} << (f_.bits - 1)) : 0;
  const std::int64_t hi = lo + (std::int64_t{1} << f_.bits) - 1;
  std::size_t at = 0;
  for (const Piece& p : pieces_) {
    if (p.field < 0) {
      if (size - at < p.bytes.size() ||
          !std::equal(p.bytes.begin(), p.bytes.end(), data + at,
                      [](char a, std::uint8_t b) { return static_cast<std::uint8_t>(a) == b; }))
        return false;
      at += p.bytes.size();
      continue;
    }
    std::int64_t c = 0;
    if (f_.text) {  // an optional '-', then up to 10 digits
      const bool neg = at < size && data[at] == '-';
      std::size_t k = at + (neg ? 1 : 0), digits = 0;
      for (; k < size && digits < 11 && data[k] >= '0' && data[k] <= '9'; ++k, ++digits)
        c = 10 * c + (data[k] - '0');
      if (digits == 0 || digits > 10) return false;
      c = neg ? -c : c;
      at = k;
    } else {
      const std::size_t n = static_cast<std::size_t>(f_.bits / 8);
      if (size - at < n) return false;
      std::uint64_t u = 0;
      for (std::size_t k = 0; k < n; ++k)
        u |= std::uint64_t{data[at + k]} << (8 * (f_.big_endian ? n - 1 - k : k));
      if (f_.is_signed && (u >> (f_.bits - 1)) & 1) u |= ~std::uint64_t{0} << f_.bits;  // sign
      c = static_cast<std::int64_t>(u);
      at += n;
    }
    if (c < lo || c > hi) return false;
    values[static_cast<std::size_t>(p.field)] = value_of(c);
  }
  used = at;
  return true;
}

std::vector<std::uint8_t> FrameTemplate::literal() const {
  std::vector<std::uint8_t> out;
  for (const Piece& p : pieces_) out.insert(out.end(), p.bytes.begin(), p.bytes.end());
  return out;
}

bool FrameTemplate::render(const std::array<double, 6>& values, std::vector<std::uint8_t>& out) {
  out.clear();
  for (double v : values)
    if (!std::isfinite(v)) return false;
  for (const Piece& p : pieces_) {
    if (p.field < 0) {
      out.insert(out.end(), p.bytes.begin(), p.bytes.end());
      continue;
    }
    const double v = values[static_cast<std::size_t>(p.field)];
    if (v < f_.lo || v > f_.hi) ++clamped_;
    const std::int64_t c = code(v);
    if (f_.text) {
      const std::string s = std::to_string(c);
      out.insert(out.end(), s.begin(), s.end());
      continue;
    }
    const auto u = static_cast<std::uint64_t>(c);  // two's complement for signed
    const int n = f_.bits / 8;
    for (int k = 0; k < n; ++k) {
      const int shift = 8 * (f_.big_endian ? n - 1 - k : k);
      out.push_back(static_cast<std::uint8_t>((u >> shift) & 0xff));
    }
  }
  return true;
}

FrameReader::FrameReader(const FrameTemplate& start, const FrameTemplate& frame,
                         const FrameTemplate& stop)
    : start_(start.literal()), stop_(stop.literal()), frame_(frame) {
  const FieldFormat& f = frame.format();
  longest_ =
      frame.literal().size() + frame.fields() * static_cast<std::size_t>(f.text ? 11 : f.bits / 8);
}

void FrameReader::feed(const std::uint8_t* data, std::size_t size, std::vector<Event>& out) {
  buf_.insert(buf_.end(), data, data + size);
  std::size_t at = 0;
  while (at < buf_.size()) {
    const std::uint8_t* p = buf_.data() + at;
    const std::size_t left = buf_.size() - at;
    Event e{Kind::kFrame, {}};
    std::size_t used = 0;
    const auto is = [&](const std::vector<std::uint8_t>& lit) {
      return !lit.empty() && left >= lit.size() && std::equal(lit.begin(), lit.end(), p);
    };
    if (is(start_)) {
      out.push_back({Kind::kStart, {}});
      at += start_.size();
    } else if (is(stop_)) {
      out.push_back({Kind::kStop, {}});
      at += stop_.size();
    } else if (frame_.parse(p, left, e.values, used) && used > 0) {
      out.push_back(e);
      at += used;
    } else if (left < longest_) {
      break;  // perhaps a frame not yet whole
    } else {
      ++skipped_;
      ++at;
    }
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(at));
}

}  // namespace motioncue::platform
