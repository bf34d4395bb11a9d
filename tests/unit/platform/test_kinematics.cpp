#include <gtest/gtest.h>

#include <random>

#include "config_files.hpp"
#include "motioncue/config/geometry_yaml.hpp"
#include "motioncue/platform/kinematics.hpp"
#include "motioncue/platform/workspace.hpp"

namespace motioncue::platform {
namespace {

Geometry default_geometry() {
  return config::load_geometry(std::string(MOTIONCUE_CONFIG_DIR) + "/platform/default.yaml");
}

bool inside(const Geometry& g, const Lengths& l) {
  for (double x : l)
    if (x < g.min_length || x > g.max_length) return false;
  return true;
}

// Random poses spread over the whole workspace (rejection-sampled inside the stroke).
std::vector<Pose> random_poses(const Geometry& g, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> t(-0.28, 0.28), r(-0.42, 0.42);
  std::vector<Pose> out;
  while (static_cast<int>(out.size()) < n) {
    Pose p;
    p.S = Vec3(t(rng), t(rng), 0.8 * t(rng));
    p.beta = Vec3(r(rng), r(rng), r(rng));
    if (inside(g, inverse_kinematics(g, p))) out.push_back(p);
  }
  return out;
}

TEST(Kinematics, InverseGivesTheNeutralLengthsAtNeutral) {
  const Geometry g = default_geometry();
  const Lengths l = inverse_kinematics(g, Pose{});
  for (std::size_t i = 0; i < kNumActuators; ++i) {
    EXPECT_EQ(l[i], g.neutral[i]);
    EXPECT_NEAR(l[i], 0.8816, 1e-4);
  }
}

TEST(Kinematics, ForwardFromNeutralRecoversThousandsOfRandomPosesWithinTenIterations) {
  const Geometry g = default_geometry();
  int worst_iterations = 0;
  for (const Pose& p : random_poses(g, 3000, 7)) {
    ForwardKinematics fk(g);  // from neutral: the hardest start
    const ForwardResult r = fk.solve(inverse_kinematics(g, p));
    ASSERT_TRUE(r.converged) << "pose " << p.S.transpose() << " / " << p.beta.transpose();
    worst_iterations = std::max(worst_iterations, r.iterations);
    EXPECT_LT((r.pose.S - p.S).norm(), 1e-9);
    EXPECT_LT((r.pose.beta - p.beta).norm(), 1e-9);
    EXPECT_LT(r.residual, 1e-9);
  }
  EXPECT_LE(worst_iterations, ForwardKinematics::kMaxIterations);
}

TEST(Kinematics, ForwardFromThePreviousPoseTakesFewIterationsAlongATrajectory) {
  const Geometry g = default_geometry();
  ForwardKinematics fk(g);
  for (int k = 0; k < 5000; ++k) {
    const double t = k * 0.002;
    Pose p;
    p.S = Vec3(0.15 * std::sin(0.7 * t), 0.12 * std::sin(1.1 * t), 0.1 * std::sin(0.5 * t));
    p.beta = Vec3(0.2 * std::sin(0.9 * t), 0.15 * std::sin(0.6 * t), 0.2 * std::sin(0.3 * t));
    const ForwardResult r = fk.solve(inverse_kinematics(g, p));
    ASSERT_TRUE(r.converged);
    // From the last solution moved on by its last change, one Newton update reaches the
    // tolerance (two passes: the update and the check), once it has two solutions to go by.
    EXPECT_LE(r.iterations, k < 2 ? 3 : 1) << k;
    EXPECT_LT(r.residual, ForwardKinematics::kTolerance);
    EXPECT_LT((r.pose.S - p.S).norm(), 1e-9);
  }
}

// After a jump (a refused command, a reset elsewhere) the extrapolation points the wrong way for
// one call: that call still converges, from the start it was given.
TEST(Kinematics, ForwardConvergesAfterAJumpAndAfterAReset) {
  const Geometry g = default_geometry();
  ForwardKinematics fk(g);
  Pose p;
  for (int k = 0; k < 10; ++k) {
    p.S = Vec3(0.001 * k, 0, 0);
    ASSERT_TRUE(fk.solve(inverse_kinematics(g, p)).converged);
  }
  p.S = Vec3(-0.15, 0.1, 0.05);
  p.beta = Vec3(0.1, -0.1, 0.2);
  ForwardResult r = fk.solve(inverse_kinematics(g, p));
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.pose.S - p.S).norm(), 1e-9);
  fk.reset();
  r = fk.solve(inverse_kinematics(g, p));
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.pose.beta - p.beta).norm(), 1e-9);
}

TEST(Workspace, DefaultBaseHasTheReachOfItsClass) {
  const auto r = workspace_reach(default_geometry());
  // "About" the class's figures: within -15% / +25% (heave down is 0.216 m against 0.18: a
  // synergistic hexapod reaches further down than up).
  auto about = [](double v, double target) { return v > 0.85 * target && v < 1.25 * target; };
  for (int a : {0, 1}) {
    EXPECT_TRUE(about(r[static_cast<std::size_t>(a)].plus, 0.25)) << a;
    EXPECT_TRUE(about(r[static_cast<std::size_t>(a)].minus, 0.25)) << a;
  }
  EXPECT_TRUE(about(r[2].plus, 0.18) && about(r[2].minus, 0.18));
  for (int a : {3, 4}) {
    EXPECT_TRUE(about(r[static_cast<std::size_t>(a)].plus, 21 * kDegToRad)) << a;
    EXPECT_TRUE(about(r[static_cast<std::size_t>(a)].minus, 21 * kDegToRad)) << a;
  }
  EXPECT_TRUE(about(r[5].plus, 22 * kDegToRad) && about(r[5].minus, 22 * kDegToRad));
  // Just past the reach an actuator is out of its stroke.
  const Geometry g = default_geometry();
  Pose p;
  p.S[2] = r[2].plus + 1e-4;
  EXPECT_FALSE(inside(g, inverse_kinematics(g, p)));
}

}  // namespace
}  // namespace motioncue::platform
