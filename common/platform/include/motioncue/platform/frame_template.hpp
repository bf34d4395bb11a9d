// A hobby motion controller's frame, as "interface output" templates describe it (SimTools,
// FlyPT Mover, SimHub style; Arduino, ODrive and AASD servo controllers take such frames over a
// serial port or UDP): literal bytes and six fields, <A1> .. <A6>, each a value in a configured
// range written as an N-bit integer, binary (either byte order) or decimal text. Plain C++: the
// template driver (issue 25) writes what this renders.
//
// Template text: <N> is the byte N (0 to 255), <A1> .. <A6> a field, any other character itself.
// For example "<255><255>F1<A1>2<A2>3<A3>4<A4>5<A5>6<A6>!" or "A<A1>B<A2>C<A3>D<A4>E<A5>F<A6>X".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace motioncue::platform {

struct FieldFormat {
  int bits = 16;  // 1 to 32
  bool is_signed =
      false;  // the range maps onto [-2^(bits-1), 2^(bits-1) - 1], else [0, 2^bits - 1]
  bool big_endian = true;  // binary fields: the byte order
  bool text = false;       // decimal text instead of binary
  double lo = 0, hi = 1;   // the values' range (lo < hi); a value beyond it is clamped into it
};

class FrameTemplate {
 public:
  // Throws std::invalid_argument naming the position of what is wrong (an unclosed <, a byte
  // above 255, a field other than A1..A6, a format whose bits or range cannot be).
  FrameTemplate(std::string_view text, const FieldFormat& format);

  // The frame for six values, into `out` (replaced). False, and `out` empty, when a value is not
  // finite: nothing is written then. A value beyond the range is written at its end, and counted.
  bool render(const std::array<double, 6>& values, std::vector<std::uint8_t>& out);

  // The integer a value is written as (clamped into the range), and the value a code stands for.
  std::int64_t code(double value) const;
  double value_of(std::int64_t code) const;
  // A frame at the start of `data` read back (a controller's side, the emulator's checks): the
  // six values (a field the template lacks stays 0) and the bytes it took. False when the bytes
  // are not such a frame (yet): a literal that differs, a field out of its codes, too few bytes.
  bool parse(const std::uint8_t* data, std::size_t size, std::array<double, 6>& values,
             std::size_t& used) const;
  // The same template's bytes when it has no fields (a start or stop string).
  std::vector<std::uint8_t> literal() const;
  unsigned long long clamped() const { return clamped_; }
  const FieldFormat& format() const { return f_; }
  std::size_t fields() const { return fields_; }

 private:
  struct Piece {
    int field = -1;  // 0..5, or -1 for the literal bytes
    std::string bytes;
  };
  std::vector<Piece> pieces_;
  FieldFormat f_;
  std::size_t fields_ = 0;
  unsigned long long clamped_ = 0;
};

// A controller's side: a byte stream (a serial line, datagrams) read back into the start
// strings, frames and stop strings it carries. Bytes that begin none of them are skipped and
// counted; a frame cut short waits for the rest.
class FrameReader {
 public:
  enum class Kind { kStart, kFrame, kStop };
  struct Event {
    Kind kind;
    std::array<double, 6> values{};  // a frame's
  };
  FrameReader(const FrameTemplate& start, const FrameTemplate& frame, const FrameTemplate& stop);
  void feed(const std::uint8_t* data, std::size_t size, std::vector<Event>& out);
  unsigned long long skipped() const { return skipped_; }

 private:
  std::vector<std::uint8_t> start_, stop_, buf_;
  FrameTemplate frame_;
  std::size_t longest_;  // the longest a frame can be
  unsigned long long skipped_ = 0;
};

}  // namespace motioncue::platform
