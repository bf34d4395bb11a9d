// Hobby controllers' frame templates: literal bytes and six fields rendered to N bits, binary or
// decimal; values at the range's ends and beyond it (never written outside it), a non-finite
// value (nothing written), and the template's mistakes named by position.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "motioncue/platform/frame_template.hpp"

namespace motioncue::platform {
namespace {

std::string as_text(const std::vector<std::uint8_t>& b) {
  return std::string(b.begin(), b.end());
}

TEST(FrameTemplate, BinarySixteenBitFramesAreLaidOutAsTheTemplateSays) {
  FieldFormat f;
  f.bits = 16;
  f.lo = 0.7;
  f.hi = 1.1;  // actuator lengths, m
  FrameTemplate t("<255><255>F1<A1>2<A2>3<A3>4<A4>5<A5>6<A6>!", f);
  EXPECT_EQ(t.fields(), 6u);
  std::vector<std::uint8_t> out;
  ASSERT_TRUE(t.render({0.7, 1.1, 0.9, 0.7, 0.7, 0.7}, out));
  ASSERT_EQ(out.size(), 2u + 2 + 6 * 2 + 5 + 1);
  EXPECT_EQ(out[0], 255);
  EXPECT_EQ(out[1], 255);
  EXPECT_EQ(out[2], 'F');
  EXPECT_EQ(out[3], '1');
  EXPECT_EQ(out[4], 0x00);  // A1 = lo: 0
  EXPECT_EQ(out[5], 0x00);
  EXPECT_EQ(out[6], '2');
  EXPECT_EQ(out[7], 0xff);  // A2 = hi: 65535, big-endian
  EXPECT_EQ(out[8], 0xff);
  EXPECT_EQ(out[10], 0x80);  // A3 = the middle: 32768 (rounded from 32767.5)
  EXPECT_EQ(out[11], 0x00);
  EXPECT_EQ(out.back(), '!');
}

TEST(FrameTemplate, DecimalTextLittleEndianAndSignedFields) {
  FieldFormat dec;
  dec.bits = 10;
  dec.text = true;
  dec.lo = -1;
  dec.hi = 1;
  FrameTemplate t("A<A1>B<A2>C<A3>D<A4>E<A5>F<A6>X", dec);
  std::vector<std::uint8_t> out;
  ASSERT_TRUE(t.render({-1, 1, 0, -1, -1, -1}, out));
  EXPECT_EQ(as_text(out), "A0B1023C512D0E0F0X");
  FieldFormat le;
  le.bits = 16;
  le.big_endian = false;
  le.is_signed = true;
  le.lo = -1;
  le.hi = 1;
  FrameTemplate s("<A1><A2>", le);
  ASSERT_TRUE(s.render({-1, 1, 0, 0, 0, 0}, out));
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0], 0x00);  // -32768 little-endian: 00 80
  EXPECT_EQ(out[1], 0x80);
  EXPECT_EQ(out[2], 0xff);  // 32767: ff 7f
  EXPECT_EQ(out[3], 0x7f);
}

TEST(FrameTemplate, NothingIsWrittenOutsideTheRangeNorForANonFiniteValue) {
  FieldFormat f;
  f.bits = 8;
  f.lo = 0;
  f.hi = 2;
  FrameTemplate t("<A1><A2><A3><A4><A5><A6>", f);
  std::vector<std::uint8_t> out;
  ASSERT_TRUE(t.render({-5, 7, 1e300, -1e300, 2, 0}, out));
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0, 255, 255, 0, 255, 0}));
  EXPECT_EQ(t.clamped(), 4u);
  EXPECT_FALSE(t.render({std::nan(""), 0, 0, 0, 0, 0}, out));
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(t.render({0, 0, std::numeric_limits<double>::infinity(), 0, 0, 0}, out));
  // Every value of a sweep lands inside the field's integer range.
  for (double v = -10; v <= 10; v += 0.001) {
    const auto c = t.code(v);
    ASSERT_TRUE(c >= 0 && c <= 255) << v;
  }
}

TEST(FrameTemplate, AMistakeInTheTemplateIsNamedByItsPosition) {
  const FieldFormat f;
  const auto message = [&](const char* text) {
    try {
      FrameTemplate t(text, f);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("AB<A1"), "template, at character 3: '<' is not closed");
  EXPECT_EQ(message("<256>"), "template, at character 1: <256> is not a byte (0 to 255)");
  EXPECT_EQ(message("x<A7>"),
            "template, at character 2: <A7> is neither a byte <0>..<255> nor a field <A1>..<A6>");
  FieldFormat odd;
  odd.bits = 12;  // binary needs whole bytes
  EXPECT_THROW(FrameTemplate("<A1>", odd), std::invalid_argument);
  FieldFormat empty;
  empty.lo = empty.hi = 1;
  EXPECT_THROW(FrameTemplate("<A1>", empty), std::invalid_argument);
}

// What a controller reads back: every format parses to the values rendered, within the
// quantisation; a frame cut short, or with a literal that differs, is no frame.
TEST(FrameTemplate, AFrameParsesBackToItsValuesWithinTheQuantisation) {
  const std::array<double, 6> v{0.7, 1.1, 0.9123, 0.8, 1.05, 0.71};
  for (const bool text : {false, true})
    for (const bool sign : {false, true})
      for (const bool big : {false, true})
        for (const int bits : {8, 16, 24}) {
          FieldFormat f;
          f.bits = bits;
          f.is_signed = sign;
          f.big_endian = big;
          f.text = text;
          f.lo = 0.7;
          f.hi = 1.1;
          FrameTemplate t(
              text ? "A<A1>B<A2>C<A3>D<A4>E<A5>F<A6>X" : "<255><A1><A2><A3><A4><A5><A6>!", f);
          std::vector<std::uint8_t> out;
          ASSERT_TRUE(t.render(v, out));
          out.push_back(42);  // the next frame's first byte
          std::array<double, 6> back{};
          std::size_t used = 0;
          ASSERT_TRUE(t.parse(out.data(), out.size(), back, used)) << bits << text << sign << big;
          EXPECT_EQ(used, out.size() - 1);
          const double q = (f.hi - f.lo) / (std::ldexp(1.0, bits) - 1);
          for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(back[i], v[i], q / 2 + 1e-12);
          EXPECT_FALSE(t.parse(out.data(), out.size() - 3, back, used)) << "cut short";
          out[text ? 0 : 0] = 'Z';
          EXPECT_FALSE(t.parse(out.data(), out.size(), back, used)) << "another literal";
        }
}

// A stream read back in chunks of any size: the start, every frame, the stop, in order, with
// bytes that begin nothing skipped and counted.
TEST(FrameReader, ReadsStartFramesAndStopFromAStreamInAnyChunks) {
  FieldFormat f;
  f.lo = 0.7;
  f.hi = 1.1;
  const FrameTemplate start("<1>GO", f), frame("<255><255><A1><A2><A3><A4><A5><A6>", f),
      stop("<2>END", f);
  std::vector<std::uint8_t> stream = start.literal(), out;
  FrameTemplate render = frame;
  for (int k = 0; k < 50; ++k) {
    const double x = 0.8 + 0.002 * k;
    ASSERT_TRUE(render.render({x, x, x, x, x, x}, out));
    stream.insert(stream.end(), out.begin(), out.end());
    if (k == 20) stream.insert(stream.end(), {7, 7, 7});  // line noise
  }
  const auto end = stop.literal();
  stream.insert(stream.end(), end.begin(), end.end());
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{5}, std::size_t{17}, stream.size()}) {
    FrameReader r(start, frame, stop);
    std::vector<FrameReader::Event> ev;
    for (std::size_t at = 0; at < stream.size(); at += chunk)
      r.feed(stream.data() + at, std::min(chunk, stream.size() - at), ev);
    ASSERT_EQ(ev.size(), 52u) << "chunks of " << chunk;
    EXPECT_EQ(ev.front().kind, FrameReader::Kind::kStart);
    EXPECT_EQ(ev.back().kind, FrameReader::Kind::kStop);
    for (int k = 0; k < 50; ++k) {
      ASSERT_EQ(ev[1 + k].kind, FrameReader::Kind::kFrame);
      EXPECT_NEAR(ev[1 + k].values[3], 0.8 + 0.002 * k, 0.4 / 65535);
    }
    EXPECT_EQ(r.skipped(), 3u);
  }
}

}  // namespace
}  // namespace motioncue::platform
