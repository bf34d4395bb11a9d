// What a flight source publishes, the flight stub's way, for every source (the flight stub, the
// FlightGear bridge): aircraft motion each period; the flight phase on a change of a flag, an
// answer, a change in the peers it cannot see, and twice a second (a heartbeat, so that a
// console sees when the flight stops); and the answers to the instructor's flight commands.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "AircraftMotionPubSubTypes.h"
#include "motioncue/dds/participant.hpp"
#include "motioncue/offline/track.hpp"
#include "motioncue/service/match_watch.hpp"

namespace motioncue::service {

class FlightOutputs {
 public:
  // name: the service's, for its log lines.
  FlightOutputs(bus::Participant& part, const char* name);

  // What the instructor sees of the aircraft beside its cues.
  struct Info {
    Vec3 attitude = Vec3::Zero();  // rad
    double airspeed = 0, altitude = 0;
    double source_time = 0;  // s: the source's own time of these values
  };
  // sample_time: the stream's (running on across freezes, repeats and switches); the cues' own t
  // is not used.
  void motion(double sample_time, const offline::AircraftSample& cues, const Info& info,
              std::uint64_t epoch, std::int64_t now);
  // The phase after this period's motion (its header); written only when due (see above).
  struct Phase {
    bool frozen = false;
    std::string scenario;
    double left_s = -1;  // s of the flight still to fly (-1: not known)
  };
  void phase(const offline::AircraftSample& cues, const Phase& p, std::int64_t now, bool due);
  // The answer to flight command `id` (in the next phase written: call phase() with due), and a
  // log line when refused.
  void answer(unsigned long long id, bool ok, const std::string& why);

  unsigned long long published() const { return m_.header().seq(); }
  bus::Writer<msg::AircraftMotion, msg::AircraftMotionPubSubType>& motion_writer() {
    return motion_out_;
  }
  bus::Writer<msg::FlightPhase, msg::FlightPhasePubSubType>& phase_writer() { return phase_out_; }
  std::int64_t longest_write_ns() const { return longest_write_ns_; }

 private:
  const char* name_;
  bus::Writer<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion_out_;
  bus::Writer<msg::FlightPhase, msg::FlightPhasePubSubType> phase_out_;
  std::unique_ptr<MatchWatch> seen_;
  msg::AircraftMotion m_;
  msg::FlightPhase phase_;
  bool first_ = true;
  std::uint32_t was_unseen_ = 0;
  std::int64_t next_phase_ns_ = 0, longest_write_ns_ = 0;
};

}  // namespace motioncue::service
