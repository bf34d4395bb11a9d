#include "motioncue/offline/runner.hpp"

#include "motioncue/offline/csv.hpp"
#include "motioncue/stages/actuator_stage.hpp"
#include "motioncue/stages/washout_stage.hpp"

#include <memory>
#include <optional>
#include <stdexcept>

namespace motioncue::offline {

std::vector<std::string> output_columns(bool with_actuators) {
  std::vector<std::string> c{"t",    "fx",    "fy",  "fz",  "p",   "q",   "r",  "sx", "sy", "sz",
                             "roll", "pitch", "yaw", "fpx", "fpy", "fpz", "wx", "wy", "wz"};
  for (const char* pair : {"x", "y", "z"})
    for (int i = 1; i <= 4; ++i) c.push_back(std::string("P_") + pair + std::to_string(i));
  if (with_actuators) {
    for (int i = 1; i <= 6; ++i) c.push_back("l" + std::to_string(i));
    c.push_back("limited");
  }
  return c;
}

RunSummary run_offline(const Track& track, const washout::WashoutParams& params,
                       const std::string& out_path, const platform::Geometry* geometry) {
  // The deployed chain's stages, in its order, each stepped on its input's sample time.
  stages::WashoutStage washout(params, geometry ? geometry->pilot_head : Vec3::Zero(), track.dt);
  std::optional<stages::ActuatorStage> actuators;
  if (geometry) actuators.emplace(*geometry, track.dt);
  CsvWriter csv(out_path);
  csv.header(output_columns(geometry != nullptr));
  RunSummary sum;
  for (const AircraftSample& s : track.samples) {
    const auto step = washout.step(s.t, 0, {s.f, s.w});
    if (step == stages::WashoutStage::Step::kNotAfter) {  // as the service: no pose
      ++sum.skipped;
      continue;
    }
    if (step == stages::WashoutStage::Step::kRefused) ++sum.rejected;
    const washout::WashoutOutput& o = washout.output();
    ++sum.steps;
    sum.max_abs_S = sum.max_abs_S.cwiseMax(o.S.cwiseAbs());
    sum.max_abs_beta = sum.max_abs_beta.cwiseMax(o.beta.cwiseAbs());
    csv.value(s.t);
    for (int i = 0; i < 3; ++i) csv.value(s.f[i]);
    for (int i = 0; i < 3; ++i) csv.value(s.w[i]);
    for (const Vec3* v : {&o.S, &o.beta, &o.f_p, &o.w_S})
      for (int i = 0; i < 3; ++i) csv.value((*v)[i]);
    for (const auto& P : o.P)
      for (double p : P) csv.value(p);
    if (actuators) {
      const platform::ActuatorOutput* a = actuators->step(s.t, 0, {o.S, o.beta}, washout.fault());
      if (a == nullptr)
        throw std::logic_error("the actuator stage refused a pose the washout made");
      for (double l : a->command.length) csv.value(l);
      csv.value(static_cast<unsigned>(a->command.limited()));
      if (a->command.limited() != 0) ++sum.limited_steps;
    }
    csv.end_row();
  }
  csv.close();
  if (actuators) sum.hard_clips = actuators->hard_clips();
  return sum;
}

}  // namespace motioncue::offline
