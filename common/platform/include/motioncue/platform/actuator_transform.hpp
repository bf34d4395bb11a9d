// The actuator block of the chain: platform pose -> inverse kinematics -> soft, rate and hard
// limiting -> the pose actually commanded (forward kinematics of the limited lengths).
#pragma once

#include "motioncue/platform/actuator_limiter.hpp"
#include "motioncue/platform/kinematics.hpp"

namespace motioncue::platform {

struct ActuatorOutput {
  ActuatorCommand command;
  Lengths raw{};        // m: lengths before limiting
  Pose commanded_pose;  // pose of the limited lengths
  bool pose_converged = false;
};

class ActuatorTransform {
 public:
  explicit ActuatorTransform(const Geometry& g) : g_(g), limiter_(g), fk_(g) {}
  const ActuatorOutput& step(const Pose& pose, double dt);
  // The same with the pose's rotation L_IS already formed (by the washout filter).
  const ActuatorOutput& step(const Pose& pose, const RotationIS& L, double dt);
  const ActuatorOutput& output() const { return out_; }
  std::uint64_t hard_clips() const { return limiter_.hard_clips(); }
  void reset();

 private:
  const Geometry& g_;
  ActuatorLimiter limiter_;
  ForwardKinematics fk_;
  ActuatorOutput out_;
};

}  // namespace motioncue::platform
