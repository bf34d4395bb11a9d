#include "motioncue/supervisor/supervisor.hpp"

#include <cmath>
#include <cstdio>
#include <tuple>

#include "motioncue/text/quote.hpp"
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

void Supervisor::record(const Origin& from, std::string what) {
  if (history_.size() == kHistory) history_.erase(history_.begin());
  history_.push_back({from, std::move(what)});
  ++changes_;
}

Result Supervisor::set_one(const std::string& name, double value, const Origin& from) {
  const auto* spec = washout::ParamSchema::instance().find(name);
  if (spec == nullptr) return {false, "unknown parameter " + text::quoted(name)};
  if (!std::isfinite(value)) return {false, name + ": is not a finite number"};
  washout::WashoutParams candidate = target_.params;
  const double before = spec->get(candidate);
  spec->ref(candidate) = value;
  Result r = check(candidate);
  if (!r.accepted) {
    if (r.reason.compare(0, name.size() + 1, name + ":") != 0)
      r.reason = "with " + name + " = " + spec->file_text(value) + ", " + r.reason;
    return r;
  }
  target_.params = candidate;
  ++revision_;
  modified_ = true;
  record(from, name + " " + spec->file_text(before) + " -> " + spec->file_text(value) + " (" +
                   spec->unit + ")");
  return r;
}

Result Supervisor::set_all(const NamedSet& set, const Origin& from) {
  Result r = check(set.params);
  if (!r.accepted) return r;
  target_ = set;
  ++revision_;
  modified_ = false;
  record(from, "set " + set.name + " (whole)");
  return r;
}

Result Supervisor::select_pilot(const std::string& pilot, const NamedSet& set,
                                std::optional<Schedule> schedule, const Origin& from) {
  NamedSet target = set;
  std::string phase, key;
  if (schedule) {
    std::tie(key, phase) = schedule->select(flags_);
    target = schedule->sets.at(key);
  }
  Result r = check(target.params);
  if (!r.accepted) return r;
  schedule_ = std::move(schedule);
  scheduled_set_ = key;
  phase_ = phase;
  target_ = target;
  pilot_ = pilot;
  ++revision_;
  modified_ = false;
  record(from, "pilot " + pilot + ": set " + target.name + (schedule_ ? " by its schedule" : ""));
  return r;
}

bool Supervisor::on_phase(const PhaseFlags& flags, std::int64_t wall_ns) {
  flags_ = flags;
  if (!schedule_) return false;
  const auto [set, phase] = schedule_->select(flags);
  phase_ = phase;
  if (set == scheduled_set_) return false;  // same set: manual changes on it stay
  scheduled_set_ = set;
  target_ = schedule_->sets.at(set);
  ++revision_;
  modified_ = false;
  record({"schedule", "flight phase " + phase, wall_ns}, "set " + set + " (whole)");
  return true;
}

}  // namespace motioncue::supervisor
