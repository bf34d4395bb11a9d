// motioncue's FlightGear protocol: datagrams as the protocol file lays them out, decoded; every
// other datagram refused whole, and counted by kind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <vector>

#include "motioncue/flightgear/protocol.hpp"

namespace motioncue::flightgear {
namespace {

Packet example() {
  Packet p;
  p.sim_time_s = 1234.5678;
  p.accel_fps2 = Vec3(1.5, -2.25, -31.5);
  p.rate_rps = Vec3(0.01, -0.02, 0.125);
  p.attitude_deg = Vec3(5, -3, 271);
  p.airspeed_kt = 101;
  p.altitude_agl_ft = 2999.5;
  p.turbulence = 0.25;
  p.paused = false;
  p.replay = true;
  p.crashed = false;
  p.wow = {true, false, true};
  return p;
}

// The protocol file's chunks, in order: their types (double, int) and the footer.
TEST(Protocol, TheDecoderReadsTheProtocolFilesLayout) {
  std::ifstream in(std::string(MOTIONCUE_CONFIG_DIR) + "/flightgear/motioncue.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  const std::regex type("<type>(\\w+)</type>");
  std::vector<std::string> types;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), type); it != std::sregex_iterator();
       ++it)
    types.push_back((*it)[1]);
  ASSERT_EQ(types.size(), kDoubles + kInts);
  for (std::size_t i = 0; i < types.size(); ++i)
    EXPECT_EQ(types[i], i < kDoubles ? "double" : "int") << "chunk " << i;
  EXPECT_NE(xml.find("<byte_order>network</byte_order>"), std::string::npos);
  EXPECT_NE(xml.find("<binary_footer>magic,0x4d430001</binary_footer>"), std::string::npos);
  EXPECT_EQ(kDatagramBytes, 132u);

  // A datagram laid out by hand as fgfs lays it out: big-endian doubles, ints, the footer.
  std::vector<std::uint8_t> d;
  auto put = [&d](std::uint64_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) d.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  const double values[kDoubles] = {7.5, 1, 2, -32, 0.1, 0.2, 0.3, 10, 20, 359, 90, 100, 0.5};
  for (double v : values) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    put(b, 8);
  }
  for (int v : {1, 0, 0, 0, 1, 0}) put(static_cast<std::uint64_t>(v), 4);
  put(0x4d430001, 4);
  Packet p;
  ASSERT_EQ(decode(d.data(), d.size(), p), Refusal::kNone);
  EXPECT_EQ(p.sim_time_s, 7.5);
  EXPECT_EQ(p.accel_fps2, Vec3(1, 2, -32));
  EXPECT_EQ(p.rate_rps, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(p.attitude_deg, Vec3(10, 20, 359));
  EXPECT_EQ(p.airspeed_kt, 90);
  EXPECT_EQ(p.altitude_agl_ft, 100);
  EXPECT_EQ(p.turbulence, 0.5);
  EXPECT_TRUE(p.paused);
  EXPECT_FALSE(p.replay);
  EXPECT_FALSE(p.crashed);
  EXPECT_TRUE(p.wow[1]);
  EXPECT_FALSE(p.wow[0] || p.wow[2]);
}

TEST(Protocol, EncodeAndDecodeAreInverse) {
  const auto d = encode(example());
  Packet p;
  ASSERT_EQ(decode(d.data(), d.size(), p), Refusal::kNone);
  const Packet e = example();
  EXPECT_EQ(p.sim_time_s, e.sim_time_s);
  EXPECT_EQ(p.accel_fps2, e.accel_fps2);
  EXPECT_EQ(p.attitude_deg, e.attitude_deg);
  EXPECT_EQ(p.replay, e.replay);
  EXPECT_EQ(p.wow, e.wow);
}

TEST(Protocol, AWrongLengthMagicVersionOrValueIsRefusedWhole) {
  const auto good = encode(example());
  Packet p;
  p.sim_time_s = -1;  // untouched by every refusal
  std::vector<std::uint8_t> d(good.begin(), good.end());
  d.pop_back();
  EXPECT_EQ(decode(d.data(), d.size(), p), Refusal::kLength);
  d = {good.begin(), good.end()};
  d.push_back(0);
  EXPECT_EQ(decode(d.data(), d.size(), p), Refusal::kLength);
  EXPECT_EQ(decode(nullptr, 0, p), Refusal::kLength);
  d = {good.begin(), good.end()};
  d[kDatagramBytes - 4] = 0x4e;
  EXPECT_EQ(decode(d.data(), d.size(), p), Refusal::kMagic);
  d = {good.begin(), good.end()};
  d[kDatagramBytes - 1] = 2;  // version 2, this length
  EXPECT_EQ(decode(d.data(), d.size(), p), Refusal::kVersion);
  d.insert(d.begin(), 8, 0);  // version 2, another length: still the version
  EXPECT_EQ(decode(d.data(), d.size(), p), Refusal::kVersion);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), HUGE_VAL}) {
    Packet e = example();
    e.accel_fps2[2] = bad;
    const auto nf = encode(e);
    EXPECT_EQ(decode(nf.data(), nf.size(), p), Refusal::kNonFinite);
  }
  EXPECT_EQ(p.sim_time_s, -1);
}

// Random bytes of every length up to a UDP datagram's: refused or decoded, never a crash, and a
// decoded one is all finite.
TEST(Protocol, FuzzedDatagramsNeverCrashTheDecoder) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> d(65507);
  std::size_t decoded = 0;
  for (int k = 0; k < 3000; ++k) {
    const std::size_t n = k < 300 ? static_cast<std::size_t>(k) : rng() % d.size();
    for (std::size_t i = 0; i < n; ++i) d[i] = static_cast<std::uint8_t>(rng());
    if (k % 3 == 0 && n >= 4) {  // often our footer, so the values are reached
      d[n - 4] = 0x4d, d[n - 3] = 0x43, d[n - 2] = 0, d[n - 1] = 1;
    }
    Packet p;
    if (decode(d.data(), n, p) == Refusal::kNone) {
      ++decoded;
      EXPECT_TRUE(std::isfinite(p.sim_time_s) && p.accel_fps2.allFinite() &&
                  p.rate_rps.allFinite() && p.attitude_deg.allFinite());
    }
  }
  EXPECT_GT(decoded, 0u) << "the fuzz never reached the values";
}

}  // namespace
}  // namespace motioncue::flightgear
