// Inverse kinematics (pose to six actuator lengths) and forward kinematics (Newton-Raphson from
// the previous pose). Leg vector l_i = S_I + L_IS A_i - B_i; its norm is the actuator length.
#pragma once

#include "motioncue/platform/geometry.hpp"

namespace motioncue::platform {

struct Pose {
  Vec3 S = Vec3::Zero();     // m: SRP position, inertial axes
  Vec3 beta = Vec3::Zero();  // rad: roll, pitch, yaw
};

Lengths inverse_kinematics(const Geometry& g, const Pose& pose);

struct ForwardResult {
  Pose pose;
  int iterations = 0;
  double residual = 0;  // m: largest |length error| at the end
  bool converged = false;
};

class ForwardKinematics {
 public:
  static constexpr double kTolerance = 1e-10;  // m
  static constexpr int kMaxIterations = 10;

  explicit ForwardKinematics(const Geometry& g) : g_(g) {}
  // Starts from the previous solution (the neutral pose at first): a few iterations per call at
  // loop rate. Keeps the previous pose when it does not converge.
  ForwardResult solve(const Lengths& lengths);
  void reset(const Pose& p = Pose{}) { guess_ = p; }

 private:
  const Geometry& g_;
  Pose guess_;
};

}  // namespace motioncue::platform
