// Supervisory control (the paper's "Supervisory Control" section): the owner of the washout's
// target parameter set. A change request, one parameter or a whole set, is validated as a set
// (bounds, relations, stability at the loop step) and applied whole or refused with a reason;
// a refused request changes nothing. A schedule maps flight phase flags to parameter sets and
// switches the target when the flags change. The washout ramps every change through eq. (5).
// Plain C++: sets come in already loaded; no DDS, no files, no clocks.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/washout/params.hpp"

namespace motioncue::supervisor {

struct NamedSet {
  std::string name;
  washout::WashoutParams params;
};

struct PhaseFlags {
  bool on_ground = false;
  bool touchdown = false;
  double turbulence = 0;
};

// A rule matches when every condition it names holds; the first match wins.
struct ScheduleRule {
  std::string phase;  // a name for the status, e.g. "touchdown"
  std::optional<bool> on_ground, touchdown;
  std::optional<double> turbulence_at_least;
  std::string set;  // key into Schedule::sets
  bool matches(const PhaseFlags& f) const;
};

struct Schedule {
  std::map<std::string, NamedSet> sets;
  std::vector<ScheduleRule> rules;
  std::string default_set;  // when no rule matches
  // The set key and phase name for these flags.
  std::pair<std::string, std::string> select(const PhaseFlags& f) const;
};

struct Result {
  bool accepted = false;
  std::string reason;  // why it was refused; empty when accepted
};

// Who asks for a change, and when (the caller's wall clock: the history is for people).
struct Origin {
  std::string who;     // the sender's authenticated identity, or "unauthenticated"
  std::string source;  // what the sender says it is ("motioncue-console alice@sim2")
  std::int64_t wall_ns = 0;
};

// One applied change of the target set.
struct Change {
  Origin origin;
  std::string what;  // "sway_roll.P10 1 -> 0.5", "set AW2G (whole)", "schedule touchdown: AW4GF"
};

class Supervisor {
 public:
  // loop_dt: the washout's step, for the stability check of every set it is given.
  Supervisor(NamedSet initial, double loop_dt, std::optional<Schedule> schedule = std::nullopt);

  // value in SI (radians where the schema's file unit is deg/s, ...), as on the wire; the
  // history and the reasons show it in the file unit. A change that makes another parameter
  // invalid (an unstable adaptive range) says which change did it.
  Result set_one(const std::string& name, double value, const Origin& from = {});
  Result set_all(const NamedSet& set, const Origin& from = {});
  // Another pilot's profile (loaded by the caller): its set, and its schedule or none. The set is
  // validated like set_all; with a schedule, the set the schedule selects for the latest flags
  // becomes the target.
  Result select_pilot(const std::string& pilot, const NamedSet& set,
                      std::optional<Schedule> schedule, const Origin& from = {});
  const std::string& pilot() const { return pilot_; }
  void set_pilot_name(const std::string& pilot) { pilot_ = pilot; }
  // Returns true when the flags selected another set and the target switched (`wall_ns` dates
  // the change in the history).
  bool on_phase(const PhaseFlags& flags, std::int64_t wall_ns = 0);

  const NamedSet& target() const { return target_; }
  std::uint64_t revision() const { return revision_; }
  const std::string& phase() const { return phase_; }  // empty without a schedule
  // Changed one parameter at a time since the set was taken whole.
  bool modified() const { return modified_; }
  // The latest applied changes, oldest first (at most kHistory).
  static constexpr std::size_t kHistory = 32;
  const std::vector<Change>& history() const { return history_; }
  std::uint64_t changes() const { return changes_; }  // recorded since the start

 private:
  Result check(const washout::WashoutParams& p) const;
  void record(const Origin& from, std::string what);

  NamedSet target_;
  double loop_dt_;
  std::optional<Schedule> schedule_;
  std::string scheduled_set_, phase_;
  std::uint64_t revision_ = 1;
  bool modified_ = false;
  std::string pilot_ = "none";
  PhaseFlags flags_;  // the latest flight phase flags
  std::vector<Change> history_;
  std::uint64_t changes_ = 0;
};

}  // namespace motioncue::supervisor
