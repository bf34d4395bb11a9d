// Motion-base I/O: the mode logic and safety of a six-actuator base, over any actuator driver.
//
// Modes: PARKED (at rest on the park lengths), ENGAGING (profile to neutral), ENGAGED (follows
// commands through the base's own speed and acceleration limits), SETTLING (profile to neutral,
// then to park), FAULT (the same settling, then parked until reset). A transition that finds
// the base moving first brakes every actuator to rest (command acceleration limit, brake
// jerk), then runs rest-to-rest profiles: no step in any actuator, ever.
// Commands that stop (older than the geometry's command_timeout) or are non-finite fault the
// base, which then settles on its own. Time comes in as dt; nothing here blocks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motioncue/platform/actuator_limiter.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/profile.hpp"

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

struct DriverFeedback {
  Lengths length{};    // m: measured
  Lengths velocity{};  // m/s: measured
  bool healthy = true;
};

// What a motion-base driver implements: the simulated base here, hardware later. write() is
// called once per servo tick with the setpoint; a hardware driver sends it and ignores dt.
class ActuatorDriver {
 public:
  virtual ~ActuatorDriver() = default;
  virtual void write(const Lengths& setpoint, double dt) = 0;
  virtual DriverFeedback read() const = 0;
};

// Each actuator a second-order position servo with velocity and acceleration saturation.
class SimulatedDriver final : public ActuatorDriver {
 public:
  SimulatedDriver(const Geometry& g, const Lengths& initial);
  void write(const Lengths& setpoint, double dt) override;
  DriverFeedback read() const override { return fb_; }

 private:
  const Geometry& g_;
  DriverFeedback fb_;
};

struct BaseStatus {
  Mode mode = Mode::kParked;
  Lengths setpoint{};  // m: what was written to the driver
  DriverFeedback feedback;
  std::string fault;
  std::uint64_t faults = 0;
};

class MotionBase {
 public:
  MotionBase(const Geometry& g, ActuatorDriver& driver);

  // Requests; each returns false with `why` when refused in the present mode.
  bool engage(std::string* why = nullptr);
  bool park(std::string* why = nullptr);  // settle to neutral, then park
  void emergency_stop();                  // settle now, from any moving mode
  bool reset_fault(std::string* why = nullptr);

  // A new actuator command (the actuator block's limited lengths). Restarts the watchdog.
  void command(const Lengths& lengths);

  // One servo tick.
  const BaseStatus& step(double dt);
  const BaseStatus& status() const { return st_; }
  // The achieved pose: forward kinematics of the measured lengths, solved when asked (at most
  // once per tick; the servo loop needs it only for the state it publishes).
  const Pose& achieved_pose();

 private:
  void start_profile(const std::vector<Lengths>& targets);
  void run_profile(double dt);
  void fault(const std::string& why);
  void settle(Mode mode);

  const Geometry& g_;
  ActuatorDriver& driver_;
  ForwardKinematics fk_;
  BaseStatus st_;
  Pose pose_;
  bool pose_current_ = false;
  std::array<LengthTracker, kNumActuators> ref_{};  // the reference written to the driver
  std::vector<Lengths> targets_;                    // profile segments still to run
  bool braking_ = false;                            // bringing the reference to rest first
  Profile profile_;
  double profile_t_ = 0;
  Lengths cmd_{};
  bool have_cmd_ = false;
  double cmd_age_ = 0;
};

}  // namespace motioncue::platform
