#include "motioncue/offline/runner.hpp"

#include "motioncue/offline/csv.hpp"
#include "motioncue/stages/actuator_stage.hpp"
#include "motioncue/stages/platform_servo.hpp"
#include "motioncue/stages/washout_stage.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

namespace motioncue::offline {

std::vector<std::string> output_columns(bool with_actuators, bool with_base) {
  std::vector<std::string> c{"t",    "fx",    "fy",  "fz",  "p",   "q",   "r",  "sx", "sy", "sz",
                             "roll", "pitch", "yaw", "fpx", "fpy", "fpz", "wx", "wy", "wz"};
  for (const char* pair : {"x", "y", "z"})
    for (int i = 1; i <= 4; ++i) c.push_back(std::string("P_") + pair + std::to_string(i));
  if (with_actuators) {
    for (int i = 1; i <= 6; ++i) c.push_back("l" + std::to_string(i));
    c.push_back("limited");
  }
  if (with_base) {
    for (int i = 1; i <= 6; ++i) c.push_back("m" + std::to_string(i));
    c.push_back("mode");
  }
  return c;
}

namespace {

// The platform's servo over the simulated driver, ticking at its own rate between the samples.
class OfflineBase {
 public:
  OfflineBase(const platform::Geometry& g, double rate, double sample_dt)
      : driver_(g, platform::park_lengths(g)),
        servo_(g, driver_),
        dt_(1.0 / rate),
        ticks_per_sample_(std::lround(rate * sample_dt)) {
    if (ticks_per_sample_ < 1 ||
        std::abs(static_cast<double>(ticks_per_sample_) * dt_ - sample_dt) > 1e-9 * sample_dt)
      throw std::invalid_argument("the base rate must be a whole multiple of the track's rate");
  }
  // Engaged before the track, as the platform is before a flight: the ticks it took.
  std::uint64_t engage() {
    if (!servo_.engage_at_start()) throw std::logic_error("the simulated base did not engage");
    std::uint64_t n = 0;
    for (; servo_.base().status().mode != platform::Mode::kEngaged && n < kMaxPreroll; ++n) tick();
    if (servo_.base().status().mode != platform::Mode::kEngaged)
      throw std::logic_error("the simulated base did not reach ENGAGED");
    return n;
  }
  // One sample period: the command at its first tick, as the service takes it.
  const platform::BaseStatus& follow(const platform::BaseCommand& c) {
    servo_.begin_tick();
    servo_.local_stop(false);
    servo_.command(c);
    servo_.step(dt_);
    for (long k = 1; k < ticks_per_sample_; ++k) tick();
    ticks_ += static_cast<std::uint64_t>(ticks_per_sample_);
    return servo_.base().status();
  }
  std::uint64_t ticks() const { return ticks_; }
  const platform::BaseStatus& status() const { return servo_.base().status(); }

 private:
  static constexpr std::uint64_t kMaxPreroll = 10'000'000;
  void tick() {
    servo_.begin_tick();
    servo_.local_stop(false);
    servo_.step(dt_);
  }
  platform::SimulatedDriver driver_;
  stages::PlatformServo servo_;
  double dt_;
  long ticks_per_sample_;
  std::uint64_t ticks_ = 0;
};

// One row's washout values: the sample, S, beta, f_p, w_S and the P's.
void write_washout(CsvWriter& csv, const AircraftSample& s, const washout::WashoutOutput& o) {
  csv.value(s.t);
  for (int i = 0; i < 3; ++i) csv.value(s.f[i]);
  for (int i = 0; i < 3; ++i) csv.value(s.w[i]);
  for (const Vec3* v : {&o.S, &o.beta, &o.f_p, &o.w_S})
    for (int i = 0; i < 3; ++i) csv.value((*v)[i]);
  for (const auto& P : o.P)
    for (double p : P) csv.value(p);
}

}  // namespace

RunSummary run_offline(const Track& track, const washout::WashoutParams& params,
                       const std::string& out_path, const platform::Geometry* geometry) {
  RunOptions o;
  o.geometry = geometry;
  return run_offline(track, params, out_path, o);
}

RunSummary run_offline(const Track& track, const washout::WashoutParams& params,
                       const std::string& out_path, const RunOptions& opt) {
  if (opt.base && opt.geometry == nullptr) throw std::invalid_argument("the base needs a geometry");
  // The deployed chain's stages, in its order, each stepped on its input's sample time.
  const platform::Geometry* geometry = opt.geometry;
  stages::WashoutStage washout(params, geometry ? geometry->pilot_head : Vec3::Zero(), track.dt);
  std::optional<stages::ActuatorStage> actuators;
  if (geometry) actuators.emplace(*geometry, track.dt);
  std::optional<OfflineBase> base;
  RunSummary sum;
  if (opt.base) {
    base.emplace(*geometry, opt.base_rate, track.dt);
    sum.preroll_ticks = base->engage();
  }
  CsvWriter csv(out_path);
  csv.header(output_columns(geometry != nullptr, opt.base));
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
    write_washout(csv, s, o);
    if (actuators) {
      const platform::ActuatorOutput* a = actuators->step(s.t, 0, {o.S, o.beta}, washout.fault());
      if (a == nullptr)
        throw std::logic_error("the actuator stage refused a pose the washout made");
      for (double l : a->command.length) csv.value(l);
      csv.value(static_cast<unsigned>(a->command.limited()));
      if (a->command.limited() != 0) ++sum.limited_steps;
      if (base) {
        const platform::BaseStatus& b = base->follow({a->command.length, s.t, a->command.fault, 0});
        for (double m : b.feedback.length) csv.value(m);
        csv.value(static_cast<unsigned>(b.mode));
      }
    }
    csv.end_row();
  }
  csv.close();
  if (actuators) sum.hard_clips = actuators->hard_clips();
  if (base) {
    const platform::BaseStatus& b = base->status();
    sum.base_ticks = base->ticks();
    sum.base_brake_overrides = b.brake_overrides;
    sum.base_clamps = b.clamps;
    sum.base_faults = b.faults;
    sum.base_final_mode = platform::mode_name(b.mode);
  }
  return sum;
}

}  // namespace motioncue::offline
