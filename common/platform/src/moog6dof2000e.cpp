#include "motioncue/platform/moog6dof2000e.hpp"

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

}  // namespace motioncue::platform::moog
