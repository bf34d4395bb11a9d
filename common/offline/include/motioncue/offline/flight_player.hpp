// The flight model's player, as motioncue-flight runs it once a period: a scenario's track
// flown sample by sample (again from its start with repeat, time running on), frozen and resumed
// by the instructor with the cues faded to rest and back (FlightFreeze), and a new scenario
// switched to once the cues are at rest, flown from its start. Plain C++: no DDS, no clock.
#pragma once

#include <optional>
#include <string>

#include "motioncue/offline/flight_scenarios.hpp"
#include "motioncue/offline/freeze.hpp"

namespace motioncue::offline {

class FlightPlayer {
 public:
  struct Sample {
    AircraftSample cues;     // what to publish: the track's, blended toward rest when frozen
    const InfoSample* info;  // the track sample's attitude, airspeed, altitude
    double t;                // s: its time, running on across repeats, switches and freezes
    double left_s;           // s: of the scenario after this sample
  };

  FlightPlayer(std::string name, FlightTrack flight, double rate, double fade_s, bool repeat);

  // False once the track has been flown to its end (without repeat): nothing more to fly.
  bool flying();
  // The instructor's freeze and resume (a resume while a switch waits takes effect once the new
  // scenario starts).
  void freeze();
  void resume();
  // A new scenario: the cues fade to rest first. False (and nothing changes) while a switch is
  // under way.
  bool switch_to(std::string name, FlightTrack next);
  bool switching() const { return next_.has_value(); }
  // At rest with a switch waiting: the new scenario starts. True when it did.
  bool start_next_at_rest();
  // One period's sample, and the track advanced (not while frozen: it holds its sample).
  Sample step();

  const std::string& name() const { return name_; }
  std::size_t samples() const { return flight_.track.samples.size(); }
  bool frozen() const { return freeze_.frozen(); }

 private:
  std::string name_;
  FlightTrack flight_;
  double rate_;
  bool repeat_;
  FlightFreeze freeze_;
  std::size_t k_ = 0;
  double t_offset_ = 0, t_last_ = 0;
  unsigned long long held_ticks_ = 0;  // periods the track held its sample (frozen)
  bool held_by_instructor_ = false;    // FREEZE, until RESUME (a switch holds it too)
  std::optional<std::pair<std::string, FlightTrack>> next_;
};

}  // namespace motioncue::offline
