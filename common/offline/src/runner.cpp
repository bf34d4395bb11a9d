#include "motioncue/offline/runner.hpp"

#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/csv_columns.hpp"
#include "motioncue/stages/actuator_stage.hpp"
#include "motioncue/stages/platform_servo.hpp"
#include "motioncue/stages/washout_stage.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

namespace motioncue::offline {

namespace {

// What one row of the offline runner's output is made of: the sample and each stage's output
// (the actuators' and the base's when they run).
struct OutputRow {
  const AircraftSample* sample;
  const washout::WashoutOutput* washout;
  const platform::ActuatorOutput* actuators;
  const platform::BaseStatus* base;
};

CsvColumns<OutputRow> columns_of(bool with_actuators, bool with_base) {
  using R = OutputRow;
  std::vector<std::string> adaptive;
  for (const char* pair : {"x", "y", "z"})
    for (int i = 1; i <= 4; ++i) adaptive.push_back(std::string("P_") + pair + std::to_string(i));
  CsvColumns<R> c;
  c.add("t", [](const R& r, std::size_t) { return r.sample->t; })
      .add_each({"fx", "fy", "fz"}, [](const R& r, std::size_t i) { return r.sample->f[i]; })
      .add_each({"p", "q", "r"}, [](const R& r, std::size_t i) { return r.sample->w[i]; })
      .add_each({"sx", "sy", "sz"}, [](const R& r, std::size_t i) { return r.washout->S[i]; })
      .add_each({"roll", "pitch", "yaw"},
                [](const R& r, std::size_t i) { return r.washout->beta[i]; })
      .add_each({"fpx", "fpy", "fpz"}, [](const R& r, std::size_t i) { return r.washout->f_p[i]; })
      .add_each({"wx", "wy", "wz"}, [](const R& r, std::size_t i) { return r.washout->w_S[i]; })
      .add_each(adaptive, [](const R& r, std::size_t i) { return r.washout->P[i / 4][i % 4]; });
  if (with_actuators) {
    c.add_each("l", 6, [](const R& r, std::size_t i) { return r.actuators->command.length[i]; })
        .add(
            "limited",
            [](const R& r, std::size_t) {
              return static_cast<double>(r.actuators->command.limited());
            },
            CsvKind::kWhole);
  }
  if (with_base) {
    c.add_each("m", 6, [](const R& r, std::size_t i) { return r.base->feedback.length[i]; })
        .add(
            "mode", [](const R& r, std::size_t) { return static_cast<double>(r.base->mode); },
            CsvKind::kWhole);
  }
  return c;
}

}  // namespace

std::vector<std::string> output_columns(bool with_actuators, bool with_base) {
  return columns_of(with_actuators, with_base).names();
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
  const CsvColumns<OutputRow> columns = columns_of(geometry != nullptr, opt.base);
  columns.header(csv);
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
    sum.cues.add(s.f, s.w, o.f_p, o.w_S, track.dt);
    sum.washout_force_limited += (o.limited & washout::kLimitedForce) != 0;
    sum.washout_rate_limited += (o.limited & washout::kLimitedRate) != 0;
    sum.washout_tilt_limited += (o.limited & washout::kLimitedTilt) != 0;
    OutputRow row{&s, &o, nullptr, nullptr};
    if (actuators) {
      row.actuators = actuators->step(s.t, 0, {o.S, o.beta}, washout.fault());
      if (row.actuators == nullptr)
        throw std::logic_error("the actuator stage refused a pose the washout made");
      if (row.actuators->command.limited() != 0) ++sum.limited_steps;
      if (base) {
        const platform::ActuatorCommand& cmd = row.actuators->command;
        row.base = &base->follow({cmd.length, s.t, cmd.fault, 0});
      }
    }
    columns.write(csv, row);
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
