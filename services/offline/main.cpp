// motioncue-offline: the whole motion chain in one process, no DDS, CSV in and out.
// Order per step: read the aircraft sample, step the washout, write the row.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "motioncue/cli/args.hpp"
#include "motioncue/config/config_error.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/scenario_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/offline/csv.hpp"
#include "motioncue/offline/runner.hpp"
#include "motioncue/offline/track.hpp"
#include "motioncue/platform/workspace.hpp"

using namespace motioncue;

namespace {

constexpr double kDefaultScenarioRate = 500.0;  // Hz

cli::Args declared() {
  cli::Args args("motioncue-offline",
                 "Runs the hybrid washout over an aircraft motion track and writes one CSV row per "
                 "step.");
  args.option("--input", "FILE.csv",
              "aircraft motion: t,fx,fy,fz,p,q,r[,on_ground,touchdown,turbulence]")
      .option("--scenario", "NAME", "a built-in idealised input instead of --input")
      .option("--flight-scenario", "FILE.yaml",
              "a flight model's scenario (configs/scenarios/, e.g. the 747-like manoeuvres)")
      .option("--params", "FILE.yaml", "washout parameter set (configs/washout/*.yaml)")
      .option("--rate", "HZ",
              "resample the input to this rate (default: the input's own; 500 for scenarios)")
      .option("--output", "OUT.csv", "where to write the result")
      .option("--geometry", "FILE.yaml",
              "motion-base geometry: adds actuator lengths l1..l6 and limited")
      .flag("--base",
            "the motion base too, as deployed: the platform's servo over the simulated base, "
            "engaged before the track; adds its measured lengths m1..m6 and its mode")
      .option("--base-rate", "HZ", "the base's servo rate (the platform's --rate)", "1000")
      .range("--rate", 1, 100000, "Hz")
      .range("--base-rate", 100, 10000, "Hz")
      .option("--intensity", "K",
              "fly the input at K times its intensity (its departure from level flight at rest)",
              "1")
      .range("--intensity", 0, 100, "")
      .flag("--workspace", "print the single-axis reach of --geometry and exit")
      .flag("--list-scenarios", "list the built-in scenarios and their formulas");
  return args;
}

// --workspace: the single-axis reach of the geometry.
int print_workspace(const std::optional<platform::Geometry>& geometry) {
  if (!geometry) throw cli::UsageError("--workspace needs --geometry FILE.yaml");
  const auto r = platform::workspace_reach(*geometry);
  const char* names[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  std::printf("single-axis reach of %s (from neutral):\n", geometry->name.c_str());
  for (int a = 0; a < 6; ++a) {
    const double k = a < 3 ? 1.0 : 1.0 / kDegToRad;
    std::printf("  %-6s +%.3f / -%.3f %s\n", names[a], r[static_cast<std::size_t>(a)].plus * k,
                r[static_cast<std::size_t>(a)].minus * k, a < 3 ? "m" : "deg");
  }
  return 0;
}

// The track: from a CSV, a built-in scenario or a flight model's scenario; `source` names it.
offline::Track load_track(const cli::Args& args, std::string* source_out) {
  if (static_cast<int>(args.has("--input")) + args.has("--scenario") +
          args.has("--flight-scenario") !=
      1)
    throw cli::UsageError(
        "give exactly one of --input FILE.csv, --scenario NAME or --flight-scenario FILE.yaml");

  offline::Track track;
  std::string& source = *source_out;
  if (args.has("--flight-scenario")) {  // the flight model's scenarios, flown offline
    source = args.get("--flight-scenario");
    const double rate = args.has("--rate") ? args.get_double("--rate") : kDefaultScenarioRate;
    track = config::load_flight_scenario(source, rate).flight.track;
  } else if (args.has("--scenario")) {
    source = args.get("--scenario");
    const double rate = args.has("--rate") ? args.get_double("--rate") : kDefaultScenarioRate;
    try {
      track = offline::make_scenario(source, rate);
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string(e.what()) + " (see --list-scenarios)");
    }
  } else {
    source = args.get("--input");
    track = offline::read_track_csv(source);
    if (args.has("--rate")) {
      const double rate = args.get_double("--rate");
      track = offline::resample(track, rate);
    }
  }
  return track;
}

// What the run did, said.
void print_summary(const std::string& source, const config::ParamSetFile& set,
                   const offline::Track& track, const offline::RunSummary& sum, double secs,
                   bool geometry, bool base, const std::string& out) {
  std::printf("motioncue-offline: %s with %s at %.6g Hz\n", source.c_str(),
              set.configuration.c_str(), 1.0 / track.dt);
  std::printf("  steps %llu (rejected %llu), %.3f s wall, %.0f steps/s\n",
              static_cast<unsigned long long>(sum.steps),
              static_cast<unsigned long long>(sum.rejected), secs,
              static_cast<double>(sum.steps) / secs);
  std::printf("  max |S|    x %.4f  y %.4f  z %.4f m\n", sum.max_abs_S[0], sum.max_abs_S[1],
              sum.max_abs_S[2]);
  std::printf("  max |beta| roll %.3f  pitch %.3f  yaw %.3f deg\n", sum.max_abs_beta[0] / kDegToRad,
              sum.max_abs_beta[1] / kDegToRad, sum.max_abs_beta[2] / kDegToRad);
  // The cues at the pilot's head against the aircraft's, axis by axis (x, y, z, p, q, r).
  std::printf("  aircraft rms");
  for (int i = 0; i < 6; ++i) std::printf(" %.6g", sum.cues.aircraft_rms(i));
  std::printf("\n  cue strength");
  for (int i = 0; i < 6; ++i) std::printf(" %.4f", sum.cues.strength(i));
  std::printf("\n  cue shape");
  for (int i = 0; i < 6; ++i) std::printf(" %.4f", sum.cues.correlation(i));
  std::printf("\n  false cues: wrong sign %.3f s, tilt felt %.3f s\n", sum.cues.wrong_sign_s(),
              sum.cues.tilt_felt_s());
  std::printf("  washout limits: force in %llu steps, rate in %llu, tilt rate in %llu\n",
              static_cast<unsigned long long>(sum.washout_force_limited),
              static_cast<unsigned long long>(sum.washout_rate_limited),
              static_cast<unsigned long long>(sum.washout_tilt_limited));
  if (geometry)
    std::printf("  actuators: limiting acted in %llu steps, hard clips %llu\n",
                static_cast<unsigned long long>(sum.limited_steps),
                static_cast<unsigned long long>(sum.hard_clips));
  if (base)
    std::printf(
        "  base: engaged in %llu ticks, %llu ticks followed, brake overrides %llu, setpoint "
        "clips %llu, faults %llu, final mode %s\n",
        static_cast<unsigned long long>(sum.preroll_ticks),
        static_cast<unsigned long long>(sum.base_ticks),
        static_cast<unsigned long long>(sum.base_brake_overrides),
        static_cast<unsigned long long>(sum.base_clamps),
        static_cast<unsigned long long>(sum.base_faults), sum.base_final_mode.c_str());
  std::printf("  output %s\n", out.c_str());
}

int run(int argc, char** argv) {
  cli::Args args = declared();
  if (!args.parse(argc, argv)) return 0;
  std::optional<platform::Geometry> geometry;
  if (args.has("--geometry")) geometry = config::load_geometry(args.get("--geometry"));
  if (args.has("--workspace")) return print_workspace(geometry);
  if (args.has("--list-scenarios")) {
    for (const auto& s : offline::builtin_scenarios())
      std::cout << s.name << "  (" << s.duration_s << " s)  " << s.formula << "\n";
    return 0;
  }
  std::string source;
  const offline::Track track =
      offline::with_intensity(load_track(args, &source), args.get_double("--intensity"));
  const auto set = config::load_param_set(args.get("--params"), track.dt);
  const std::string out = args.get("--output");

  const auto t0 = std::chrono::steady_clock::now();
  offline::RunOptions options;
  options.geometry = geometry ? &*geometry : nullptr;
  options.base = args.has("--base");
  options.base_rate = args.get_double("--base-rate");
  if (options.base && !geometry) throw cli::UsageError("--base needs --geometry FILE.yaml");
  const double ticks = options.base_rate * track.dt;
  if (options.base && (ticks < 1 || std::abs(ticks - std::round(ticks)) > 1e-9))
    args.fail("--base-rate", "must be a whole multiple of the track's rate");
  const offline::RunSummary sum = offline::run_offline(track, set.params, out, options);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  print_summary(source, set, track, sum, secs, geometry.has_value(), options.base, out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::tool_main("motioncue-offline", argc, argv, run);
}
