#include "motioncue/supervisor/supervisor.hpp"

#include <cmath>

#include "motioncue/files/quote.hpp"
#include "motioncue/washout/param_schema.hpp"

namespace motioncue::supervisor {

bool ScheduleRule::matches(const PhaseFlags& f) const {
  if (on_ground && *on_ground != f.on_ground) return false;
  if (touchdown && *touchdown != f.touchdown) return false;
  if (turbulence_at_least && !(f.turbulence >= *turbulence_at_least)) return false;
  return true;
}

std::pair<std::string, std::string> Schedule::select(const PhaseFlags& f) const {
  for (const auto& r : rules)
    if (r.matches(f)) return {r.set, r.phase};
  return {default_set, "default"};
}

Supervisor::Supervisor(NamedSet initial, double loop_dt, std::optional<Schedule> schedule)
    : target_(std::move(initial)), loop_dt_(loop_dt), schedule_(std::move(schedule)) {
  if (schedule_) {
    const auto [set, phase] = schedule_->select(PhaseFlags{});
    scheduled_set_ = set;
    phase_ = phase;
    target_ = schedule_->sets.at(set);
  }
}

Result Supervisor::check(const washout::WashoutParams& p) const {
  const auto issues = washout::validate(p, loop_dt_);
  if (issues.empty()) return {true, {}};
  return {false, issues.front().name + ": " + issues.front().message};
}

Result Supervisor::set_one(const std::string& name, double value) {
  const auto* spec = washout::ParamSchema::instance().find(name);
  if (spec == nullptr) return {false, "unknown parameter " + files::quoted(name)};
  if (!std::isfinite(value)) return {false, name + ": is not a finite number"};
  washout::WashoutParams candidate = target_.params;
  spec->ref(candidate) = value * spec->to_si;
  Result r = check(candidate);
  if (!r.accepted) return r;
  target_.params = candidate;
  ++revision_;
  return r;
}

Result Supervisor::set_all(const NamedSet& set) {
  Result r = check(set.params);
  if (!r.accepted) return r;
  target_ = set;
  ++revision_;
  return r;
}

bool Supervisor::on_phase(const PhaseFlags& flags) {
  if (!schedule_) return false;
  const auto [set, phase] = schedule_->select(flags);
  phase_ = phase;
  if (set == scheduled_set_) return false;  // same set: manual changes on it stay
  scheduled_set_ = set;
  target_ = schedule_->sets.at(set);
  ++revision_;
  return true;
}

}  // namespace motioncue::supervisor
