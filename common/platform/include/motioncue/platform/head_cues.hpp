// The cues a pose history gives at the pilot's head: the body angular rate and the specific
// force there, derived from three successive poses by central differences (what the OMCT and
// the station call the "achieved" motion, from the forward kinematics of the measured lengths).
// Plain C++ and Eigen: the sample times are passed in.
//
// With the head at S + L_IS(beta) r_head (r_head: the pilot's head from the SRP, platform axes):
//   body rate   w = T(beta)^-1 d(beta)/dt                 (the Euler-rate relation, frames.hpp)
//   force       f = L_IS(beta)^T (d2(head)/dt2 - g)      (g = (0, 0, +9.80665) m/s^2, z down)
// The derivatives are the three-point ones on unequal steps h0 (t1 - t0) and h1 (t2 - t1):
//   x'  = (x2 - x0) / (h0 + h1)
//   x'' = 2 ((x2 - x1) / h1 - (x1 - x0) / h0) / (h0 + h1)
// exact for a quadratic, and on equal steps the usual (x2 - 2 x1 + x0) / h^2.
#pragma once

#include <array>
#include <cstdint>

#include "motioncue/math/frames.hpp"
#include "motioncue/platform/kinematics.hpp"

namespace motioncue::platform {

struct HeadCues {
  Vec3 w = Vec3::Zero();  // rad/s: body rates p, q, r
  Vec3 f = Vec3::Zero();  // m/s^2: specific force at the head, platform axes
};

// The cues at the middle pose p1 of three taken at t0 < t1 < t2.
HeadCues head_cues(const Pose& p0, const Pose& p1, const Pose& p2, double h0, double h1,
                   const Vec3& head);

// The same, causal, for a stream of poses: push() each one with its time; a pose's cues are ready
// one pose later (at the middle of the last three). Poses whose time does not advance are
// skipped. The means since the last take() are what a display shows: a boxcar over its frame,
// which also averages away the differences' noise.
class HeadCueEstimator {
 public:
  explicit HeadCueEstimator(const Vec3& head) : head_(head) {}

  // The pose at time t (s). True when it gave a new estimate.
  bool push(double t, const Pose& p);
  // The newest estimate (zero before the third pose).
  const HeadCues& latest() const { return latest_; }
  // The mean of the estimates since the last take(), and how many there were; false (and the
  // latest) if none.
  bool take(HeadCues* mean, std::uint32_t* count = nullptr);
  void reset();

 private:
  Vec3 head_;
  std::array<Pose, 3> p_{};
  std::array<double, 3> t_{};
  int n_ = 0;  // poses held (up to 3)
  HeadCues latest_;
  HeadCues sum_;
  std::uint32_t summed_ = 0;
};

}  // namespace motioncue::platform
