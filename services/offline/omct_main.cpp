// motioncue-omct: the Objective Motion Cueing Test of the whole motion system, offline (no DDS):
// the ten tests at twelve frequencies, as the pilot gets them from the achieved motion of the
// simulated base, and optionally from the washout alone. Writes DIR/omct.csv (and
// DIR/omct_washout.csv) and Bode-style plots (DIR/omct_direct.png, DIR/omct_cross.png) drawn by
// plot_omct.py with matplotlib. What is measured and how: common/offline/.../omct.hpp.
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "motioncue/cli/args.hpp"
#include "motioncue/config/config_error.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/config/omct_yaml.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/offline/omct.hpp"

using namespace motioncue;

namespace {

void write_csv(const std::string& path, const std::vector<offline::OmctPoint>& points) {
  std::ofstream f(path);
  if (!f) throw config::ConfigError(path + ": cannot write file");
  f << "test,input,output,frequency_rad_s,gain,phase_deg,steady,distortion,limited\n";
  for (const offline::OmctPoint& p : points) {
    const offline::OmctTest& t = offline::omct_tests()[static_cast<std::size_t>(p.test - 1)];
    f << fmt::format(FMT_STRING("{},{},{},{:.6g},{:.8g},{:.6f},{:d},{:.6g},{:d}\n"), t.number,
                     t.input, t.output, p.frequency, p.gain, p.phase_deg, p.steady, p.distortion,
                     p.limited);
  }
  if (!f.flush()) throw config::ConfigError(path + ": write failed");
}

std::vector<offline::OmctPoint> measure(const washout::WashoutParams& params,
                                        const platform::Geometry& g,
                                        const std::array<double, 6>& amplitudes,
                                        const offline::OmctOptions& o,
                                        const std::vector<double>& frequencies) {
  std::vector<offline::OmctPoint> all;
  for (int run = 0; run < 6; ++run)
    for (double w : frequencies) {
      const auto pts =
          offline::omct_run(params, g, run, w, amplitudes[static_cast<std::size_t>(run)], o);
      all.insert(all.end(), pts.begin(), pts.end());
    }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.test != b.test ? a.test < b.test : a.frequency < b.frequency;
  });
  return all;
}

int run(int argc, char** argv) {
  cli::Args args("motioncue-omct",
                 "Objective Motion Cueing Test of the whole motion system: ten tests, twelve "
                 "frequencies, CSV and Bode plots.");
  args.option("--params", "FILE.yaml", "washout parameter set (configs/washout/*.yaml)")
      .option("--geometry", "FILE.yaml", "motion-base geometry",
              std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml")
      .option("--amplitudes", "FILE.yaml", "the six runs' input amplitudes",
              std::string(MOTIONCUE_CONFIG_DIR) + "/evaluation/omct.yaml")
      .option("--output", "DIR", "where omct.csv and the plots go")
      .option("--rate", "HZ", "washout and actuator rate (the base runs at twice it)", "500")
      .flag("--washout-only", "measure the washout's own outputs only")
      .flag("--with-washout", "also the washout's own outputs (omct_washout.csv, dashed)")
      .flag("--no-plot", "write the CSV only")
      .option("--frequency", "RAD_S", "measure at this frequency only (not one of the twelve)")
      .option("--plot-script", "FILE.py", "the plotting script", std::string(MOTIONCUE_PLOT_SCRIPT))
      .option("--python", "PROGRAM", "the Python with matplotlib (Debian's python3-matplotlib)",
              "/usr/bin/python3");
  if (!args.parse(argc, argv)) return 0;
  if (!args.has("--params") || !args.has("--output"))
    throw cli::UsageError("--params FILE.yaml and --output DIR are needed");
  const double rate = args.get_double("--rate");
  if (!(rate >= 100 && rate <= 20000)) throw cli::UsageError("--rate must be in [100, 20000] Hz");
  const std::string out = args.get("--output");
  ::mkdir(out.c_str(), 0755);
  struct stat sb {};
  if (::stat(out.c_str(), &sb) != 0 || !S_ISDIR(sb.st_mode))
    throw cli::UsageError(out + ": not a directory");

  const config::ParamSetFile set = config::load_param_set(args.get("--params"), 1.0 / rate);
  const platform::Geometry g = config::load_geometry(args.get("--geometry"));
  const auto amplitudes = config::load_omct_amplitudes(args.get("--amplitudes"));
  offline::OmctOptions o;
  o.rate_hz = rate;
  o.washout_only = args.has("--washout-only");
  std::vector<double> frequencies;
  for (double w : offline::omct_frequencies()) frequencies.push_back(w);
  if (args.has("--frequency")) {
    const double w = args.get_double("--frequency");
    if (!(w >= 0.01 && w <= 100)) throw cli::UsageError("--frequency must be in [0.01, 100] rad/s");
    frequencies = {w};
  }
  const auto points = measure(set.params, g, amplitudes, o, frequencies);
  write_csv(out + "/omct.csv", points);
  std::size_t unsteady = 0, limited = 0, distorted = 0;
  for (const auto& p : points) {
    unsteady += !p.steady;
    limited += p.limited;
    distorted += p.distortion > o.distortion_limit;
  }
  std::printf(
      "motioncue-omct: %s, %s: %zu points to %s/omct.csv (%zu not steady, %zu limited, "
      "%zu distorted above %.0f%%)\n",
      set.configuration.c_str(), o.washout_only ? "washout only" : "achieved motion", points.size(),
      out.c_str(), unsteady, limited, distorted, 100 * o.distortion_limit);
  if (args.has("--with-washout") && !o.washout_only) {
    o.washout_only = true;
    write_csv(out + "/omct_washout.csv", measure(set.params, g, amplitudes, o, frequencies));
  }
  if (!args.has("--no-plot")) {
    const std::string cmd = "'" + args.get("--python") + "' '" + args.get("--plot-script") + "' '" +
                            out + "' '" + set.configuration + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "motioncue-omct: the plots failed (%s)\n", cmd.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::tool_main("motioncue-omct", argc, argv, run);
}
