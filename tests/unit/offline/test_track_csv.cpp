#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/track.hpp"

namespace motioncue::offline {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_track_csv(text, "in.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

const std::string kHeader = "t,fx,fy,fz,p,q,r\n";

TEST(TrackCsv, ParsesRequiredAndOptionalColumns) {
  const Track t = parse_track_csv(
      "t,fx,fy,fz,p,q,r,on_ground,touchdown,turbulence\n"
      "0,0.5,0,-9.8,0,0,0.1,1,0,0\n0.01,0.6,0,-9.8,0,0,0.1,1,1,0.5\n0.02,0.7,0,-9.8,0,0,0.1,0,0,"
      "0\n",
      "in.csv");
  ASSERT_EQ(t.samples.size(), 3u);
  EXPECT_TRUE(t.has_flags);
  EXPECT_NEAR(t.dt, 0.01, 1e-15);
  EXPECT_EQ(t.samples[1].f[0], 0.6);
  EXPECT_TRUE(t.samples[1].touchdown);
  EXPECT_TRUE(t.samples[0].on_ground);
  EXPECT_EQ(t.samples[1].turbulence, 0.5);
}

TEST(TrackCsv, ErrorsNameTheLine) {
  EXPECT_EQ(error_of("t,fx,fy,fz,p,q\n0,0,0,0,0,0\n"),
            "in.csv:1: header must start with t,fx,fy,fz,p,q,r (column 7 is '')");
  EXPECT_EQ(error_of(kHeader + "0,0,0,-9.8,0,0,0\n0.01,0,0,-9.8,0,0\n"),
            "in.csv:3: expected 7 fields, found 6");
  EXPECT_EQ(error_of(kHeader + "0,0,0,-9.8,0,0,0\n0.01,0,x,-9.8,0,0,0\n"),
            "in.csv:3: column 'fy': 'x' is not a finite number");
  EXPECT_EQ(error_of(kHeader + "0,0,0,-9.8,0,0,0\n0.01,0,nan,-9.8,0,0,0\n"),
            "in.csv:3: column 'fy': 'nan' is not a finite number");
  EXPECT_EQ(error_of(kHeader + "0,0,0,-9.8,0,0,0\n0,0,0,-9.8,0,0,0\n"),
            "in.csv:3: time does not increase");
  // A field of 5 MB, or one of control bytes, is quoted in part, printable, with its length.
  EXPECT_EQ(error_of(kHeader + "0," + std::string(5'000'000, '9') + "x,0,-9.8,0,0,0\n"),
            "in.csv:2: column 'fx': '9999999999999999999999999999999999999999...' (5000001 "
            "bytes) is not a finite number");
  EXPECT_EQ(error_of(kHeader + "0,\x1b[2J,0,-9.8,0,0,0\n"),
            "in.csv:2: column 'fx': '\\x1b[2J' is not a finite number");
  EXPECT_NE(error_of(kHeader + "0,0,0,-9.8,0,0,0\n0.01,0,0,-9.8,0,0,0\n0.03,0,0,-9.8,0,0,0\n")
                .find("in.csv:4: time step"),
            std::string::npos);
  EXPECT_EQ(error_of("t,fx,fy,fz,p,q,r,wind\n"),
            "in.csv:1: unknown column 'wind' (optional columns: on_ground, touchdown, turbulence)");
  EXPECT_EQ(error_of("t,fx,fy,fz,p,q,r,touchdown\n0,0,0,-9.8,0,0,0,2\n"),
            "in.csv:2: touchdown must be 0 or 1");
  EXPECT_EQ(error_of(kHeader + "0,0,0,-9.8,0,0,0\n"), "in.csv:2: at least two samples are needed");
  EXPECT_EQ(error_of(""), "in.csv:1: empty file: expected a header row");
}

// The writer's fast path for small whole numbers must give the very text of the shortest form
// (std::to_chars), and every value must read back bit for bit: -0, the integer edges, fractions,
// huge, tiny and random bit patterns.
TEST(CsvWriter, WritesTheShortestFormOfEveryValue) {
  std::vector<double> values{0.0,
                             -0.0,
                             999,
                             -999,
                             1000,
                             -1000,
                             999.5,
                             1e300,
                             5e-324,
                             0.1,
                             -2.5,
                             16,
                             8,
                             1,
                             100,
                             1e5,
                             std::numeric_limits<double>::max()};
  for (int i = -1100; i <= 1100; ++i) values.push_back(i);
  std::mt19937_64 rng(7);
  while (values.size() < 20000) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  const std::string path = "/tmp/motioncue_csvwriter_" + std::to_string(::getpid()) + ".csv";
  {
    CsvWriter w(path);
    for (double v : values) {
      w.value(v);
      w.end_row();
    }
    w.close();
  }
  std::ifstream f(path);
  std::string line;
  for (double v : values) {
    ASSERT_TRUE(std::getline(f, line));
    char expected[64];
    *std::to_chars(expected, expected + sizeof expected, v).ptr = 0;
    EXPECT_EQ(line, expected);
    double back = 0;
    std::from_chars(line.data(), line.data() + line.size(), back);
    EXPECT_EQ(std::signbit(back), std::signbit(v)) << line;
    EXPECT_EQ(back, v) << line;
  }
  std::remove(path.c_str());
}

TEST(Track, ResampleInterpolatesLinearly) {
  Track in;
  in.dt = 0.1;
  for (int k = 0; k <= 10; ++k) {
    AircraftSample s;
    s.t = k * 0.1;
    s.f[0] = 2.0 * s.t;
    in.samples.push_back(s);
  }
  const Track out = resample(in, 50);
  ASSERT_EQ(out.samples.size(), 51u);
  for (const auto& s : out.samples) EXPECT_NEAR(s.f[0], 2.0 * s.t, 1e-12);
}

TEST(Scenarios, EachIsItsDocumentedFormula) {
  const Track lp = make_scenario("long-double-pulse", 100);
  EXPECT_EQ(lp.samples.size(), 2001u);
  EXPECT_EQ(lp.samples[150].f[0], 2.0);   // t = 1.5
  EXPECT_EQ(lp.samples[350].f[0], -2.0);  // t = 3.5
  EXPECT_EQ(lp.samples[600].f[0], 0.0);
  const Track vp = make_scenario("vert-double-pulse", 100);
  EXPECT_DOUBLE_EQ(vp.samples[150].f[2], -kGravity - 2.0);
  const Track roll = make_scenario("uncoordinated-roll", 100);
  const auto& s = roll.samples[200];  // t = 2 s: a quarter period in, phi_A = 10 deg
  EXPECT_NEAR(s.f[1], -kGravity * std::sin(10 * kDegToRad), 1e-9);
  EXPECT_NEAR(s.w[0], 0.0, 1e-12);
  const Track yaw = make_scenario("yaw-ramp", 100);
  EXPECT_NEAR(yaw.samples[200].w[2], 2.5 * kDegToRad, 1e-12);
  EXPECT_NEAR(yaw.samples[2000].w[2], 5 * kDegToRad, 1e-12);
  EXPECT_THROW(make_scenario("loop", 100), std::invalid_argument);
}

}  // namespace
}  // namespace motioncue::offline
