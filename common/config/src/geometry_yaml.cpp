#include "motioncue/config/geometry_yaml.hpp"

#include "motioncue/config/yaml_util.hpp"
#include "motioncue/math/frames.hpp"

namespace motioncue::config {

namespace {

Vec3 vec3(const YamlDoc& doc, const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence() || n.size() != 3) doc.fail(n, field, "must be a list [x, y, z] in metres");
  Vec3 v;
  for (std::size_t k = 0; k < 3; ++k) {
    YAML::Node holder;
    holder["v"] = n[k];
    v[static_cast<Eigen::Index>(k)] = doc.number(holder, "v", field);
  }
  return v;
}

void joints(const YamlDoc& doc, const YAML::Node& root, const std::string& key,
            std::array<Vec3, platform::kNumActuators>& out) {
  const YAML::Node n = root[key];
  if (!n) doc.fail(root, key, "missing key");
  if (!n.IsSequence() || n.size() != platform::kNumActuators)
    doc.fail(n, key, "must be a list of six [x, y, z] joints");
  for (std::size_t i = 0; i < platform::kNumActuators; ++i)
    out[i] = vec3(doc, n[i], key + "[" + std::to_string(i + 1) + "]");
}

}  // namespace

platform::Geometry parse_geometry(const std::string& text, const std::string& source) {
  const YamlDoc doc = YamlDoc::parse(text, source);
  const YAML::Node& root = doc.root();
  doc.reject_unknown(root,
                     {"name", "base_joints_m", "platform_joints_m", "actuator", "pilot_head_m",
                      "servo", "profile", "command_timeout_s", "first_command_timeout_s", "driver"},
                     "");
  platform::Geometry g;
  g.name = doc.name(root, "name", "name");
  joints(doc, root, "base_joints_m", g.base);
  joints(doc, root, "platform_joints_m", g.platform);

  const YAML::Node act = doc.map(root, "actuator", "actuator");
  doc.reject_unknown(act,
                     {"min_length_m", "max_length_m", "max_velocity_mps", "max_acceleration_mps2",
                      "soft_zone_fraction", "end_margin_m"},
                     "actuator.");
  g.min_length = doc.number(act, "min_length_m", "actuator.min_length_m");
  g.max_length = doc.number(act, "max_length_m", "actuator.max_length_m");
  g.max_velocity = doc.number(act, "max_velocity_mps", "actuator.max_velocity_mps");
  g.max_acceleration = doc.number(act, "max_acceleration_mps2", "actuator.max_acceleration_mps2");
  g.soft_zone = doc.number(act, "soft_zone_fraction", "actuator.soft_zone_fraction");
  g.end_margin = doc.number(act, "end_margin_m", "actuator.end_margin_m");
  if (!root["pilot_head_m"]) doc.fail(root, "pilot_head_m", "missing key");
  g.pilot_head = vec3(doc, root["pilot_head_m"], "pilot_head_m");

  const YAML::Node servo = doc.map(root, "servo", "servo");
  doc.reject_unknown(
      servo, {"bandwidth_hz", "damping", "max_velocity_mps", "max_acceleration_mps2"}, "servo.");
  g.servo.bandwidth = 2 * kPi * doc.number(servo, "bandwidth_hz", "servo.bandwidth_hz");
  g.servo.damping = doc.number(servo, "damping", "servo.damping");
  g.servo.max_velocity = doc.number(servo, "max_velocity_mps", "servo.max_velocity_mps");
  g.servo.max_acceleration =
      doc.number(servo, "max_acceleration_mps2", "servo.max_acceleration_mps2");

  const YAML::Node prof = doc.map(root, "profile", "profile");
  doc.reject_unknown(prof,
                     {"max_velocity_mps", "max_acceleration_mps2", "max_jerk_mps3",
                      "brake_jerk_mps3", "park_margin_m", "engage_fade_s"},
                     "profile.");
  g.profile.max_velocity = doc.number(prof, "max_velocity_mps", "profile.max_velocity_mps");
  g.profile.max_acceleration =
      doc.number(prof, "max_acceleration_mps2", "profile.max_acceleration_mps2");
  g.profile.max_jerk = doc.number(prof, "max_jerk_mps3", "profile.max_jerk_mps3");
  g.profile.brake_jerk = doc.number(prof, "brake_jerk_mps3", "profile.brake_jerk_mps3");
  g.profile.park_margin = doc.number(prof, "park_margin_m", "profile.park_margin_m");
  g.profile.engage_fade = doc.number(prof, "engage_fade_s", "profile.engage_fade_s");
  g.command_timeout = doc.number(root, "command_timeout_s", "command_timeout_s");
  g.first_command_timeout = doc.number(root, "first_command_timeout_s", "first_command_timeout_s");

  const auto issues = platform::validate(g);
  if (!issues.empty()) {
    // Point at the field's own line where it has one, else at its section.
    const std::string& f = issues.front().field;
    const auto dot = f.find('.');
    YAML::Node at = root[f.substr(0, dot)];
    if (dot != std::string::npos && at && at[f.substr(dot + 1)]) at = at[f.substr(dot + 1)];
    doc.fail(at ? at : root, f, issues.front().message);
  }
  return g;
}

platform::Geometry load_geometry(const std::string& path) {
  return parse_geometry(read_text_file(path), path);
}

}  // namespace motioncue::config
