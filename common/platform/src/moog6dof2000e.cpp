#include "motioncue/platform/moog6dof2000e.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "motioncue/math/big_endian.hpp"

namespace motioncue::platform::moog {

namespace {

bool known(std::uint8_t code) {
  switch (code) {
    case 0x0:
    case 0x1:
    case 0x2:
    case 0x3:
    case 0x7:
    case 0x8:
    case 0x9:
    case 0xA:
    case 0xB:
    case 0xC:
      return true;
    default:
      return false;
  }
}

}  // namespace

const char* state_name(State s) {
  switch (s) {
    case State::kPowerUp:
      return "POWER_UP";
    case State::kIdle:
      return "IDLE";
    case State::kStandby:
      return "STANDBY";
    case State::kEngaged:
      return "ENGAGED";
    case State::kParking:
      return "PARKING";
    case State::kFault1:
      return "FAULT1";
    case State::kFault2:
      return "FAULT2";
    case State::kFault3:
      return "FAULT3";
    case State::kDisabled:
      return "DISABLED";
    case State::kInhibited:
      return "INHIBITED";
  }
  return "UNKNOWN";
}

std::string fault_names(std::uint32_t faults) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kFaultEstop, "ESTOP"},
      {kFaultSnubber, "SNUBBER"},
      {kFaultActRunaway, "ACT_RUNAWAY"},
      {kFaultBattery, "BATTERY"},
      {kFaultLowIdleRate, "LOW_IDLE_RATE"},
      {kFaultMotorThermal, "MOTOR_THERMAL"},
      {kFaultCmdRange, "CMD_RANGE"},
      {kFaultInvalidFrame, "INVALID_FRAME"},
      {kFaultWatchdog, "WATCHDOG"},
      {kFaultLimitSwitch, "LIMIT_SWITCH"},
      {kFaultDriveBus, "DRIVE_BUS"},
      {kFaultAmplifier, "AMPLIFIER"},
      {kFaultComm, "COMM"},
      {kFaultHoming, "HOMING"},
      {kFaultEnvelope, "ENVELOPE"},
      {kFaultTorqueMonitor, "TORQUE_MONITOR"}};
  std::string out;
  for (const auto& [bit, name] : kNames)
    if ((faults & bit) != 0) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

std::array<std::uint8_t, kCommandBytes> encode(const CommandPacket& c) {
  std::array<std::uint8_t, kCommandBytes> out{};
  wire::put32(out.data(), static_cast<std::uint32_t>(c.word));
  for (std::size_t i = 0; i < 6; ++i)
    wire::put32(out.data() + 4 + 4 * i, wire::bits_as<std::uint32_t>(c.value[i]));
  // The last word is spare: zero.
  return out;
}

std::optional<CommandPacket> decode_command(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size != kCommandBytes) return std::nullopt;
  const std::uint32_t word = wire::get32(data);
  switch (word) {
    case 220:
    case 210:
    case 200:
    case 190:
    case 180:
    case 175:
    case 172:
    case 170:
    case 160:
    case 150:
    case 140:
    case 130:
      break;
    default:
      return std::nullopt;
  }
  CommandPacket c;
  c.word = static_cast<Command>(word);
  for (std::size_t i = 0; i < 6; ++i) {
    c.value[i] = wire::bits_as<float>(wire::get32(data + 4 + 4 * i));
    if (!std::isfinite(c.value[i])) return std::nullopt;
  }
  return c;
}

std::optional<Response> decode(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size != kResponseBytes) return std::nullopt;
  Response r;
  r.faults = wire::get32(data);
  r.discrete_io = wire::get32(data + 4);
  const std::uint32_t state = wire::get32(data + 8);
  const auto code = static_cast<std::uint8_t>(state & 0x0f);
  if (!known(code)) return std::nullopt;
  r.state = static_cast<State>(code);
  r.mode = static_cast<CommandMode>((state >> 5) & 0x3);
  r.length_feedback = (state & 0x80) != 0;
  for (std::size_t i = 0; i < 6; ++i) {
    r.feedback[i] = wire::bits_as<float>(wire::get32(data + 12 + 4 * i));
    if (!std::isfinite(r.feedback[i])) return std::nullopt;
  }
  return r;
}

std::array<std::uint8_t, kResponseBytes> encode(const Response& r) {
  std::array<std::uint8_t, kResponseBytes> out{};
  wire::put32(out.data(), r.faults);
  wire::put32(out.data() + 4, r.discrete_io);
  wire::put32(out.data() + 8, static_cast<std::uint32_t>(r.state) |
                                  (static_cast<std::uint32_t>(r.mode) << 5) |
                                  (r.length_feedback ? 0x80u : 0u));
  for (std::size_t i = 0; i < 6; ++i)
    wire::put32(out.data() + 12 + 4 * i, wire::bits_as<std::uint32_t>(r.feedback[i]));
  return out;
}

bool Envelope::inside(const std::array<float, 6>& v) const {
  for (std::size_t i = 0; i < 6; ++i)
    if (!(v[i] >= lo[i] && v[i] <= hi[i])) return false;
  return true;
}

Emulator::Emulator(const Options& o) : opt_(o), pos_(o.envelope.neutral), target_(pos_) {
  pos_[2] = o.envelope.hi[2];  // parked: settled (heave positive down: 0 at the bottom)
  target_ = pos_;
}

void Emulator::fault(std::uint32_t bits) {
  faults_ |= bits;
  state_ = State::kFault2;
  target_ = pos_;  // holds where it is, then the host parks it
}

void Emulator::inject(std::uint32_t faults) {
  fault(faults);
}

void Emulator::receive(const std::uint8_t* data, std::size_t size, double now_s) {
  const auto c = decode_command(data, size);
  if (!c) {
    ++invalid_;
    faults_ |= kFaultInvalidFrame;
    if (state_ == State::kEngaged) fault(kFaultInvalidFrame);
    return;
  }
  ++frames_;
  command(*c, now_s);
}

void Emulator::command(const CommandPacket& c, double now_s) {
  last_command_s_ = now_s;
  if (state_ == State::kPowerUp) state_ = State::kIdle;  // comms established
  switch (c.word) {
    case Command::kDofMode:
      if (state_ == State::kIdle) mode_ = CommandMode::kDof;
      return;
    case Command::kLengthMode:
      if (state_ == State::kIdle) mode_ = CommandMode::kLength;
      return;
    case Command::kEngage:
    case Command::kStart:
      if (state_ == State::kIdle) state_ = State::kStandby, until_ = now_s + opt_.engage_s;
      return;
    case Command::kPark:
      if (state_ == State::kEngaged || state_ == State::kStandby || state_ == State::kFault2)
        state_ = State::kParking, until_ = now_s + opt_.park_s;
      return;
    case Command::kReset:
      if (state_ == State::kFault1 || state_ == State::kFault2 || state_ == State::kFault3 ||
          state_ == State::kIdle)
        state_ = State::kIdle, faults_ = 0;  // the latched faults cleared
      return;
    case Command::kNewPosition:
      break;
    default:
      return;  // the other words: accepted, without effect here
  }
  if (state_ != State::kEngaged) return;
  if (!opt_.envelope.inside(c.value)) return fault(kFaultEnvelope);
  for (std::size_t i = 0; i < 6; ++i)
    if (have_target_ && std::abs(c.value[i] - target_[i]) > opt_.max_step)
      return fault(kFaultCmdRange);
  target_ = c.value;
  have_target_ = true;
}

Response Emulator::step(double now_s) {
  const double dt = last_step_s_ < 0 ? 0 : now_s - last_step_s_;
  last_step_s_ = now_s;
  if (state_ == State::kStandby && now_s >= until_) {
    state_ = State::kEngaged;
    have_target_ = false;
  }
  if (state_ == State::kParking && now_s >= until_) state_ = State::kIdle;
  if ((state_ == State::kEngaged || state_ == State::kStandby) &&
      now_s - last_command_s_ > opt_.watchdog_s)
    fault(kFaultWatchdog);
  // Where it goes: up to neutral over the engage, down to its park over the park.
  std::array<float, 6> parked = opt_.envelope.neutral;
  parked[2] = opt_.envelope.hi[2];
  std::array<float, 6> goal = have_target_ ? target_ : opt_.envelope.neutral;
  const auto along = [&](double span, bool rising) {
    const double u = std::clamp(1 - (until_ - now_s) / span, 0.0, 1.0);
    const double w = rising ? u : 1 - u;  // 0 parked .. 1 neutral
    for (std::size_t i = 0; i < 6; ++i)
      goal[i] = parked[i] + static_cast<float>(w) * (opt_.envelope.neutral[i] - parked[i]);
  };
  if (state_ == State::kStandby) along(opt_.engage_s, true);
  if (state_ == State::kParking) along(opt_.park_s, false);
  if (state_ == State::kIdle || state_ == State::kPowerUp) goal = parked;
  if (state_ == State::kFault1 || state_ == State::kFault2 || state_ == State::kFault3) goal = pos_;
  const double a = opt_.servo_s > 0 ? 1 - std::exp(-dt / opt_.servo_s) : 1;
  for (std::size_t i = 0; i < 6; ++i)
    pos_[i] += static_cast<float>(a * static_cast<double>(goal[i] - pos_[i]));
  Response r;
  r.faults = faults_;
  r.state = state_;
  r.mode = mode_;
  r.feedback = pos_;
  return r;
}

}  // namespace motioncue::platform::moog
