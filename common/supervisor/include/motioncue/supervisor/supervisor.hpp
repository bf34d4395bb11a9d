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

class Supervisor {
 public:
  // loop_dt: the washout's step, for the stability check of every set it is given.
  Supervisor(NamedSet initial, double loop_dt, std::optional<Schedule> schedule = std::nullopt);

  // value in the schema's file unit (degrees where the schema says deg/s, ...).
  Result set_one(const std::string& name, double value);
  Result set_all(const NamedSet& set);
  // Returns true when the flags selected another set and the target switched.
  bool on_phase(const PhaseFlags& flags);

  const NamedSet& target() const { return target_; }
  std::uint64_t revision() const { return revision_; }
  const std::string& phase() const { return phase_; }

 private:
  Result check(const washout::WashoutParams& p) const;

  NamedSet target_;
  double loop_dt_;
  std::optional<Schedule> schedule_;
  std::string scheduled_set_, phase_;
  std::uint64_t revision_ = 1;
};

}  // namespace motioncue::supervisor
