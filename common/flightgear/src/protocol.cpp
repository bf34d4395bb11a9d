#include "motioncue/flightgear/protocol.hpp"

#include <cmath>
#include <cstring>

#include "motioncue/math/big_endian.hpp"

namespace motioncue::flightgear {

namespace {

// The protocol's order of values: the chunks of motioncue.xml.
struct Fields {
  std::array<double*, kDoubles> d;
  std::array<bool*, kInts> i;
};
Fields fields_of(Packet& p) {
  return {{&p.sim_time_s, &p.accel_fps2[0], &p.accel_fps2[1], &p.accel_fps2[2], &p.rate_rps[0],
           &p.rate_rps[1], &p.rate_rps[2], &p.attitude_deg[0], &p.attitude_deg[1],
           &p.attitude_deg[2], &p.airspeed_kt, &p.altitude_agl_ft, &p.turbulence},
          {&p.paused, &p.replay, &p.crashed, &p.wow[0], &p.wow[1], &p.wow[2]}};
}

}  // namespace

std::string_view refusal_name(Refusal r) {
  switch (r) {
    case Refusal::kNone:
      return "none";
    case Refusal::kLength:
      return "length";
    case Refusal::kMagic:
      return "magic";
    case Refusal::kVersion:
      return "version";
    case Refusal::kNonFinite:
      return "non-finite value";
  }
  return "?";
}

Refusal decode(const std::uint8_t* data, std::size_t size, Packet& out) {
  if (size >= 4) {
    const std::uint32_t footer = wire::get32(data + size - 4);
    if ((footer >> 16) == kFooterMagic && (footer & 0xffff) != kProtocolVersion)
      return Refusal::kVersion;
  }
  if (size != kDatagramBytes) return Refusal::kLength;
  const std::uint32_t footer = wire::get32(data + size - 4);
  if ((footer >> 16) != kFooterMagic) return Refusal::kMagic;
  Packet p;
  const Fields f = fields_of(p);
  for (std::size_t k = 0; k < kDoubles; ++k) {
    *f.d[k] = wire::bits_as<double>(wire::get64(data + 8 * k));
    if (!std::isfinite(*f.d[k])) return Refusal::kNonFinite;
  }
  for (std::size_t k = 0; k < kInts; ++k) *f.i[k] = wire::get32(data + 8 * kDoubles + 4 * k) != 0;
  out = p;
  return Refusal::kNone;
}

std::array<std::uint8_t, kDatagramBytes> encode(const Packet& p) {
  std::array<std::uint8_t, kDatagramBytes> out{};
  Packet copy = p;
  const Fields f = fields_of(copy);
  for (std::size_t k = 0; k < kDoubles; ++k)
    wire::put64(out.data() + 8 * k, wire::bits_as<std::uint64_t>(*f.d[k]));
  for (std::size_t k = 0; k < kInts; ++k)
    wire::put32(out.data() + 8 * kDoubles + 4 * k, *f.i[k] ? 1 : 0);
  wire::put32(out.data() + kDatagramBytes - 4,
              (std::uint32_t{kFooterMagic} << 16) | kProtocolVersion);
  return out;
}

}  // namespace motioncue::flightgear
