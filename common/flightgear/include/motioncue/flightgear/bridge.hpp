// The FlightGear bridge's core: FlightGear's frames (6 to 200 a second, with jitter, gaps and
// pauses) into the washout's smooth loop-rate stream of aircraft motion and its flight phase.
// Plain C++: the bridge's node (services/flightgear) hands it each datagram with its arrival
// time and asks it for one output per loop tick. No sockets, no clock.
//
// Time. FlightGear's sim time is the samples' time. The core maps it onto the arrival clock
// (offset = sim time - arrival time; the largest of the last two seconds' is the least delayed)
// and reads the samples at sim time tau, which advances with the clock at 0.75 to 1.25 times
// its rate toward its target, so that jitter never steps it:
//  - interpolate (the default): tau = clock + offset - delay, between the two samples around it;
//    past the newest sample it holds the newest.
//  - extrapolate: tau = clock + offset, past the newest sample along the last two samples' line,
//    for at most the horizon, then held.
// The published time starts at FlightGear's sim time and advances by exactly the loop's dt each
// tick, held or at rest too: the washout steps on a uniform stream, as with the flight stub, and
// neither the arrival clock's jitter nor tau's catching up (at most 25% off the clock's rate,
// while the time map moves) reaches its integration. FlightGear's own time of the values read is
// BridgeOutput::sim_time (AircraftMotion.source_time_s). Sim time going back, or forward by more
// than epoch_jump_s, starts a new epoch (a reset): the stream's time restarts at the new sim
// time, and the cues blend from the last epoch's into the new one's over fade_s (a smoothstep),
// so that a reset never steps them.
//
// States. A gap in packets (or in sim time's advance) up to hold_s is held or extrapolated.
// Longer, the source is stalled: the cues fade to rest (FlightFreeze, as the flight stub's freeze)
// and the base settles to neutral. FlightGear paused, replaying or crashed fades them to rest
// too. When packets come back (or the pause ends) the cues fade in from rest over fade_s: no new
// engage is needed, and nothing steps.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "motioncue/flightgear/protocol.hpp"
#include "motioncue/offline/freeze.hpp"
#include "motioncue/offline/track.hpp"

namespace motioncue::flightgear {

// A packet in SI, on the washout's body axes (FlightGear's: x forward, y right, z down).
struct FgSample {
  double t = 0;                    // FlightGear's sim time, s
  Vec3 f = Vec3(0, 0, -kGravity);  // m/s^2: specific force at the pilot
  Vec3 w = Vec3::Zero();           // rad/s: body rates
  Vec3 attitude = Vec3::Zero();    // rad: roll, pitch, heading
  double airspeed = 0, altitude = 0;
  double turbulence = 0;  // m/s rms of gusts (severe_turbulence_rms x FlightGear's magnitude)
  bool paused = false, replay = false, crashed = false, on_ground = false;
};
FgSample to_si(const Packet& p, double severe_turbulence_rms);

enum class Resampling : std::uint8_t { kInterpolate, kExtrapolate };

struct BridgeOptions {
  Resampling method = Resampling::kInterpolate;
  double delay_s = 0.05;     // interpolate: the samples are read this far behind the clock
  double horizon_s = 0.05;   // extrapolate: at most this far past the newest sample
  double hold_s = 0.5;       // a gap up to this is held; longer, the source is stalled
  double fade_s = 1.0;       // to rest, and back
  double epoch_jump_s = 5;   // sim time forward by more than this starts a new epoch
  double touchdown_s = 0.5;  // the touchdown flag's window
  double severe_turbulence_rms = 6.0;  // m/s: FlightGear's turbulence magnitude 1 (severe)
};

enum class Source : std::uint8_t { kWaiting, kLive, kHeld, kStalled, kPaused, kReplay, kCrashed };
std::string_view source_name(Source s);  // "waiting", "live", "held", ...

struct BridgeOutput {
  offline::AircraftSample cues;  // t: the published time; f, w blended to rest; the flags
  Vec3 attitude = Vec3::Zero();
  double airspeed = 0, altitude = 0;
  double sim_time = 0;  // tau: FlightGear's sim time the values were read at
  std::uint64_t epoch = 0;
  Source source = Source::kWaiting;
  bool resting = true;  // the cues are at rest, or fading to or from it
};

struct BridgeCounts {
  unsigned long long taken = 0;                 // datagrams taken
  std::array<unsigned long long, 5> refused{};  // by Refusal (index 0 unused)
  unsigned long long repeats = 0;  // sim time not after the newest (a paused or loading sim)
  unsigned long long epochs = 0;   // new epochs after the first
  unsigned long long stalls = 0;   // times the source stalled
};

class BridgeCore {
 public:
  // epoch: the first epoch's number (the node draws it, as the flight stub does).
  BridgeCore(const BridgeOptions& options, std::uint64_t epoch);

  // A datagram that arrived at now_s (s, a monotonic clock): decoded and taken, or refused and
  // counted. Nothing of a refused one is used.
  Refusal arrive(const std::uint8_t* data, std::size_t size, double now_s);
  void arrive(const FgSample& s, double now_s);
  // The output of the loop tick at now_s, dt after the previous one.
  const BridgeOutput& step(double now_s, double dt);

  const BridgeCounts& counts() const { return counts_; }
  const BridgeOptions& options() const { return opt_; }
  // The newest sample's flags (what FlightGear says it is doing).
  const FgSample& newest() const { return ring_[(head_ + kRing - 1) % kRing]; }
  bool any() const { return size_ > 0; }

 private:
  static constexpr std::size_t kRing = 64;      // samples kept (a third of a second at 200 Hz)
  static constexpr std::size_t kOffsets = 128;  // offsets kept for the time map
  void new_epoch();
  void note_offset(double offset, double now_s);
  double offset(double now_s) const;
  Source source_at(double now_s) const;
  void advance(double now_s, double dt, bool resting);
  FgSample read_at(double tau) const;
  const FgSample& at(std::size_t k) const { return ring_[(head_ + kRing - size_ + k) % kRing]; }
  void phase_flags(const FgSample& s);

  BridgeOptions opt_;
  std::array<FgSample, kRing> ring_{};
  std::size_t head_ = 0, size_ = 0;
  std::array<std::pair<double, double>, kOffsets> offsets_{};  // (offset, arrival time)
  std::size_t offsets_head_ = 0, offsets_size_ = 0;
  double last_advance_s_ = -1;      // arrival time of the last sample that advanced sim time
  bool anchored_ = false;           // tau follows the clock (else: set at the next step)
  bool restart_published_ = false;  // a new epoch: the published time restarts at tau
  double tau_ = 0, published_ = 0;
  Vec3 blend_from_f_ = Vec3(0, 0, -kGravity), blend_from_w_ = Vec3::Zero();
  double blend_ = 1;  // a new epoch's blend from the last cues: 0 .. 1 (done)
  bool was_on_ground_ = false;
  double touchdown_until_ = -1;  // published time the touchdown window ends
  offline::FlightFreeze freeze_;
  BridgeOutput out_;
  BridgeCounts counts_;
};

}  // namespace motioncue::flightgear
