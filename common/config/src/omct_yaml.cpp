#include "motioncue/config/omct_yaml.hpp"

#include <set>
#include <sstream>

#include "motioncue/config/yaml_util.hpp"
#include "motioncue/math/frames.hpp"

namespace motioncue::config {

namespace {

// Each key declared once: unit, to SI, bounds (file units).
struct Key {
  const char* key;
  const char* unit;
  double to_si, lo, hi;
};
constexpr Key kKeys[6] = {
    {"roll_rate_dps", "deg/s", kDegToRad, 0.01, 30},
    {"pitch_rate_dps", "deg/s", kDegToRad, 0.01, 30},
    {"yaw_rate_dps", "deg/s", kDegToRad, 0.01, 30},
    {"surge_mps2", "m/s^2", 1, 0.001, 5},
    {"sway_mps2", "m/s^2", 1, 0.001, 5},
    {"heave_mps2", "m/s^2", 1, 0.001, 5},
};

}  // namespace

std::array<double, 6> load_omct_amplitudes(const std::string& path) {
  const YamlDoc doc = YamlDoc::load_file(path);
  std::set<std::string> allowed;
  for (const Key& k : kKeys) allowed.insert(k.key);
  doc.reject_unknown(doc.root(), allowed, "");
  std::array<double, 6> out{};
  for (std::size_t i = 0; i < 6; ++i) {
    const Key& k = kKeys[i];
    const double v = doc.number(doc.root(), k.key, k.key);
    if (!(v >= k.lo && v <= k.hi)) {
      std::ostringstream os;
      os << "must be in [" << k.lo << ", " << k.hi << "] " << k.unit;
      doc.fail(doc.root()[k.key], k.key, os.str());
    }
    out[i] = v * k.to_si;
  }
  return out;
}

}  // namespace motioncue::config
