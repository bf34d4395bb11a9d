// The actuator stage, as the deployed chain runs it on each platform pose, and the offline
// runner too: the step from the poses' times (StepGuard), then inverse kinematics, soft, rate
// and hard limiting and forward kinematics (ActuatorTransform). A pose flagged as faulted is not
// followed: the transform holds and settles. Plain C++: no DDS, no clock.
#pragma once

#include <cstdint>

#include "motioncue/platform/actuator_transform.hpp"
#include "motioncue/stages/step_guard.hpp"

namespace motioncue::stages {

class ActuatorStage {
 public:
  ActuatorStage(const platform::Geometry& geometry, double nominal_dt);
  // nullptr when the pose is not after the previous one (nothing stepped, no command).
  const platform::ActuatorOutput* step(double sample_time, std::uint64_t epoch,
                                       const platform::Pose& pose, bool fault);
  unsigned long long hard_clips() const { return transform_.hard_clips(); }
  const StepGuard& guard() const { return guard_; }

 private:
  platform::ActuatorTransform transform_;
  StepGuard guard_;
};

}  // namespace motioncue::stages
