#include "motioncue/platform/actuator_transform.hpp"

namespace motioncue::platform {

const ActuatorOutput& ActuatorTransform::step(const Pose& pose, double dt) {
  return step(pose, RotationIS(EulerTrig(pose.beta)), dt);
}

const ActuatorOutput& ActuatorTransform::step(const Pose& pose, const RotationIS& L, double dt) {
  out_.raw = inverse_kinematics(g_, pose.S, L);  // non-finite pose -> non-finite lengths -> held
  out_.command = limiter_.step(out_.raw, dt);
  const ForwardResult fr = fk_.solve(out_.command.length);
  out_.commanded_pose = fr.pose;
  out_.pose_converged = fr.converged;
  return out_;
}

void ActuatorTransform::reset() {
  limiter_.reset();
  fk_.reset();
  out_ = ActuatorOutput{};
  out_.command = limiter_.command();
}

}  // namespace motioncue::platform
