// The MOOG 6DOF2000E motion base's Ethernet protocol, as public descriptions give it (ericloewe/
// MCIS, src/include/MOOG6DOF2000E.h, BSD-3: read, not copied; not checked on a real base): the
// command datagram (32 bytes) and the base's response (40 bytes), big-endian. Plain C++: no
// sockets, no clock. The driver that speaks it (issue 25) is built on this.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace motioncue::platform::moog {

inline constexpr std::size_t kCommandBytes = 32, kResponseBytes = 40;
inline constexpr int kDefaultPort = 991;
inline constexpr double kRateHz = 60;  // the base wants its commands without a break at this rate

// Motion command words.
enum class Command : std::uint32_t {
  kDisable = 220,
  kPark = 210,
  kLowLimitEnable = 200,
  kLowLimitDisable = 190,
  kEngage = 180,
  kStart = 175,
  kLengthMode = 172,
  kDofMode = 170,
  kReset = 160,
  kInhibit = 150,
  kMdaMode = 140,
  kNewPosition = 130,
};

// The encoded machine state: the low 4 bits of the response's state word.
enum class State : std::uint8_t {
  kPowerUp = 0x0,
  kIdle = 0x1,
  kStandby = 0x2,
  kEngaged = 0x3,
  kParking = 0x7,
  kFault1 = 0x8,
  kFault2 = 0x9,
  kFault3 = 0xA,
  kDisabled = 0xB,
  kInhibited = 0xC,
};
const char* state_name(State s);  // "ENGAGED", ...; "UNKNOWN" for another code

// Latched fault bits (asserted on 1).
inline constexpr std::uint32_t kFaultEstop = 0x8000, kFaultSnubber = 0x4000,
                               kFaultActRunaway = 0x2000, kFaultBattery = 0x1000,
                               kFaultLowIdleRate = 0x0800, kFaultMotorThermal = 0x0400,
                               kFaultCmdRange = 0x0200, kFaultInvalidFrame = 0x0100,
                               kFaultWatchdog = 0x0080, kFaultLimitSwitch = 0x0040,
                               kFaultDriveBus = 0x0020, kFaultAmplifier = 0x0010,
                               kFaultComm = 0x0008, kFaultHoming = 0x0004, kFaultEnvelope = 0x0002,
                               kFaultTorqueMonitor = 0x0001;
// The set bits by name, joined with ", " ("ESTOP, ENVELOPE"); empty for none.
std::string fault_names(std::uint32_t faults);

// Command mode bits of the state word (bits 5-6), and its feedback type (bit 7).
enum class CommandMode : std::uint8_t { kLength = 0, kDof = 1, kMda = 2, kInvalid = 3 };

// A command: the word and six values: in DOF mode roll, pitch, heave, surge, yaw, lateral (rad,
// m, the base's own axes and neutral); in length mode the six actuator lengths (m).
struct CommandPacket {
  Command word = Command::kNewPosition;
  std::array<float, 6> value{};
};
std::array<std::uint8_t, kCommandBytes> encode(const CommandPacket& c);
// A command of exactly kCommandBytes with a known word and finite values (what the base takes);
// else nothing.
std::optional<CommandPacket> decode_command(const std::uint8_t* data, std::size_t size);

struct Response {
  std::uint32_t faults = 0;       // latched fault bits
  std::uint32_t discrete_io = 0;  // the base's discrete I/O bits
  State state = State::kPowerUp;
  CommandMode mode = CommandMode::kLength;
  bool length_feedback = false;     // the feedback type bit
  std::array<float, 6> feedback{};  // in the command's order and units
};
// A response of exactly kResponseBytes with finite feedback and a known state; else nothing.
std::optional<Response> decode(const std::uint8_t* data, std::size_t size);
// The response as the base sends it (for the emulator and the tests).
std::array<std::uint8_t, kResponseBytes> encode(const Response& r);

// The base's envelope in DOF mode, about its neutral (public description: x and y +-0.381 m,
// heave 0 to -0.4572 m with neutral at -0.2286, roll and yaw +-0.50605 rad, pitch +-0.57585).
// Heave is positive down, as the aircraft axes MCIS works in (it adds -0.2286 to its z-down
// output to reach the base's neutral): 0 is the bottom, where the base settles when parked.
struct Envelope {
  std::array<float, 6> lo{-0.50605f, -0.57585f, -0.4572f, -0.381f, -0.50605f, -0.381f};
  std::array<float, 6> hi{0.50605f, 0.57585f, 0.0f, 0.381f, 0.50605f, 0.381f};
  std::array<float, 6> neutral{0, 0, -0.2286f, 0, 0, 0};
  bool inside(const std::array<float, 6>& v) const;
};

// A stand-in base (motioncue-base-emulator, and the tests): the states and their timing, the
// watchdog, the envelope and range checks, and feedback from a first-order servo, in DOF mode.
// Its timings are the emulator's choices, stated in the README: the protocol comes from public
// descriptions and was not checked on a real base. Plain C++: time passed in.
class Emulator {
 public:
  struct Options {
    double engage_s = 11;     // ENGAGE or START to ENGAGED (MCIS measured about 11 s)
    double park_s = 5;        // PARK to IDLE
    double watchdog_s = 0.1;  // engaged, no command for this long: FAULT2, WATCHDOG
    double servo_s = 0.05;    // the servo's time constant
    double max_step = 0.05;   // a command this far from the one before (m or rad): CMD_RANGE
    Envelope envelope;
  };
  explicit Emulator(const Options& o);

  // A datagram from the host at now_s: a malformed one latches INVALID_FRAME (and faults an
  // engaged base).
  void receive(const std::uint8_t* data, std::size_t size, double now_s);
  // Advances the timers and the servo to now_s, and gives the response to send.
  Response step(double now_s);
  // A fault latched as if the base had found it (--fault NAME): FAULT2.
  void inject(std::uint32_t faults);

  State state() const { return state_; }
  std::uint32_t faults() const { return faults_; }
  unsigned long long frames() const { return frames_; }
  unsigned long long invalid_frames() const { return invalid_; }
  const std::array<float, 6>& position() const { return pos_; }

 private:
  void fault(std::uint32_t bits);
  void command(const CommandPacket& c, double now_s);
  Options opt_;
  State state_ = State::kPowerUp;
  CommandMode mode_ = CommandMode::kDof;
  std::uint32_t faults_ = 0;
  std::array<float, 6> pos_, target_;
  double until_ = 0, last_command_s_ = -1, last_step_s_ = -1;
  bool have_target_ = false;
  unsigned long long frames_ = 0, invalid_ = 0;
};

}  // namespace motioncue::platform::moog
