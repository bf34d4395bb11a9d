#include "motioncue/offline/flight_player.hpp"

#include <stdexcept>

namespace motioncue::offline {

FlightPlayer::FlightPlayer(std::string name, FlightTrack flight, double rate, double fade_s,
                           bool repeat)
    : name_(std::move(name)),
      flight_(std::move(flight)),
      rate_(rate),
      repeat_(repeat),
      freeze_(fade_s) {
  if (flight_.track.samples.empty() || flight_.info.size() != flight_.track.samples.size())
    throw std::invalid_argument("a flight needs samples, each with its info");
}

bool FlightPlayer::flying() {
  if (k_ < samples()) return true;
  if (!repeat_) return false;
  k_ = 0;
  t_offset_ += static_cast<double>(samples()) / rate_;
  return true;
}

void FlightPlayer::freeze() {
  held_by_instructor_ = true;
  freeze_.freeze();
}

void FlightPlayer::resume() {
  held_by_instructor_ = false;
  if (!next_) freeze_.resume();  // otherwise once the new scenario starts
}

bool FlightPlayer::switch_to(std::string name, FlightTrack next) {
  if (next_) return false;
  if (next.track.samples.empty() || next.info.size() != next.track.samples.size())
    throw std::invalid_argument("a flight needs samples, each with its info");
  next_.emplace(std::move(name), std::move(next));
  freeze_.freeze();  // fade to rest first
  return true;
}

bool FlightPlayer::start_next_at_rest() {
  if (!next_ || freeze_.weight() != 1) return false;
  name_ = std::move(next_->first);
  flight_ = std::move(next_->second);
  next_.reset();
  k_ = 0;
  t_offset_ = t_last_ + 1.0 / rate_ - flight_.track.samples[0].t;  // time runs on
  held_ticks_ = 0;
  if (!held_by_instructor_) freeze_.resume();
  return true;
}

FlightPlayer::Sample FlightPlayer::step() {
  const AircraftSample cues = freeze_.step(flight_.track.samples[k_], 1.0 / rate_);
  t_last_ = cues.t + t_offset_ + static_cast<double>(held_ticks_) / rate_;
  const Sample out{cues, &flight_.info[k_], t_last_,
                   static_cast<double>(samples() - 1 - k_) / rate_};
  if (freeze_.track_runs())
    ++k_;
  else
    ++held_ticks_;
  return out;
}

}  // namespace motioncue::offline
