// Inverse kinematics and the actuator limiting, bit for bit, over a long run that drives every
// actuator into its soft zone, its speed and acceleration limits and beyond its stroke, with
// non-finite poses held off. The fingerprints were taken from the straightforward
// implementation (commit 777cb57, before issue 14's restructuring for speed); a change of one
// of them is a change of results and needs a reason, not a new number.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config_files.hpp"
#include "fingerprint.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/platform/actuator_limiter.hpp"
#include "motioncue/platform/kinematics.hpp"

namespace motioncue::platform {
namespace {

Geometry default_geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

// 40 s at 500 Hz: sines up to 1.5 times the single-axis reach, held random offsets and a jump
// every 2 s, a NaN pose every 1009th pass.
Pose pose_at(int k, test::Xorshift& rng, Pose& held) {
  if (k % 1000 == 0) {
    held.S = Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.15, 0.15));
    held.beta = Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
  }
  const double t = k * 0.002;
  Pose p;
  p.S = held.S +
        Vec3(0.2 * std::sin(0.8 * t), 0.18 * std::sin(1.9 * t + 1), 0.12 * std::sin(2.7 * t + 2));
  p.beta = held.beta + Vec3(0.2 * std::sin(1.1 * t + 0.3), 0.15 * std::sin(0.5 * t),
                            0.25 * std::sin(3.3 * t + 1.2));
  if (k % 1009 == 1008) p.beta[2] = std::numeric_limits<double>::quiet_NaN();
  return p;
}

TEST(Golden, InverseKinematicsAndLimitingBitForBit) {
  const Geometry g = default_geometry();
  ActuatorLimiter lim(g);
  test::Xorshift rng(0x1e65);
  Pose held;
  test::Fingerprint ik, limited;
  unsigned soft = 0, rate = 0, faults = 0;
  for (int k = 0; k < 20000; ++k) {
    const Pose p = pose_at(k, rng, held);
    const Lengths raw = inverse_kinematics(g, p);
    ik.add_all(raw);
    // From the rotation already formed (the cue path's form), the very same lengths.
    const Lengths again = inverse_kinematics(g, p.S, RotationIS(EulerTrig(p.beta)));
    for (std::size_t i = 0; i < kNumActuators; ++i) {
      if (!std::isnan(raw[i])) {
        ASSERT_EQ(again[i], raw[i]) << k;
      }
    }
    const ActuatorCommand& c = lim.step(raw, 0.002);
    limited.add_all(c.length);
    limited.add_all(c.velocity);
    limited.add(c.soft_mask);
    limited.add(c.rate_mask);
    limited.add(c.hard_mask);
    limited.add(c.fault);
    soft += c.soft_mask != 0;
    rate += c.rate_mask != 0;
    faults += c.fault;
  }
  // The run is what it claims: every limit acted, none needed the hard clip.
  EXPECT_GT(soft, 2000u);
  EXPECT_GT(rate, 200u);
  EXPECT_EQ(faults, 19u);
  EXPECT_EQ(lim.hard_clips(), 0u);
  EXPECT_EQ(ik.value(), 0x8be76513d5719554ULL) << std::hex << " 0x" << ik.value();
  EXPECT_EQ(limited.value(), 0x653d79997e79d8c4ULL) << std::hex << " 0x" << limited.value();
}

}  // namespace
}  // namespace motioncue::platform
