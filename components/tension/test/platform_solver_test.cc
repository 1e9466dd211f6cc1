// The tension solver's per-state logic (hx/tension/platform_solver.h), out
// of the node: the velocity estimate against the known motion, timed by the
// states' stamps; a failed solve keeps the last pose; the answer's tensions
// against the re-computed structure matrix (the 6x8 problem for a wrench
// without grasp force, the 7x8 one with it); the remote grasp stop where the
// pose has no local model; the reference lengths against re-computed lengths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hx/tension/platform_solver.h"
#include "hx/tension/structure_matrix.h"
#include "test_support.h"

namespace hx::tension {
namespace {

constexpr int64_t kMs = 1'000'000;

EffectorPose moving_pose(double t_s, const Eigen::Vector3d& velocity) {
  EffectorPose p;
  p.position_m = Eigen::Vector3d(0.01, -0.02, 0.03) + velocity * t_s;
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  p.grasp_radius_m = 0.07;
  return p;
}

TEST(PlatformSolverTest, VelocityConvergesToTheTrueMotionTimedByTheStamps) {
  const Geometry g = testing::platform_geometry();
  const PlatformSolverModel model = make_platform_solver_model(g);
  const Eigen::Vector3d v(0.3, -0.2, 0.1);
  for (const int64_t period_ns : {kMs, 2 * kMs}) {  // the same motion sampled at 1 and 0.5 kHz
    PlatformSolverData data;
    for (int k = 0; k <= 300; ++k) {
      const double t = k * period_ns * 1e-9;
      const EffectorEstimate& e =
          estimate_effector(model, data, string_lengths(g, moving_pose(t, v)), 1'000'000'000 + k * period_ns);
      ASSERT_EQ(e.status, ForwardKinematicsStatus::kConverged) << k;
    }
    const EffectorEstimate& e = data.estimate;
    EXPECT_NEAR((e.linear_velocity_mps - v).norm(), 0.0, 1e-5) << period_ns;
    EXPECT_NEAR(e.angular_velocity_rad_s.norm(), 0.0, 1e-6);
    EXPECT_NEAR(e.grasp_radius_rate_mps, 0.0, 1e-6);
    EXPECT_NEAR((e.pose.position_m - moving_pose(300 * period_ns * 1e-9, v).position_m).norm(), 0.0, 1e-9);
  }
}

TEST(PlatformSolverTest, AFailedSolveKeepsTheLastPoseAndIsCounted) {
  const Geometry g = testing::platform_geometry();
  const PlatformSolverModel model = make_platform_solver_model(g);
  PlatformSolverData data;
  const EffectorPose pose = moving_pose(0.0, Eigen::Vector3d::Zero());
  estimate_effector(model, data, string_lengths(g, pose), kMs);
  StringArray bad = string_lengths(g, pose);
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  const EffectorEstimate& e = estimate_effector(model, data, bad, 2 * kMs);
  EXPECT_EQ(e.status, ForwardKinematicsStatus::kNonFiniteInput);
  EXPECT_TRUE(e.valid);
  EXPECT_NEAR((e.pose.position_m - pose.position_m).norm(), 0.0, 1e-12);
  EXPECT_EQ(data.kinematics_failures, 1u);
}

TEST(PlatformSolverTest, AnswersRenderTheRequestWithTheRightProblem) {
  const Geometry g = testing::platform_geometry();
  const PlatformSolverModel model = make_platform_solver_model(g);
  std::mt19937_64 rng(11);
  const testing::PoseSampler sampler{0.1, 15.0 * M_PI / 180.0};
  int with_grasp = 0;
  for (int n = 0; n < 500; ++n) {
    PlatformSolverData data;
    const EffectorPose pose = sampler(g, rng);
    ASSERT_EQ(estimate_effector(model, data, string_lengths(g, pose), kMs).status, ForwardKinematicsStatus::kConverged);
    WrenchRequest request;
    request.wrench << 2.0, -1.0, 3.0, 0.05, 0.0, -0.05, (n % 2) ? 25.0 : 0.0;
    request.grasp_enabled = true;
    const TensionAnswer a = solve_tensions(model, data, request);
    if (a.distribution.status != TensionStatus::kOptimal) continue;
    const StructureMatrix7 k7 = structure_matrix_with_grasp(g, data.estimate.pose);
    Tensions t;
    for (int i = 0; i < kStringCount; ++i) t(i) = a.tension_n[i];
    const Wrench7 rendered = k7 * t;
    EXPECT_LT((rendered.head<6>() - request.wrench.head<6>()).cwiseAbs().maxCoeff(), 1e-9) << n;
    if (request.wrench[6] > 0.0) {
      // The grasp row is part of the problem when a grasp force is wanted,
      // unless the strings' Tmin alone already opens the hand harder (no
      // taut solution of the 7x8 problem): then the 6x8 optimum.
      if (std::abs(rendered[6] - request.wrench[6]) < 1e-9) {
        ++with_grasp;
      } else {
        EXPECT_GT(rendered[6], request.wrench[6]) << n;
      }
    }
    for (double ti : a.tension_n) {
      EXPECT_GE(ti, g.tension_min_n - 1e-9);
      EXPECT_LE(ti, g.tension_max_n + 1e-9);
    }
    const StringArray lengths = string_lengths(g, data.estimate.pose);
    for (int i = 0; i < kStringCount; ++i) EXPECT_NEAR(a.reference_length_m[i], lengths[i], 1e-12);
  }
  EXPECT_GT(with_grasp, 150);
}

TEST(PlatformSolverTest, GraspStopIsLocalWhereTheModelExistsElseRemoteAndBounded) {
  const Geometry g = testing::platform_geometry();
  const PlatformSolverModel model = make_platform_solver_model(g);
  std::mt19937_64 rng(5);
  const testing::PoseSampler sampler;  // +-0.2 m, 30 degrees: some poses have no local model
  int local = 0, remote = 0;
  for (int n = 0; n < 400; ++n) {
    PlatformSolverData data;
    EffectorPose pose = sampler(g, rng);
    pose.grasp_radius_m = 0.055;  // 5 mm inside a 60 mm object
    if (estimate_effector(model, data, string_lengths(g, pose), kMs).status != ForwardKinematicsStatus::kConverged)
      continue;
    WrenchRequest request;
    request.grasp_stop = {true, 0.060, 10000.0, 0.0, 0.0, 30.0};
    const TensionAnswer a = solve_tensions(model, data, request);
    if (a.grasp_terms.valid) {
      ++local;
      EXPECT_TRUE(a.grasp_stop.active);
      EXPECT_FALSE(a.grasp_stop_remote);
      EXPECT_NEAR(a.grasp_reference_radius_m, 0.055, 1e-9);
    } else {
      ++remote;
      EXPECT_FALSE(a.grasp_stop.active);  // the gateway cannot render it here
      EXPECT_TRUE(a.grasp_stop_remote);
      if (a.distribution.status != TensionStatus::kOptimal) continue;
      // Rendered here at the remote stiffness limit: 2 kN/m * 5 mm = 10 N of grasp force.
      Tensions t;
      for (int i = 0; i < kStringCount; ++i) t(i) = a.tension_n[i];
      EXPECT_NEAR((structure_matrix_with_grasp(g, data.estimate.pose) * t)[6], 10.0, 1e-6) << n;
    }
  }
  std::printf("grasp stop: %d poses local, %d remote\n", local, remote);
  EXPECT_GT(local, 100);
  EXPECT_GT(remote, 10);
}

}  // namespace
}  // namespace hx::tension
