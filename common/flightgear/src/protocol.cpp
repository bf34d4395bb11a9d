#include "motioncue/flightgear/protocol.hpp"

#include <cmath>
#include <cstring>

namespace motioncue::flightgear {

namespace {

std::uint64_t be64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return v;
}
std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 7; i >= 0; --i, v >>= 8) p[i] = static_cast<std::uint8_t>(v & 0xff);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 3; i >= 0; --i, v >>= 8) p[i] = static_cast<std::uint8_t>(v & 0xff);
}
double as_double(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}
std::uint64_t bits_of(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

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
    const std::uint32_t footer = be32(data + size - 4);
    if ((footer >> 16) == kFooterMagic && (footer & 0xffff) != kProtocolVersion)
      return Refusal::kVersion;
  }
  if (size != kDatagramBytes) return Refusal::kLength;
  const std::uint32_t footer = be32(data + size - 4);
  if ((footer >> 16) != kFooterMagic) return Refusal::kMagic;
  Packet p;
  const Fields f = fields_of(p);
  for (std::size_t k = 0; k < kDoubles; ++k) {
    *f.d[k] = as_double(be64(data + 8 * k));
    if (!std::isfinite(*f.d[k])) return Refusal::kNonFinite;
  }
  for (std::size_t k = 0; k < kInts; ++k) *f.i[k] = be32(data + 8 * kDoubles + 4 * k) != 0;
  out = p;
  return Refusal::kNone;
}

std::array<std::uint8_t, kDatagramBytes> encode(const Packet& p) {
  std::array<std::uint8_t, kDatagramBytes> out{};
  Packet copy = p;
  const Fields f = fields_of(copy);
  for (std::size_t k = 0; k < kDoubles; ++k) put64(out.data() + 8 * k, bits_of(*f.d[k]));
  for (std::size_t k = 0; k < kInts; ++k) put32(out.data() + 8 * kDoubles + 4 * k, *f.i[k] ? 1 : 0);
  put32(out.data() + kDatagramBytes - 4, (std::uint32_t{kFooterMagic} << 16) | kProtocolVersion);
  return out;
}

}  // namespace motioncue::flightgear
