// The MOOG 6DOF2000E driver: an ActuatorDriver that speaks the base's Ethernet protocol
// (moog6dof2000e.hpp) through a datagram link, in DOF mode. Plain C++: the link is an interface
// (UDP in the platform service, the emulator itself in the tests), time comes in as dt.
//
// The base runs its own sequence, and the driver maps MotionBase's requests onto it (as MCIS
// does, src/MCIS_MB_interface.cpp):
//   comms      DOF_MODE, neutral values, until the base answers (IDLE, in DOF mode);
//   parked     NEW_POSITION, neutral values: the base stays parked, its watchdog fed;
//   engage()   START until the base reports ENGAGED (it rises to neutral on its own, about 11 s);
//              then NEW_POSITION with the setpoints' pose: the feedback says kFollows;
//   park()     PARK until the base reports IDLE: kOwnMotion, then kParked;
//   a fault    the base found (FAULT1-3, or a latched fault bit): PARK, as MCIS does;
//   reset()    RESET until the latched faults are clear, then parked again.
// A base found engaged that the driver did not engage (the platform restarted under it) is
// parked.
//
// Each frame is sent at the base's rate (60 Hz) on the servo's time, from the mean of the
// setpoints since the previous frame (a boxcar: no aliasing of the 1 kHz reference onto 60 Hz),
// converted to the base's DOF values by forward kinematics of this geometry, and kept inside the
// base's envelope less a margin (counted when it acts: a valid chain never reaches it).
//
// Health: the feedback is unhealthy, with the reason, when the base is silent (no valid
// response within silent_s of the last, or of the first frame sent), reports a latched fault or
// a FAULT state, did not engage within engage_timeout_s, did not park within park_timeout_s, or
// left ENGAGED on its own. A response of the wrong size, with non-finite feedback, an unknown
// state, feedback far outside the envelope, or a state that jumps (no transition the base
// makes) is refused and counted: it does not refresh the silence bound, so feedback that cannot
// be trusted settles the base. In DOF mode the lengths come from inverse kinematics of the
// feedback pose.
#pragma once

#include <cstddef>
#include <cstdint>

#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/moog6dof2000e.hpp"
#include "motioncue/platform/motion_base.hpp"

namespace motioncue::platform {

// A datagram link to one peer; neither call ever blocks.
class DatagramLink {
 public:
  virtual ~DatagramLink() = default;
  // False when the datagram could not be handed to the network (counted by the driver).
  virtual bool send(const std::uint8_t* data, std::size_t size) = 0;
  // The next datagram from the peer into buf: its full size (more than cap when it was longer),
  // or -1 when none is waiting. Datagrams from anyone else are dropped and counted by the link.
  virtual long receive(std::uint8_t* buf, std::size_t cap) = 0;
};

struct MoogDriverOptions {
  double rate_hz = moog::kRateHz;  // frames per second
  double silent_s = 0.25;          // no valid response for this long: the base is silent
  double engage_timeout_s = 30;    // START to ENGAGED (MCIS allows 20 s for its 11 s)
  double park_timeout_s = 30;      // PARK to IDLE
  float envelope_margin = 0.005f;  // m or rad: kept clear of each end of the envelope
  moog::Envelope envelope;
};

class MoogDriver final : public ActuatorDriver {
 public:
  // The phase of the driver's side of the sequence.
  enum class Phase : std::uint8_t { kComms, kParked, kEngaging, kEngaged, kParking, kResetting };

  MoogDriver(const Geometry& g, DatagramLink& link, const MoogDriverOptions& o = {});

  void write(const Lengths& setpoint, double dt) override;
  const DriverFeedback& read() const override { return fb_; }
  void engage() override;
  void park() override;
  void reset() override;
  bool parks_itself() const override { return true; }

  // The base's DOF values for a pose of this geometry, and back (roll, pitch, heave, surge, yaw,
  // lateral; heave positive down, as the aircraft axes, about the envelope's neutral).
  std::array<float, 6> dof_of(const Pose& p) const;
  Pose pose_of(const std::array<float, 6>& dof) const;

  Phase phase() const { return phase_; }
  moog::State base_state() const { return state_; }
  std::uint32_t base_faults() const { return faults_; }
  bool heard() const { return heard_; }
  struct Counts {
    unsigned long long frames = 0, send_failures = 0, responses = 0;
    unsigned long long wrong_size = 0, undecodable = 0, implausible = 0, state_jumps = 0;
    unsigned long long envelope_clamps = 0, unsolved = 0;  // frames clamped; poses not solved
  };
  const Counts& counts() const { return counts_; }

 private:
  void receive_all();
  void take(const moog::Response& r);
  bool plausible(const moog::Response& r);
  void advance_phase();
  void check_health();
  void send_frame();
  moog::CommandPacket next_packet();
  void unhealthy(const std::string& why);

  const Geometry& g_;
  DatagramLink& link_;
  MoogDriverOptions opt_;
  ForwardKinematics fk_;
  DriverFeedback fb_;
  Phase phase_ = Phase::kComms;
  moog::State state_ = moog::State::kPowerUp;
  moog::CommandMode mode_ = moog::CommandMode::kInvalid;
  std::uint32_t faults_ = 0;
  bool heard_ = false, engage_wanted_ = false, frame_sent_ = false;
  double now_ = 0, next_send_ = 0, last_valid_ = 0, first_sent_ = 0, phase_since_ = 0;
  double last_fb_t_ = 0;
  Lengths sum_{};  // setpoints since the last frame
  int summed_ = 0;
  std::array<float, 6> last_dof_{};      // the last frame's values
  std::array<float, 6> feedback_dof_{};  // the last response's
  std::string sticky_;                   // a timeout, or the base leaving its state: until reset
  std::uint64_t health_key_ = 0;         // what fb_.fault says, as a key (made anew on a change)
  Counts counts_;
};

const char* phase_name(MoogDriver::Phase p);

}  // namespace motioncue::platform
