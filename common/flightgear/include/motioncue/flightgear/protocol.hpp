// motioncue's FlightGear protocol (configs/flightgear/motioncue.xml): what fgfs sends once a
// frame, decoded and checked, and the same encoded (for tests and for replaying a recording).
// Plain C++: no sockets, no clock.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "motioncue/math/frames.hpp"

namespace motioncue::flightgear {

inline constexpr std::uint16_t kFooterMagic = 0x4d43;  // "MC", the footer's high half
inline constexpr std::uint16_t kProtocolVersion = 1;   // its low half
inline constexpr std::size_t kDoubles = 13, kInts = 6;
inline constexpr std::size_t kDatagramBytes = kDoubles * 8 + kInts * 4 + 4;  // 132

// One datagram in FlightGear's units and axes (body: x forward, y right, z down).
struct Packet {
  double sim_time_s = 0;
  Vec3 accel_fps2 = Vec3(0, 0, -32.174);  // the pilot's specific force, ft/s^2
  Vec3 rate_rps = Vec3::Zero();           // body rates p, q, r, rad/s
  Vec3 attitude_deg = Vec3::Zero();       // roll, pitch, heading
  double airspeed_kt = 0, altitude_agl_ft = 0;
  double turbulence = 0;  // FlightGear's magnitude-norm: 0 none .. 1 severe
  bool paused = false, replay = false, crashed = false;
  std::array<bool, 3> wow{};  // weight on wheels, gear 0..2
};

enum class Refusal : std::uint8_t { kNone, kLength, kMagic, kVersion, kNonFinite };
std::string_view refusal_name(Refusal r);  // "length", "magic", ...

// A datagram of exactly kDatagramBytes, footer kFooterMagic and kProtocolVersion, every value
// finite, into `out`; otherwise the refusal and `out` untouched. (A footer of our magic with
// another version is a version refusal whatever its length.)
Refusal decode(const std::uint8_t* data, std::size_t size, Packet& out);
std::array<std::uint8_t, kDatagramBytes> encode(const Packet& p);

}  // namespace motioncue::flightgear
