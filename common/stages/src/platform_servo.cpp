#include "motioncue/stages/platform_servo.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace motioncue::stages {

CommandArbiter::Verdict CommandArbiter::offer(const WriterGuid& writer, std::uint64_t seq,
                                              std::int64_t now_ns) {
  const bool same = live_ns_ != 0 && writer == live_;
  if (live_ns_ != 0 && !same && now_ns - live_ns_ <= timeout_ns_) {
    ++foreign_;
    return Verdict::kForeign;
  }
  if (same && seq <= live_seq_) {  // DDS delivers one writer's samples in order, none twice
    ++out_of_sequence_;
    return Verdict::kOutOfSequence;
  }
  if (same && seq > live_seq_ + 1) lost_ += seq - live_seq_ - 1;
  live_ = writer;
  live_ns_ = now_ns;
  live_seq_ = seq;
  return Verdict::kTaken;
}

PlatformServo::PlatformServo(const platform::Geometry& g, platform::ActuatorDriver& driver)
    : base_(g, driver), mode_before_(base_.status().mode), last_mode_(mode_before_) {}

bool PlatformServo::engage_at_start() {
  const bool ok = base_.engage();
  last_mode_ = base_.status().mode;  // before the first tick: no change to say
  return ok;
}

bool PlatformServo::local_stop(bool pressed) {
  const bool changed = pressed != pressed_;
  pressed_ = pressed;
  const platform::Mode m = base_.status().mode;
  if (pressed && (m == platform::Mode::kEngaging || m == platform::Mode::kEngaged)) {
    base_.emergency_stop(/*latch=*/false);  // its release is its reset
    return true;
  }
  return changed;
}

// The slot of `writer`'s last answer or, for a writer not seen before, the one used longest ago
// (a flood from one writer takes one slot).
PlatformServo::Answer& PlatformServo::slot_of(const WriterGuid& writer) {
  Answer* slot = &answered_[0];
  for (Answer& a : answered_) {
    if (a.writer == writer) return a;
    if (a.used < slot->used) slot = &a;
  }
  return *slot;
}

bool PlatformServo::carry_out(int kind, std::string* why) {
  switch (kind) {
    case static_cast<int>(MotionKind::kEngage):
      if (pressed_) {
        *why = "the local stop input is active";
        return false;
      }
      return base_.engage(why);
    case static_cast<int>(MotionKind::kPark):
      return base_.park(why);
    case static_cast<int>(MotionKind::kEmergencyStop):
      base_.emergency_stop();
      return true;
    case static_cast<int>(MotionKind::kResetFault):
      return base_.reset_fault(why);
    default:  // a kind this base does not know (a foreign writer, a newer IDL)
      *why = "unknown motion command kind " + std::to_string(kind);
      return false;
  }
}

MotionAnswer PlatformServo::motion(const MotionRequest& r) {
  Answer& slot = slot_of(r.writer);
  slot.used = tick_;
  MotionAnswer out;
  out.id = r.id;
  if (slot.writer == r.writer && slot.id == r.id) {  // sent again: answered again
    ++repeats_;
    out.ok = slot.ok;
    out.reason = slot.reason;
    out.repeat = true;
    return out;
  }
  std::string why;
  out.ok = carry_out(r.kind, &why);
  std::snprintf(out.reason.data(), out.reason.size(), "%s", why.c_str());
  slot = {r.writer, r.id, out.ok, out.reason, tick_};
  return out;
}

void PlatformServo::command(const platform::BaseCommand& c) {
  if (base_.status().mode != platform::Mode::kEngaged) last_fresh_tick_ = 0;
  if (last_fresh_tick_ != 0) {
    const auto gap = static_cast<std::uint32_t>(std::min<std::uint64_t>(
        tick_ - last_fresh_tick_, std::numeric_limits<std::uint32_t>::max()));
    gap_ticks_ = std::max(gap_ticks_, gap);
    gap_max_ticks_ = std::max(gap_max_ticks_, gap);
  }
  last_fresh_tick_ = base_.status().mode == platform::Mode::kEngaged ? tick_ : 0;
  base_.command(c);
}

const platform::BaseStatus& PlatformServo::step(double dt) {
  if (base_.status().mode != platform::Mode::kEngaged) last_fresh_tick_ = 0;
  const platform::BaseStatus& bs = base_.step(dt);
  // Against the mode at the end of the tick before: a motion command's change counts too.
  mode_before_ = last_mode_;
  mode_changed_ = bs.mode != last_mode_;
  last_mode_ = bs.mode;
  return bs;
}

}  // namespace motioncue::stages
