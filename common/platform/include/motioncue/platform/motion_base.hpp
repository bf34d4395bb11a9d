// Motion-base I/O: the mode logic and safety of a six-actuator base, over any actuator driver.
//
// Modes: PARKED (at rest on the park lengths), ENGAGING (profile to neutral), ENGAGED (follows
// commands, faded in over profile.engage_fade, through the base's own reference: speed,
// acceleration and jerk limited, and kept where the brake stops inside the stroke, see
// reference.hpp), SETTLING (brake to rest, profile to neutral, then to park), FAULT (the same
// settling, then parked until reset). A transition that finds the base moving first brakes
// every actuator to rest (command acceleration limit, brake jerk), then runs rest-to-rest
// profiles: no step in any actuator, ever.
//
// ENGAGED holds neutral until a fresh command is there (one younger than command_timeout; the
// age runs on through ENGAGING, so a command from a stream that stopped is never followed), then
// follows. It faults the base, which then settles on its own, when: no fresh command came within
// first_command_timeout of entering ENGAGED; following, no fresh command came for
// command_timeout (counted from its arrival); a command is
// non-finite, outside the stroke, flagged faulty by its sender, has lengths that form no pose
// (forward kinematics finds none) or jumps from the one before faster than kJumpFactor times the
// command speed limit (a stream the actuator block, which limits its speed, cannot have sent);
// the driver reports a fault or non-finite feedback. A step with an invalid dt (not finite, below
// kMinStep, above command_timeout) moves nothing, writes nothing and faults the base. The setpoint
// written is always finite and inside the stroke: the last clamp that guarantees it is counted (it
// never acts unless something above is wrong). Time comes in as dt; nothing here blocks.
//
// A base that runs its own sequence (DriverMotion) is told what happens and waited for: ENGAGING
// holds the reference at the measured lengths while the base rises on its own, and profiles to
// neutral once it follows; settling lets it park itself once the reference is back at neutral
// (at once on an emergency stop, or when it stops following: a fault it found), and PARKED comes
// when it says it is parked. An engage is refused while the driver reports a fault (a silent
// base, a latched fault) or the base still moves on its own; a reset resets the driver too.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motioncue/math/stream_order.hpp"
#include "motioncue/platform/actuator_limiter.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/profile.hpp"
#include "motioncue/platform/reference.hpp"

namespace motioncue::platform {

enum class Mode : std::uint8_t {
  kParked = 0,
  kEngaging = 1,
  kEngaged = 2,
  kSettling = 3,
  kFault = 4
};
const char* mode_name(Mode m);

// Where the base rests when parked: every actuator park_margin above its minimum length.
Lengths park_lengths(const Geometry& g);

// What the base does with the setpoints written. A simulated base follows them always; a base
// that runs its own sequence (a MOOG 6DOF2000E rises to neutral on its own when engaged and
// settles on its own when parked) follows them only while it is engaged.
enum class DriverMotion : std::uint8_t {
  kFollows,    // follows each setpoint written
  kOwnMotion,  // moving on its own (engaging, parking): the setpoints are not followed
  kParked,     // at rest on its own, parked: the setpoints are not followed
};

struct DriverFeedback {
  Lengths length{};    // m: measured
  Lengths velocity{};  // m/s: measured
  bool healthy = true;
  DriverMotion motion = DriverMotion::kFollows;
  std::string fault;  // when not healthy: what the driver found ("base fault: ESTOP", ...)
};

// What a motion-base driver implements: the simulated base, a MOOG 6DOF2000E, a hobby controller.
// write() is called once per servo tick with the setpoint and the tick's dt; it never blocks.
// A driver whose base runs its own sequence is told what the motion base does: engage() when it
// engages, park() when it settles to park (also at once on an emergency stop), reset() when a
// fault is reset, parked() when a settle has ended at rest. A driver that follows every setpoint
// ignores what it does not need.
class ActuatorDriver {
 public:
  virtual ~ActuatorDriver() = default;
  virtual void write(const Lengths& setpoint, double dt) = 0;
  virtual const DriverFeedback& read() const = 0;
  virtual void engage() {}
  virtual void park() {}
  virtual void reset() {}
  // The base came to rest parked (a settle ended, in PARKED or FAULT): a controller that takes a
  // stop string is sent it now.
  virtual void parked() {}
  // Whether the base parks itself (the motion base then leaves the descent to it).
  virtual bool parks_itself() const { return false; }
};

// Each actuator a second-order position servo with velocity and acceleration saturation.
class SimulatedDriver final : public ActuatorDriver {
 public:
  SimulatedDriver(const Geometry& g, const Lengths& initial);
  void write(const Lengths& setpoint, double dt) override;
  const DriverFeedback& read() const override { return fb_; }

 private:
  const Geometry& g_;
  DriverFeedback fb_;
};

// An actuator command as the base takes it.
struct BaseCommand {
  Lengths length{};         // m: the actuator block's limited lengths
  double sample_time = 0;   // s: of the aircraft sample it derives from (a command not after the
                            // previous one is stale: it does not feed the watchdog)
  bool fault = false;       // its sender flags it invalid (a non-finite input held off)
  std::uint64_t epoch = 0;  // the aircraft stream's run it derives from (a new one restarts)
};

struct BaseStatus {
  Mode mode = Mode::kParked;
  Lengths setpoint{};  // m: what was written to the driver
  DriverFeedback feedback;
  std::string fault;
  std::uint64_t faults = 0;
  bool emergency = false;               // an emergency stop latched: reset before the next engage
  std::uint64_t clamps = 0;             // ticks in which the last clamp to the stroke acted
  std::uint64_t brake_overrides = 0;    // actuator ticks in which the brake envelope overrode
                                        // tracking (the base held itself off an end)
  std::uint64_t invalid_steps = 0;      // steps refused for their dt
  std::uint64_t stale_commands = 0;     // commands not after the previous one
  std::uint64_t stream_restarts = 0;    // command streams followed anew (new epoch, time reset)
  std::uint64_t unformed_commands = 0;  // commands whose lengths form no pose
  std::uint64_t jump_commands = 0;      // commands faster than kJumpFactor x the speed limit
};

class MotionBase {
 public:
  MotionBase(const Geometry& g, ActuatorDriver& driver);

  // Requests; each returns false with `why` when refused in the present mode.
  bool engage(std::string* why = nullptr);
  bool park(std::string* why = nullptr);  // settle to neutral, then park
  // Settle now, from any moving mode. Latched (the default): shown in status().emergency and no
  // engage is obeyed until a reset, once the base is at rest (a local stop input, whose own
  // release is its reset, does not latch).
  void emergency_stop(bool latch = true);
  bool reset_fault(std::string* why = nullptr);  // a fault, or a latched emergency stop

  // A new actuator command. A fresh one (after the previous) restarts the watchdog.
  void command(const BaseCommand& c);

  // Shortest servo step accepted, s (the viability check runs the brake tick by tick).
  static constexpr double kMinStep = 2.5e-4;
  // A command implying more than this times the command speed limit (plus kJumpSlack) from the
  // previous one, over their sample times, is refused: the actuator block never sends one.
  static constexpr double kJumpFactor = 2.0;
  static constexpr double kJumpSlack = 0.05;  // m/s

  // One servo tick of dt seconds (constant for the guarantees of reference.hpp).
  const BaseStatus& step(double dt);
  const BaseStatus& status() const { return st_; }
  // The achieved pose: forward kinematics of the measured lengths, solved when asked (at most
  // once per tick; the servo loop needs it only for the state it publishes).
  const Pose& achieved_pose();

 private:
  void start_profile(const std::vector<Lengths>& targets);
  void run_profile(double dt);
  void fault(const std::string& why);
  void settle(Mode mode, bool direct = false);
  void watch_commands();
  void follow_driver();  // the base moves on its own: the reference holds where it is
  void follow(double dt);
  bool in_stroke(const Lengths& l) const;
  bool forms_pose(const Lengths& l);

  const Geometry& g_;
  ActuatorDriver& driver_;
  ForwardKinematics fk_;
  ForwardKinematics cmd_fk_;  // the commands' own poses: do their lengths form one?
  BaseStatus st_;
  Pose pose_;
  bool pose_current_ = false;
  ReferenceLimits lim_;
  std::array<RefState, kNumActuators> ref_{};  // the reference written to the driver
  std::vector<Lengths> targets_;               // profile segments still to run
  Lengths park_{};                             // park_lengths(g_): the last segment of a settle
  bool braking_ = false;                       // bringing the reference to rest first
  bool planned_ = false;                       // the profile for targets_.front() is planned
  Profile profile_;
  double profile_t_ = 0;
  // The command followed, with its speed and acceleration estimated from the sample times.
  BaseCommand cmd_;
  Lengths cmd_v_{}, cmd_a_{};
  bool have_cmd_ = false;
  const char* cmd_wrong_ = nullptr;  // why the followed command is not to be followed, if so
  StreamOrder order_;     // which command follows, which is stale, when the stream starts again
  double cmd_age_ = 0;    // s: since the last fresh command arrived
  double engaged_t_ = 0;  // s: since ENGAGED was entered (for the first command)
  bool live_ = false;     // engaged and following (a fresh command came since)
  double live_t_ = 0;     // s: since following began (the fade-in)
  double now_ = 0;        // s: servo time
  // The least delay seen from a command's sample time to its arrival (servo time minus sample
  // time), relaxing upward: a command taken a tick late is extrapolated from its own time.
  double latency_ = 0;
};

}  // namespace motioncue::platform
