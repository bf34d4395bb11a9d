// The flight model's freeze, as an instructor uses it: what the flight stub publishes while the
// simulation is frozen, and on the way in and out, so that the motion cues never step.
//
// Frozen, the cues are those of an aircraft at rest and level: specific force [0, 0, -g], body
// rates zero. The washout then brings the platform to its neutral pose and holds it there.
// Freezing holds the track at its present sample and blends from that sample to the rest
// cues; resuming runs the track again from the sample it held and blends from the rest cues
// into it. Each blend is a smoothstep over fade_s (continuous, with a continuous slope); a
// reversal halfway turns the blend back from where it is.
#pragma once

#include "motioncue/offline/track.hpp"

namespace motioncue::offline {

class FlightFreeze {
 public:
  // fade_s > 0, s.
  explicit FlightFreeze(double fade_s = 1.0);

  void freeze() { frozen_ = true; }
  // Frozen and already at rest (no fade in): a source that has sent nothing yet.
  void hold_at_rest() {
    frozen_ = true;
    tau_ = 1;
  }
  void resume() { frozen_ = false; }
  bool frozen() const { return frozen_; }  // as requested
  // Whether the track advances after this step: not while frozen (it holds its sample).
  bool track_runs() const { return !frozen_; }
  // 0 the track's cues, 1 the rest cues.
  double weight() const;

  // The cues to publish for this step, from the track's present sample; advances the blend by
  // dt (s). The flags and the time are the track sample's.
  AircraftSample step(const AircraftSample& track, double dt);

 private:
  double fade_s_;
  bool frozen_ = false;
  double tau_ = 0;  // blend progress, 0 (running) .. 1 (frozen)
};

}  // namespace motioncue::offline
