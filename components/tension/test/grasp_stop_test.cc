// grasp_stop_terms against the forward model: the pattern d is checked by
// multiplying it with the structure matrix, and dr/dl against string lengths
// re-computed from perturbed poses (the radius moved: the estimate moves by
// the same amount; any other coordinate moved: the estimate stays).
#include <gtest/gtest.h>

#include <random>

#include "hx/tension/grasp_stop.h"
#include "test_support.h"

namespace hx::tension {
namespace {

double estimate_change(const GraspStopTerms& terms, const StringArray& from, const StringArray& to) {
  double change = 0.0;
  for (int i = 0; i < kStringCount; ++i) change += terms.radius_per_length[i] * (to[i] - from[i]);
  return change;
}

// Checks every valid result on `count` poses of `sampler`; returns how many were valid.
int check_terms(const testing::PoseSampler& sampler, int count, std::uint64_t seed) {
  const Geometry geometry = testing::platform_geometry();
  std::mt19937_64 rng(seed);
  GraspStopData data;
  constexpr double kStep = 1e-6;  // m / rad
  double worst_wrench = 0, worst_grasp = 0, worst_radius = 0, worst_other = 0, lowest_d = 1;
  int valid = 0;
  for (int n = 0; n < count; ++n) {
    const EffectorPose pose = sampler(geometry, rng);
    const GraspStopTerms terms = grasp_stop_terms(structure_matrix_with_grasp(geometry, pose), data);
    if (!terms.valid) continue;
    ++valid;
    Tensions d;
    for (int i = 0; i < kStringCount; ++i) d(i) = terms.tension_per_grasp_n[i];
    const Eigen::Matrix<double, 7, 1> w = structure_matrix_with_grasp(geometry, pose) * d;
    worst_wrench = std::max(worst_wrench, w.head<6>().cwiseAbs().maxCoeff());
    worst_grasp = std::max(worst_grasp, std::abs(w(6) - 1.0));
    lowest_d = std::min(lowest_d, d.minCoeff());
    const StringArray base = string_lengths(geometry, pose);
    EffectorPose opened = pose;
    opened.grasp_radius_m += kStep;
    worst_radius = std::max(worst_radius, std::abs(estimate_change(terms, base, string_lengths(geometry, opened)) - kStep));
    for (int axis = 0; axis < 3; ++axis) {
      EffectorPose moved = pose;
      moved.position_m[axis] += kStep;
      worst_other = std::max(worst_other, std::abs(estimate_change(terms, base, string_lengths(geometry, moved))));
      EffectorPose turned = pose;
      turned.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(kStep, Eigen::Vector3d::Unit(axis))) * pose.orientation;
      worst_other = std::max(worst_other, std::abs(estimate_change(terms, base, string_lengths(geometry, turned))));
    }
  }
  std::printf("grasp stop terms valid on %d of %d random poses (+-%.2f m, <= %.0f deg): |K6 d| %.2e, |k7.d - 1| "
              "%.2e, min d %.3f; radius step error %.2e (of %.0e), other coordinates %.2e\n",
              valid, count, sampler.position_half_range_m, sampler.max_angle_rad * 180 / M_PI, worst_wrench, worst_grasp,
              lowest_d, worst_radius, kStep, worst_other);
  EXPECT_LT(worst_wrench, 1e-9);
  EXPECT_LT(worst_grasp, 1e-9);
  EXPECT_GE(lowest_d, 0.0);
  // First-order model: errors of second order in the 1e-6 step.
  EXPECT_LT(worst_radius, 1e-3 * kStep);
  EXPECT_LT(worst_other, 1e-3 * kStep);
  return valid;
}

// Where a hand grasps (the central workspace) a pattern always exists.
TEST(GraspStopTest, CentralWorkspaceAlwaysHasAPattern) {
  testing::PoseSampler central;
  central.position_half_range_m = 0.1;
  central.max_angle_rad = 15.0 * M_PI / 180.0;
  EXPECT_EQ(check_terms(central, 2000, 41), 2000);
}

// Near the frame (+-0.2 m, 30 deg) some poses have none: no non-negative
// tension pattern opens the hand without a net wrench there; the terms are
// then invalid (the solver falls back to the remote grasp force).
TEST(GraspStopTest, WholeWorkspaceValidTermsAreExact) {
  const int valid = check_terms(testing::PoseSampler{}, 2000, 42);
  EXPECT_GT(valid, 1000);
}

}  // namespace
}  // namespace hx::tension
