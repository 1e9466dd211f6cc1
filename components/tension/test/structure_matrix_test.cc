#include "hx/tension/structure_matrix.h"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/SVD>

#include "test_support.h"

namespace hx::tension {
namespace {

EffectorPose perturbed(const EffectorPose& pose, int coordinate, double h) {
  EffectorPose p = pose;
  if (coordinate < 3) {
    p.position_m(coordinate) += h;
  } else if (coordinate < 6) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(coordinate - 3);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(h, axis)) * pose.orientation;
  } else {
    p.grasp_radius_m += h;
  }
  return p;
}

// Force rows are unit vectors towards the anchors; the moment rows are
// (P_i - P) x u_i (eq. 3-4), checked at the centre by hand.
TEST(StructureMatrixTest, HandComputedAtCentre) {
  const Geometry g = make_geometry(0.5, 0.5, 0.5, 1.0, 30.0, 0.04, 0.085);
  EffectorPose pose;
  pose.grasp_radius_m = 0.05;
  const StructureMatrix7 k = structure_matrix_with_grasp(g, pose);
  const double l = std::sqrt(0.25 + 0.25 + 0.45 * 0.45);
  // String 1: P1,2 = (0, 0, 0.05) towards A1 = (0.5, 0.5, 0.5).
  const Eigen::Vector3d u1 = Eigen::Vector3d(0.5, 0.5, 0.45) / l;
  EXPECT_TRUE((k.block<3, 1>(0, 0).isApprox(u1)));
  EXPECT_TRUE((k.block<3, 1>(3, 0).isApprox(Eigen::Vector3d(0, 0, 0.05).cross(u1))));
  EXPECT_NEAR(k(6, 0), 0.45 / l, 1e-15);  // radial (local z) component
  // String 3: P3,4 = (0.05, 0, 0) towards A3 = (0.5, -0.5, 0.5).
  EXPECT_NEAR(k(6, 2), 0.45 / l, 1e-15);
  for (int i = 0; i < kStringCount; ++i) EXPECT_NEAR((k.block<3, 1>(0, i).norm()), 1.0, 1e-15);
  // Full rank 7: every wrench direction (incl. grasp) is controllable.
  const Eigen::JacobiSVD<StructureMatrix7> svd(k);
  EXPECT_GT(svd.singularValues()(6) / svd.singularValues()(0), 1e-3);
}

// Virtual work: K7 = -(dl/dq)^T, checked by central finite differences.
TEST(StructureMatrixTest, MatchesFiniteDifferenceOfLengths) {
  const Geometry g = testing::platform_geometry();
  std::mt19937_64 rng(2);
  const testing::PoseSampler sampler;
  for (int n = 0; n < 200; ++n) {
    const EffectorPose pose = sampler(g, rng);
    const LengthJacobian jacobian = length_jacobian(g, pose);
    for (int c = 0; c < 7; ++c) {
      const double h = 1e-6;
      const StringArray plus = string_lengths(g, perturbed(pose, c, h));
      const StringArray minus = string_lengths(g, perturbed(pose, c, -h));
      for (int i = 0; i < kStringCount; ++i) {
        const double numeric = (plus[static_cast<std::size_t>(i)] - minus[static_cast<std::size_t>(i)]) / (2 * h);
        EXPECT_NEAR(jacobian(i, c), numeric, 1e-8) << "string " << i << " coordinate " << c;
      }
    }
    EXPECT_TRUE(structure_matrix(g, pose).isApprox(structure_matrix_with_grasp(g, pose).topRows<6>()));
  }
}

// Independent reference: the wrench of K t equals the sum of the string
// forces t_i u_i applied at P_i, moments taken about P.
TEST(StructureMatrixTest, WrenchEqualsSumOfStringForces) {
  const Geometry g = testing::platform_geometry();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> tension(1.0, 30.0);
  const testing::PoseSampler sampler;
  for (int n = 0; n < 200; ++n) {
    const EffectorPose pose = sampler(g, rng);
    Tensions t;
    for (int i = 0; i < kStringCount; ++i) t(i) = tension(rng);
    const auto points = attachment_points(g, pose);
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int i = 0; i < kStringCount; ++i) {
      const auto s = static_cast<std::size_t>(i);
      const Eigen::Vector3d f = t(i) * (g.frame_anchor[s] - points[s]).normalized();
      force += f;
      moment += (points[s] - pose.position_m).cross(f);
    }
    const Wrench6 w = structure_matrix(g, pose) * t;
    EXPECT_LT((w.head<3>() - force).norm(), 1e-12);
    EXPECT_LT((w.tail<3>() - moment).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace hx::tension
