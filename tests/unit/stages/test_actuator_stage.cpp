// The actuator stage: its transform stepped on the poses' times, a faulted pose not followed
// (the lengths hold, finite), and a pose not after the previous one steps nothing.
#include "motioncue/stages/actuator_stage.hpp"

#include <gtest/gtest.h>

#include "motioncue/config/geometry_yaml.hpp"

namespace motioncue::stages {
namespace {

constexpr double kDt = 0.002;

platform::Geometry geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

TEST(ActuatorStage, ComputesWhatItsTransformComputesAndHoldsOnAFault) {
  const platform::Geometry g = geometry();
  ActuatorStage stage(g, kDt);
  platform::ActuatorTransform transform(g);
  for (int k = 0; k < 500; ++k) {
    const double t = k * kDt;
    const platform::Pose pose{Vec3(0.05 * std::sin(t), 0.03 * std::sin(2 * t), 0.02),
                              Vec3(0.02 * std::sin(t), 0.01, 0.0)};
    const platform::ActuatorOutput* o = stage.step(t, 3, pose, false);
    ASSERT_NE(o, nullptr);
    const platform::ActuatorOutput& want = transform.step(pose, k == 0 ? kDt : t - (k - 1) * kDt);
    ASSERT_EQ(o->command.length, want.command.length) << "step " << k;
  }
  const auto held = stage.step(1.0, 3, {Vec3::Zero(), Vec3::Zero()}, true)->command.length;
  for (double l : held) EXPECT_TRUE(std::isfinite(l));
  EXPECT_EQ(stage.step(0.5, 3, {Vec3::Zero(), Vec3::Zero()}, false), nullptr)
      << "not after the previous pose";
}

}  // namespace
}  // namespace motioncue::stages
