#include "motioncue/service/convert.hpp"

#include <limits>
#include <map>
#include <utility>

#include "motioncue/runtime/runtime.hpp"
#include "motioncue/text/quote.hpp"
#include "motioncue/washout/param_schema.hpp"

namespace motioncue::service {

void answer(msg::Ack& ack, unsigned long long id, bool accepted, std::string_view reason) {
  ack.id(id);
  ack.accepted(accepted);
  set_text(ack.reason(), accepted ? std::string_view() : reason);
}

std::optional<AckAnswer> answer_of(const msg::Ack& ack, unsigned long long id) {
  if (ack.id() != id) return std::nullopt;
  return AckAnswer{ack.accepted(), text_of(ack.reason())};
}

void derive_header(msg::Header& h, const msg::Header& from, unsigned long long seq) {
  h.seq(seq);
  h.sample_time_s(from.sample_time_s());
  h.origin_stamp_ns(from.origin_stamp_ns());
  h.stamp_ns(runtime::monotonic_ns());
  h.epoch(from.epoch());
}

washout::WashoutInput washout_input(const msg::AircraftMotion& m) {
  washout::WashoutInput in;
  for (int i = 0; i < 3; ++i) {
    in.f_AA[i] = m.specific_force()[static_cast<std::size_t>(i)];
    in.w_AA[i] = m.body_rate()[static_cast<std::size_t>(i)];
  }
  return in;
}

namespace {
void put(std::array<double, 3>& dst, const Vec3& v) {
  for (std::size_t i = 0; i < 3; ++i) dst[i] = v[static_cast<Eigen::Index>(i)];
}
Vec3 get(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}
}  // namespace

void fill_pose(msg::PlatformPose& p, const washout::WashoutOutput& o, unsigned long long rejected,
               unsigned long long resets, bool fault) {
  put(p.position(), o.S);
  put(p.velocity(), o.S_dot);
  put(p.acceleration(), o.S_ddot);
  put(p.attitude(), o.beta);
  put(p.attitude_rate(), o.beta_dot);
  put(p.body_rate(), o.w_S);
  put(p.pilot_force(), o.f_p);
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < 4; ++i) p.adaptive_p()[4 * c + i] = o.P[c][i];
  p.rejected_samples(rejected);
  p.filter_resets(resets);
  p.fault(fault);
}

platform::Pose pose_of(const msg::PlatformPose& p) {
  if (p.fault()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {Vec3::Constant(nan), Vec3::Constant(nan)};
  }
  return {get(p.position()), get(p.attitude())};
}

void fill_command(msg::ActuatorCommand& c, const platform::ActuatorOutput& o,
                  unsigned long long hard_clips) {
  c.length(o.command.length);
  c.velocity(o.command.velocity);
  c.soft_mask(o.command.soft_mask);
  c.rate_mask(o.command.rate_mask);
  c.hard_mask(o.command.hard_mask);
  c.fault(o.command.fault);
  put(c.commanded_position(), o.commanded_pose.S);
  put(c.commanded_attitude(), o.commanded_pose.beta);
  c.hard_clips(hard_clips);
}

platform::BaseCommand base_command_of(const msg::ActuatorCommand& c) {
  return {c.length(), c.header().sample_time_s(), c.fault(), c.header().epoch()};
}

// The wire's modes are the base's, number for number.
static_assert(
    static_cast<int>(msg::PlatformMode::PARKED) == static_cast<int>(platform::Mode::kParked) &&
    static_cast<int>(msg::PlatformMode::ENGAGING) == static_cast<int>(platform::Mode::kEngaging) &&
    static_cast<int>(msg::PlatformMode::ENGAGED) == static_cast<int>(platform::Mode::kEngaged) &&
    static_cast<int>(msg::PlatformMode::SETTLING) == static_cast<int>(platform::Mode::kSettling) &&
    static_cast<int>(msg::PlatformMode::FAULT) == static_cast<int>(platform::Mode::kFault));

void fill_state(msg::PlatformState& s, const platform::BaseStatus& b, const platform::Pose& pose) {
  s.mode(static_cast<msg::PlatformMode>(b.mode));
  s.setpoint(b.setpoint);
  s.measured(b.feedback.length);
  put(s.position(), pose.S);
  put(s.attitude(), pose.beta);
  set_text(s.fault(), b.fault);
  s.faults(b.faults);
  s.emergency_stop(b.emergency);
  s.setpoint_clips(b.clamps);
  s.brake_overrides(b.brake_overrides);
  s.invalid_steps(b.invalid_steps);
  s.stale_commands(b.stale_commands);
  s.stream_restarts(b.stream_restarts);
  s.jump_commands(b.jump_commands);
  s.unformed_commands(b.unformed_commands);
}

void fill_params(std::vector<msg::Param>& out, const washout::WashoutParams& p) {
  const auto& schema = washout::ParamSchema::instance();
  out.resize(schema.size());
  for (std::size_t i = 0; i < schema.size(); ++i) {
    out[i].name(schema.specs()[i].name);
    out[i].value(schema.specs()[i].get(p));
  }
}

bool plain_name(const std::string& what, const std::string& name, std::string* why) {
  if (text::plain_name(name, 64)) return true;
  if (why) *why = what + " " + text::quoted(name) + " is not 1 to 64 printable characters";
  return false;
}

// The one table of the cost orders, the washout's and the wire's.
constexpr std::pair<washout::CostOrder, msg::CostOrder> kCostOrders[] = {
    {washout::CostOrder::kTwo, msg::CostOrder::COST_TWO},
    {washout::CostOrder::kFour, msg::CostOrder::COST_FOUR},
    {washout::CostOrder::kSix, msg::CostOrder::COST_SIX},
    {washout::CostOrder::kPiecewiseLinear, msg::CostOrder::COST_PIECEWISE_LINEAR}};

msg::CostOrder wire_cost_order(washout::CostOrder order) {
  for (const auto& [w, m] : kCostOrders)
    if (w == order) return m;
  return msg::CostOrder::COST_PIECEWISE_LINEAR;  // not reached: every washout order is listed
}

std::optional<washout::CostOrder> cost_order_of(msg::CostOrder order) {
  for (const auto& [w, m] : kCostOrders)
    if (m == order) return w;
  return std::nullopt;
}

bool params_from(const std::vector<msg::Param>& in, msg::CostOrder cost_order,
                 washout::WashoutParams& out, std::string* why) {
  const auto& schema = washout::ParamSchema::instance();
  const auto order = cost_order_of(cost_order);
  if (!order) {
    if (why)
      *why = "cost order " + std::to_string(static_cast<int>(cost_order)) +
             " is not one of the IDL's (2, 4, 6 or PL)";
    return false;
  }
  washout::WashoutParams p;
  p.cost_order = *order;
  std::map<std::string, bool> seen;
  for (const auto& m : in) {
    const auto* spec = schema.find(m.name());
    if (spec == nullptr) {
      if (why) *why = "unknown parameter " + text::quoted(m.name());
      return false;
    }
    if (seen[m.name()]) {
      if (why) *why = "parameter '" + m.name() + "' given twice";
      return false;
    }
    seen[m.name()] = true;
    spec->ref(p) = m.value();
  }
  if (seen.size() != schema.size()) {
    for (const auto& s : schema.specs())
      if (!seen.count(s.name)) {
        if (why) *why = "parameter '" + s.name + "' missing";
        return false;
      }
  }
  out = p;
  return true;
}

}  // namespace motioncue::service
