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
// The same from the pose's rotation L_IS already formed (the washout's, in the cue path: the
// three sines and cosines of an attitude are computed once).
Lengths inverse_kinematics(const Geometry& g, const Vec3& S, const RotationIS& L);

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
  // Newton-Raphson from the previous solution extrapolated by its last change (the neutral pose
  // at first and after reset()): one update per call at loop rate. Keeps the previous pose when
  // it does not converge.
  ForwardResult solve(const Lengths& lengths);
  void reset(const Pose& p = Pose{});

 private:
  const Geometry& g_;
  Pose guess_;           // the last solution
  Pose previous_;        // the one before it
  bool moving_ = false;  // both are solutions of successive calls: extrapolate
};

}  // namespace motioncue::platform
