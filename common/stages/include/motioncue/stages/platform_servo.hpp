// The platform's servo, as the platform service runs it at its loop rate and the offline runner
// runs it with --base: the motion-command rules (the local stop first, every kind carried out or
// refused with a reason, a command sent again answered again and not carried out again), the
// newest actuator command to the base with the gaps between them, and one MotionBase tick. And
// the one rule for the actuator-command stream: one writer at a time. Plain C++: no DDS, no
// clock; ticks and times are passed in.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "motioncue/platform/motion_base.hpp"

namespace motioncue::stages {

using WriterGuid = std::array<std::uint8_t, 16>;

// One actuator-command stream at a time. The writer whose commands the base follows keeps it
// while it is live (a command within `timeout_ns`); a second writer's are dropped (kForeign).
// From the followed writer each command's seq is after the one before: a repeat or one gone
// back is dropped (kOutOfSequence); a gap is what a best-effort stream lost (counted). Once the
// live writer falls silent the base faults on its own, and the next writer to send is followed.
class CommandArbiter {
 public:
  enum class Verdict { kTaken, kForeign, kOutOfSequence };
  explicit CommandArbiter(std::int64_t timeout_ns) : timeout_ns_(timeout_ns) {}
  Verdict offer(const WriterGuid& writer, std::uint64_t seq, std::int64_t now_ns);
  unsigned long long foreign() const { return foreign_; }
  unsigned long long out_of_sequence() const { return out_of_sequence_; }
  unsigned long long lost() const { return lost_; }

 private:
  std::int64_t timeout_ns_;
  WriterGuid live_{};
  std::int64_t live_ns_ = 0;  // 0: no writer followed yet
  std::uint64_t live_seq_ = 0;
  unsigned long long foreign_ = 0, out_of_sequence_ = 0, lost_ = 0;
};

// The kinds of motion command, as the IDL numbers them (MotionCommandKind).
enum class MotionKind : int { kEngage = 0, kPark = 1, kEmergencyStop = 2, kResetFault = 3 };

struct MotionRequest {
  WriterGuid writer{};  // with the id, names the command: (writer, id) is answered once
  std::uint64_t id = 0;
  int kind = 0;  // a MotionKind, or any other number (a foreign writer, a newer IDL): refused
};

struct MotionAnswer {
  std::uint64_t id = 0;
  bool ok = false;
  std::array<char, 64> reason{};  // why it was refused, bounded; empty when done
  bool repeat = false;            // sent again: the answer given before, nothing carried out
};

class PlatformServo {
 public:
  // The last answers kept: one per writer, for this many writers.
  static constexpr std::size_t kLedger = 16;

  PlatformServo(const platform::Geometry& g, platform::ActuatorDriver& driver);

  // Engaged before the first tick (--engage), without a change of mode to say.
  bool engage_at_start();
  // Each tick begins here; the servo's ticks count from 1.
  void begin_tick() { ++tick_; }
  // 0. The local stop input (a hardwired button), every tick: while pressed the base is stopped
  // (not latched: its release is its reset) and cannot be engaged, whatever DDS says. Returns
  // whether it changed this tick, or stopped a moving base (a state is due).
  bool local_stop(bool pressed);
  bool stop_pressed() const { return pressed_; }
  // 1. A motion command: carried out, or refused with a reason.
  MotionAnswer motion(const MotionRequest& r);
  // 2. The newest actuator command, when one arrived this tick: to the base (restarts its
  // watchdog); the gap since the previous one taken while ENGAGED is kept, in ticks.
  void command(const platform::BaseCommand& c);
  // 3. One base tick of `dt` seconds. Returns its status; mode_changed() says whether its mode
  // moved in this tick (from mode_before(), the mode at the end of the tick before: a motion
  // command's change counts too).
  const platform::BaseStatus& step(double dt);
  bool mode_changed() const { return mode_changed_; }
  platform::Mode mode_before() const { return mode_before_; }

  std::uint64_t tick() const { return tick_; }
  // The longest gap between commands taken while ENGAGED, since clear_gap() and ever.
  std::uint32_t gap_ticks() const { return gap_ticks_; }
  std::uint32_t gap_max_ticks() const { return gap_max_ticks_; }
  void clear_gap() { gap_ticks_ = 0; }
  unsigned long long repeats() const { return repeats_; }
  platform::MotionBase& base() { return base_; }
  const platform::MotionBase& base() const { return base_; }

 private:
  struct Answer {
    WriterGuid writer{};
    std::uint64_t id = ~0ull;
    bool ok = false;
    std::array<char, 64> reason{};
    std::uint64_t used = 0;  // tick
  };
  Answer& slot_of(const WriterGuid& writer);
  bool carry_out(int kind, std::string* why);

  platform::MotionBase base_;
  std::array<Answer, kLedger> answered_{};
  std::uint64_t tick_ = 0, last_fresh_tick_ = 0;  // of the last command taken while ENGAGED
  std::uint32_t gap_ticks_ = 0, gap_max_ticks_ = 0;
  unsigned long long repeats_ = 0;
  bool pressed_ = false, mode_changed_ = false;
  platform::Mode mode_before_, last_mode_;
};

}  // namespace motioncue::stages
