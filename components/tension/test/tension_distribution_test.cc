#include "hx/tension/tension_distribution.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/QR>

#include "glpk_reference.h"
#include "test_support.h"

namespace hx::tension {
namespace {

using Status = TensionStatus;
constexpr double kTolerance = 1e-9;

template <int R>
Eigen::Matrix<double, R, kStringCount> structure_for(const Geometry& g, const EffectorPose& pose) {
  if constexpr (R == 6) {
    return structure_matrix(g, pose);
  } else {
    return structure_matrix_with_grasp(g, pose);
  }
}

// Zero wrench at the centre of the cube: K 1 = 0 by symmetry, so every
// string at Tmin is optimal (max tension = Tmin).
TEST(TensionDistributionTest, CentreZeroWrenchAllAtMinimum) {
  const Geometry g = testing::platform_geometry();
  const TensionDistributionModel model = make_tension_distribution_model(g);
  TensionDistributionData data;
  EffectorPose pose;
  pose.grasp_radius_m = 0.06;
  const StructureMatrix6 k = structure_matrix(g, pose);
  ASSERT_LT((k * Tensions::Ones()).norm(), 1e-14);
  const auto result = distribute_tension(model, data, k, Wrench6::Zero());
  ASSERT_EQ(result.status, Status::kOptimal);
  EXPECT_NEAR(result.max_tension_n, g.tension_min_n, 1e-12);
  for (int i = 0; i < kStringCount; ++i) EXPECT_NEAR(result.tension_n(i), g.tension_min_n, 1e-12);
}

// Hand case, 7-DOF: a grasp force of g = Tmin * sum_i K(6,i) is met by all
// strings at Tmin; zero grasp force is impossible (strings only pull
// outward), so zero wrench has no taut solution.
TEST(TensionDistributionTest, CentreGraspRow) {
  const Geometry g = testing::platform_geometry();
  const TensionDistributionModel model = make_tension_distribution_model(g);
  TensionDistributionData data;
  EffectorPose pose;
  pose.grasp_radius_m = 0.06;
  const StructureMatrix7 k = structure_matrix_with_grasp(g, pose);
  Wrench7 w = Wrench7::Zero();
  w(6) = g.tension_min_n * k.row(6).sum();
  const auto result = distribute_tension(model, data, k, w);
  ASSERT_EQ(result.status, Status::kOptimal);
  EXPECT_NEAR(result.max_tension_n, g.tension_min_n, 1e-12);
  EXPECT_EQ(distribute_tension(model, data, k, Wrench7::Zero()).status, Status::kNoTautSolution);
}

// Reference: GLPK on random poses and wrenches (fixed seed). Feasible
// cases: same objective within 1e-9 N and every constraint within 1e-9.
// Infeasible cases: same largest wrench scale within 1e-9 and K t = s w.
template <int R>
void compare_with_glpk(int feasible_target, std::uint64_t seed) {
  const Geometry g = testing::platform_geometry();
  const TensionDistributionModel model = make_tension_distribution_model(g);
  TensionDistributionData data;
  testing::GlpkTensionLp glpk(R, g.tension_min_n, g.tension_max_n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> tension(g.tension_min_n, g.tension_max_n);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const testing::PoseSampler sampler;
  int feasible = 0, scaled = 0, no_taut = 0, boundary = 0;
  double worst_objective = 0.0, worst_equality = 0.0, worst_bound = 0.0, worst_scale = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int n = 0; feasible < feasible_target; ++n) {
    const EffectorPose pose = sampler(g, rng);
    const Eigen::Matrix<double, R, kStringCount> k = structure_for<R>(g, pose);
    Eigen::Matrix<double, R, 1> w;
    if (n % 4 != 3) {
      Tensions t;  // a wrench the strings can produce: interior of the feasible set
      for (int i = 0; i < kStringCount; ++i) t(i) = tension(rng);
      w = k * t;
    } else {  // a random wrench, often infeasible
      for (int i = 0; i < R; ++i) w(i) = unit(rng) * (i < 3 ? 40.0 : 1.5);
      if (R == 7) w(6) = 10.0 + 60.0 * (0.5 + 0.5 * unit(rng));
    }
    const testing::GlpkSolution reference = glpk.solve_min_max(k, w);
    const TensionResult result = distribute_tension(model, data, k, w);
    if (reference.feasible) {
      if (result.status != Status::kOptimal) {
        // Only acceptable on the boundary of the feasible set.
        const testing::GlpkSolution scale = glpk.solve_max_scale(k, w);
        ASSERT_GE(scale.objective, 1.0 - kTolerance) << "case " << n << " " << to_string(result.status);
        ++boundary;
        continue;
      }
      ++feasible;
      worst_objective = std::max(worst_objective, std::abs(result.max_tension_n - reference.objective));
      worst_equality = std::max(worst_equality, (k * result.tension_n - w).cwiseAbs().maxCoeff());
      worst_bound = std::max({worst_bound, g.tension_min_n - result.tension_n.minCoeff(),
                              result.tension_n.maxCoeff() - g.tension_max_n});
      ASSERT_NEAR(result.max_tension_n, reference.objective, kTolerance) << "case " << n;
      ASSERT_LE((k * result.tension_n - w).cwiseAbs().maxCoeff(), kTolerance) << "case " << n;
      ASSERT_GE(result.tension_n.minCoeff(), g.tension_min_n - kTolerance) << "case " << n;
      ASSERT_LE(result.tension_n.maxCoeff(), g.tension_max_n + kTolerance) << "case " << n;
    } else {
      const testing::GlpkSolution scale = glpk.solve_max_scale(k, w);
      if (!scale.feasible) {
        ASSERT_EQ(result.status, Status::kNoTautSolution) << "case " << n;
        ++no_taut;
        continue;
      }
      if (result.status == Status::kOptimal) {  // boundary: GLPK rejected within its tolerance
        ASSERT_GE(scale.objective, 1.0 - kTolerance) << "case " << n;
        ++boundary;
        continue;
      }
      ASSERT_EQ(result.status, Status::kScaledWrench) << "case " << n;
      ++scaled;
      worst_scale = std::max(worst_scale, std::abs(result.wrench_scale - scale.objective));
      ASSERT_NEAR(result.wrench_scale, scale.objective, kTolerance) << "case " << n;
      ASSERT_LE((k * result.tension_n - result.wrench_scale * w).cwiseAbs().maxCoeff(), kTolerance);
      ASSERT_GE(result.tension_n.minCoeff(), g.tension_min_n - kTolerance);
      ASSERT_LE(result.tension_n.maxCoeff(), g.tension_max_n + kTolerance);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%dx8: %d feasible, %d scaled, %d no taut solution, %d boundary; worst |objective| %.2e N, "
              "|Kt-w| %.2e, bound %.2e, |scale| %.2e; %.1f s\n",
              R, feasible, scaled, no_taut, boundary, worst_objective, worst_equality, worst_bound,
              worst_scale, seconds);
}

TEST(TensionDistributionTest, MatchesGlpk6x8) { compare_with_glpk<6>(100000, 21); }
TEST(TensionDistributionTest, MatchesGlpk7x8) { compare_with_glpk<7>(30000, 22); }

// Warm start (previous active LP rows, KKT-verified) along a smooth
// trajectory, where it is taken on most cycles: same optimum as GLPK and as
// a cold solve (fresh Data) within 1e-9 N, constraints within 1e-9.
TEST(TensionDistributionTest, WarmStartAlongTrajectoryMatchesGlpk) {
  const Geometry g = testing::platform_geometry();
  const TensionDistributionModel model = make_tension_distribution_model(g);
  testing::GlpkTensionLp glpk(6, g.tension_min_n, g.tension_max_n);
  TensionDistributionData warm;
  const double mid = 0.5 * (g.tension_min_n + g.tension_max_n);
  const double half = 0.45 * (g.tension_max_n - g.tension_min_n);
  constexpr int kSteps = 4000;
  for (int n = 0; n < kSteps; ++n) {
    const double phase = 2.0 * M_PI * n / kSteps;
    EffectorPose pose;
    pose.position_m = Eigen::Vector3d(0.15 * std::sin(phase), 0.1 * std::sin(2 * phase), 0.1 * std::cos(phase));
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * std::sin(phase), Eigen::Vector3d(1, 1, 0).normalized()));
    pose.grasp_radius_m = 0.0625;
    const StructureMatrix6 k = structure_matrix(g, pose);
    Tensions t;
    for (int i = 0; i < kStringCount; ++i) t(i) = mid + half * std::sin((i + 1) * phase + 0.7 * i);
    const Wrench6 w = k * t;
    const testing::GlpkSolution reference = glpk.solve_min_max(k, w);
    ASSERT_TRUE(reference.feasible) << "step " << n;
    TensionDistributionData fresh;
    const TensionResult cold = distribute_tension(model, fresh, k, w);
    const TensionResult result = distribute_tension(model, warm, k, w);
    ASSERT_EQ(result.status, Status::kOptimal) << "step " << n;
    ASSERT_NEAR(result.max_tension_n, reference.objective, kTolerance) << "step " << n;
    ASSERT_NEAR(result.max_tension_n, cold.max_tension_n, kTolerance) << "step " << n;
    ASSERT_LE((k * result.tension_n - w).cwiseAbs().maxCoeff(), kTolerance) << "step " << n;
    ASSERT_GE(result.tension_n.minCoeff(), g.tension_min_n - kTolerance) << "step " << n;
    ASSERT_LE(result.tension_n.maxCoeff(), g.tension_max_n + kTolerance) << "step " << n;
  }
}

// The Data's hint (previous optimal LP basis) only changes the speed: one
// Data shared by 6x8 and 7x8 solves on unrelated random inputs gives the same
// optimum as a fresh Data every time.
TEST(TensionDistributionTest, StaleHintDoesNotChangeTheOptimum) {
  const Geometry g = testing::platform_geometry();
  const TensionDistributionModel model = make_tension_distribution_model(g);
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> tension(g.tension_min_n, g.tension_max_n);
  const testing::PoseSampler sampler;
  TensionDistributionData shared;
  for (int n = 0; n < 4000; ++n) {
    const EffectorPose pose = sampler(g, rng);
    Tensions t;
    for (int i = 0; i < kStringCount; ++i) t(i) = tension(rng);
    TensionDistributionData fresh;
    TensionResult with_hint, without_hint;
    if (n % 2 == 0) {
      const StructureMatrix6 k = structure_matrix(g, pose);
      with_hint = distribute_tension(model, shared, k, Wrench6(k * t));
      without_hint = distribute_tension(model, fresh, k, Wrench6(k * t));
      ASSERT_LE((k * with_hint.tension_n - k * t).cwiseAbs().maxCoeff(), kTolerance) << "case " << n;
    } else {
      const StructureMatrix7 k = structure_matrix_with_grasp(g, pose);
      with_hint = distribute_tension(model, shared, k, Wrench7(k * t));
      without_hint = distribute_tension(model, fresh, k, Wrench7(k * t));
      ASSERT_LE((k * with_hint.tension_n - k * t).cwiseAbs().maxCoeff(), kTolerance) << "case " << n;
    }
    ASSERT_EQ(with_hint.status, without_hint.status) << "case " << n;
    ASSERT_NEAR(with_hint.max_tension_n, without_hint.max_tension_n, kTolerance) << "case " << n;
    ASSERT_GE(with_hint.tension_n.minCoeff(), g.tension_min_n - kTolerance) << "case " << n;
  }
}

// Continuity option along a smooth trajectory through symmetric poses:
// with slack 0 the optimum is kept exactly; with slack 0.5 N the largest
// tension stays within the slack and the tensions move without jumps.
TEST(TensionDistributionTest, ContinuityOption) {
  const Geometry g = testing::platform_geometry();
  TensionDistributionOptions exact_options;
  exact_options.continuity = true;
  TensionDistributionOptions smooth_options;
  smooth_options.continuity = true;
  smooth_options.continuity_slack_n = 0.5;
  const TensionDistributionModel plain_model = make_tension_distribution_model(g);
  const TensionDistributionModel exact_model = make_tension_distribution_model(g, exact_options);
  const TensionDistributionModel smooth_model = make_tension_distribution_model(g, smooth_options);
  TensionDistributionData plain_data, exact_data, smooth_data;
  double plain_jump = 0.0, exact_jump = 0.0, smooth_jump = 0.0;
  Tensions plain_previous, exact_previous, smooth_previous;
  const int steps = 4000;
  for (int n = 0; n < steps; ++n) {
    const double phase = 2.0 * M_PI * n / steps;  // 1 mm, ~0.1 N per step
    EffectorPose pose;
    pose.position_m = Eigen::Vector3d(0.1 * std::sin(phase), 0.05 * std::sin(2 * phase), 0.0);
    pose.grasp_radius_m = 0.06;
    Wrench6 w = Wrench6::Zero();
    w.head<3>() = 15.0 * Eigen::Vector3d(std::cos(phase), std::sin(phase), 0.3 * std::sin(3 * phase));
    const StructureMatrix6 k = structure_matrix(g, pose);
    const auto plain = distribute_tension(plain_model, plain_data, k, w);
    const auto exact = distribute_tension(exact_model, exact_data, k, w);
    const auto smooth = distribute_tension(smooth_model, smooth_data, k, w);
    ASSERT_EQ(plain.status, Status::kOptimal);
    ASSERT_EQ(exact.status, Status::kOptimal);
    ASSERT_EQ(smooth.status, Status::kOptimal);
    EXPECT_NEAR(exact.max_tension_n, plain.max_tension_n, kTolerance);
    EXPECT_LE(smooth.max_tension_n, plain.max_tension_n + 0.5 + kTolerance);
    EXPECT_LE((k * smooth.tension_n - w).cwiseAbs().maxCoeff(), kTolerance);
    EXPECT_GE(smooth.tension_n.minCoeff(), g.tension_min_n - kTolerance);
    if (n > 0) {
      plain_jump = std::max(plain_jump, (plain.tension_n - plain_previous).cwiseAbs().maxCoeff());
      exact_jump = std::max(exact_jump, (exact.tension_n - exact_previous).cwiseAbs().maxCoeff());
      smooth_jump = std::max(smooth_jump, (smooth.tension_n - smooth_previous).cwiseAbs().maxCoeff());
    }
    plain_previous = plain.tension_n;
    exact_previous = exact.tension_n;
    smooth_previous = smooth.tension_n;
  }
  std::printf("largest per-step tension change: plain %.3f N, continuity slack 0: %.3f N, slack 0.5 N: %.3f N\n",
              plain_jump, exact_jump, smooth_jump);
  EXPECT_LE(exact_jump, plain_jump + kTolerance);
  EXPECT_LE(smooth_jump, 0.5);
}

// Pseudoinverse baseline = minimum-norm correction of the mid tension,
// checked against Eigen's complete orthogonal decomposition.
TEST(TensionDistributionTest, PseudoinverseMatchesMinimumNormSolution) {
  const Geometry g = testing::platform_geometry();
  const TensionDistributionModel model = make_tension_distribution_model(g);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> tension(g.tension_min_n, g.tension_max_n);
  const testing::PoseSampler sampler;
  for (int n = 0; n < 500; ++n) {
    const EffectorPose pose = sampler(g, rng);
    const StructureMatrix7 k = structure_matrix_with_grasp(g, pose);
    Tensions t;
    for (int i = 0; i < kStringCount; ++i) t(i) = tension(rng);
    const Wrench7 w = k * t;
    const auto result = distribute_tension_pseudoinverse(model, k, w);
    const Tensions middle = Tensions::Constant(0.5 * (g.tension_min_n + g.tension_max_n));
    const Eigen::MatrixXd kd = k;
    const Tensions expected = middle + Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(kd).solve(
                                           Eigen::VectorXd(w - k * middle));
    EXPECT_LT((result.tension_n - expected).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((k * result.tension_n - w).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_TRUE(result.status == Status::kFeasible || result.status == Status::kOutOfLimits);
  }
}

// Failures are reported and come with the safe tension Tmin.
TEST(TensionDistributionTest, ReportsFailures) {
  const Geometry g = testing::platform_geometry();
  const TensionDistributionModel model = make_tension_distribution_model(g);
  TensionDistributionData data;
  EffectorPose pose;
  pose.grasp_radius_m = 0.06;
  StructureMatrix6 k = structure_matrix(g, pose);
  Wrench6 w = Wrench6::Zero();
  w(0) = std::numeric_limits<double>::quiet_NaN();
  auto result = distribute_tension(model, data, k, w);
  EXPECT_EQ(result.status, Status::kNonFiniteInput);
  EXPECT_EQ(result.tension_n, Tensions::Constant(g.tension_min_n));
  // Rank deficient: all strings along x.
  StructureMatrix6 degenerate = StructureMatrix6::Zero();
  degenerate.row(0).setOnes();
  result = distribute_tension(model, data, degenerate, Wrench6::Zero());
  EXPECT_EQ(result.status, Status::kSingular);
  EXPECT_EQ(distribute_tension_pseudoinverse(model, degenerate, Wrench6::Zero()).status, Status::kSingular);
  // Effector outside the frame: every string pulls towards -x, so no taut
  // solution exists even for zero wrench.
  pose.position_m = Eigen::Vector3d(0.7, 0.0, 0.0);
  result = distribute_tension(model, data, structure_matrix(g, pose), Wrench6::Zero());
  EXPECT_EQ(result.status, Status::kNoTautSolution);
  // An infeasible wrench (200 N) is scaled down to what the strings can do.
  pose.position_m.setZero();
  k = structure_matrix(g, pose);
  w.setZero();
  w(2) = 200.0;
  result = distribute_tension(model, data, k, w);
  EXPECT_EQ(result.status, Status::kScaledWrench);
  EXPECT_GT(result.wrench_scale, 0.0);
  EXPECT_LT(result.wrench_scale, 1.0);
  EXPECT_LT((k * result.tension_n - result.wrench_scale * w).cwiseAbs().maxCoeff(), kTolerance);
  EXPECT_LE(result.tension_n.maxCoeff(), g.tension_max_n + kTolerance);
}

}  // namespace
}  // namespace hx::tension
