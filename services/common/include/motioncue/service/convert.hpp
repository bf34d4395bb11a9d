// Between the algorithm blocks' plain structs and the IDL messages: the only place that knows
// both, so the services stay thin.
#pragma once

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "AircraftMotion.h"
#include "Control.h"
#include "Platform.h"
#include "motioncue/platform/actuator_transform.hpp"
#include "motioncue/platform/motion_base.hpp"
#include "motioncue/washout/params.hpp"
#include "motioncue/washout/washout_filter.hpp"

namespace motioncue::service {

// A text into a fixed IDL char array (plain types): NUL-terminated, cut to fit, the rest zero
// (so equal texts give equal samples).
template <std::size_t N>
void set_text(std::array<char, N>& dst, std::string_view text) {
  static_assert(N > 0);
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(dst.data(), text.data(), n);
  std::fill(dst.begin() + static_cast<std::ptrdiff_t>(n), dst.end(), '\0');
}
// The text in a fixed IDL char array, up to its first NUL (or all of it if it has none).
template <std::size_t N>
std::string text_of(const std::array<char, N>& src) {
  return std::string(
      src.data(), static_cast<std::size_t>(std::find(src.begin(), src.end(), '\0') - src.begin()));
}

// The answer to command `id` into a state's Ack (Header.idl): the reason cut to fit, empty when
// accepted. Reasons quote any outside text they hold (text::quoted, text::escaped). What a sender
// reads back: answer_of().
void answer(msg::Ack& ack, unsigned long long id, bool accepted, std::string_view reason);
struct AckAnswer {
  bool accepted;
  std::string reason;
};
// The Ack's answer to command `id`, if it answers that one.
std::optional<AckAnswer> answer_of(const msg::Ack& ack, unsigned long long id);

// Header of a sample derived from `from` (same sample time and origin), stamped now.
void derive_header(msg::Header& h, const msg::Header& from, unsigned long long seq);

washout::WashoutInput washout_input(const msg::AircraftMotion& m);
// `fault`: the filter was reset for a non-finite state lately (not to be followed).
void fill_pose(msg::PlatformPose& p, const washout::WashoutOutput& o, unsigned long long rejected,
               unsigned long long resets, bool fault);
// The pose as the actuator block takes it: a faulted pose is non-finite, so that it is held off.
platform::Pose pose_of(const msg::PlatformPose& p);
void fill_command(msg::ActuatorCommand& c, const platform::ActuatorOutput& o,
                  unsigned long long hard_clips);
platform::BaseCommand base_command_of(const msg::ActuatorCommand& c);
// `pose`: the achieved pose (MotionBase::achieved_pose).
void fill_state(msg::PlatformState& s, const platform::BaseStatus& b, const platform::Pose& pose);

// Every schema parameter by name, SI.
void fill_params(std::vector<msg::Param>& out, const washout::WashoutParams& p);
// A complete, known set back into WashoutParams; false with the reason otherwise (nothing is
// written to `out` then).
// A name from a sample (a set's, a sender's) fit to be shown in statuses, logs and the console:
// 1 to 64 printable ASCII characters. Otherwise false, and `why` quotes it in part.
bool plain_name(const std::string& what, const std::string& name, std::string* why);

bool params_from(const std::vector<msg::Param>& in, msg::CostOrder cost_order,
                 washout::WashoutParams& out, std::string* why);

// The cost order on the wire and back. nullopt for a number the IDL does not name (a foreign
// writer, a newer IDL).
msg::CostOrder wire_cost_order(washout::CostOrder order);
std::optional<washout::CostOrder> cost_order_of(msg::CostOrder order);

}  // namespace motioncue::service
