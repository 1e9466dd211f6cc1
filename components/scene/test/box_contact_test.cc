// A hand against a movable box (hx/scene/box_contact.h): the geometry
// checked by hand first, then against brute force (the box's surface
// sampled densely, the segment sampled densely; fixed seeds), and the
// coupling's force.
#include "hx/scene/box_contact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace hx::scene {
namespace {

/// A surface sample: where, and the outward normal of its face (box frame).
struct SurfaceSample {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
};

/// Every face of the box sampled on an n x n grid of cell centres, in the world.
std::vector<SurfaceSample> sample_surface(const Eigen::Isometry3d& world_from_box, const Eigen::Vector3d& half, int n) {
  std::vector<SurfaceSample> out;
  out.reserve(static_cast<std::size_t>(6 * n * n));
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (double side : {-1.0, 1.0}) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          Eigen::Vector3d q;
          q[axis] = side * half[axis];
          q[u] = half[u] * (-1.0 + (2.0 * i + 1.0) / n);
          q[v] = half[v] * (-1.0 + (2.0 * j + 1.0) / n);
          Eigen::Vector3d normal = Eigen::Vector3d::Zero();
          normal[axis] = side;
          out.push_back({world_from_box * q, world_from_box.linear() * normal});
        }
      }
    }
  }
  return out;
}

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> position(-0.2, 0.2);
  std::normal_distribution<double> gauss;
  Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(position(rng), position(rng), position(rng));
  return pose;
}

// Hand-computed: a sphere of 50 mm 30 mm from the +x face of a 0.2 m cube
// penetrates 20 mm; inside, it goes out through the nearest face.
TEST(BoxContact, ASphereBesideAFaceAndInsideTheBoxByHand) {
  const Eigen::Isometry3d pose(Eigen::Translation3d(1.0, 2.0, 3.0));
  const Eigen::Vector3d half(0.1, 0.1, 0.1);
  BoxContact c;
  ASSERT_TRUE(sphere_box_contact(Eigen::Vector3d(1.13, 2.01, 3.02), 0.05, pose, half, c));
  EXPECT_NEAR(c.depth_m, 0.02, 1e-15);
  EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(c.point_m.isApprox(Eigen::Vector3d(1.1, 2.01, 3.02)));
  EXPECT_FALSE(sphere_box_contact(Eigen::Vector3d(1.16, 2.0, 3.0), 0.05, pose, half, c));
  ASSERT_TRUE(sphere_box_contact(Eigen::Vector3d(1.0, 1.93, 3.0), 0.05, pose, half, c));  // 30 mm from -y
  EXPECT_NEAR(c.depth_m, 0.05 + 0.03, 1e-15);
  EXPECT_TRUE(c.normal.isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(c.point_m.isApprox(Eigen::Vector3d(1.0, 1.9, 3.0)));
}

// Random boxes and centres (seed 27): the distance to the nearest of 6 x 300^2
// surface samples, the nearest sample and its face's normal agree with
// closest_on_box, outside and inside (within the grid's cell).
TEST(BoxContact, TheClosestPointOnAnOrientedBoxMatchesADenselySampledSurface) {
  std::mt19937 rng(27);
  std::uniform_real_distribution<double> edge(0.03, 0.25), unit(-1.0, 1.0);
  constexpr int kGrid = 300;
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Isometry3d pose = random_pose(rng);
    const Eigen::Vector3d half(edge(rng), edge(rng), edge(rng));
    const double cell = 2.0 * half.maxCoeff() / kGrid;
    const std::vector<SurfaceSample> surface = sample_surface(pose, half, kGrid);
    for (int k = 0; k < 10; ++k) {
      const Eigen::Vector3d q(1.6 * half.x() * unit(rng), 1.6 * half.y() * unit(rng), 1.6 * half.z() * unit(rng));
      const Eigen::Vector3d point = pose * q;
      const bool is_inside = (q.cwiseAbs().array() <= half.array()).all();
      // Brute force: the nearest sample; inside, also the second-nearest face's distance (ties make the face ambiguous).
      double best = std::numeric_limits<double>::infinity();
      std::size_t best_i = 0;
      for (std::size_t i = 0; i < surface.size(); ++i) {
        const double d = (surface[i].point - point).norm();
        if (d < best) best = d, best_i = i;
      }
      const BoxPoint p = closest_on_box(point, pose, half);
      const double reference = is_inside ? -best : best;
      EXPECT_NEAR(p.signed_distance_m, reference, cell) << "trial " << trial << " point " << k;
      // The result lies on the surface, and its normal is the face's (inside) or the way to the point (outside).
      EXPECT_NEAR(closest_on_box(p.point_m, pose, half).signed_distance_m, 0.0, 1e-12);
      if (is_inside) {
        ++inside;
        std::vector<double> face_distance;
        for (int a = 0; a < 3; ++a) face_distance.push_back(half[a] - std::abs(q[a]));
        std::sort(face_distance.begin(), face_distance.end());
        if (face_distance[1] - face_distance[0] > 2.0 * cell) {
          EXPECT_LT((p.point_m - surface[best_i].point).norm(), 2.0 * cell);
          EXPECT_TRUE(p.normal.isApprox(surface[best_i].normal, 1e-12));
        }
      } else {
        ++outside;
        EXPECT_LT((p.point_m - surface[best_i].point).norm(), 2.0 * cell);
        EXPECT_TRUE((p.point_m + p.signed_distance_m * p.normal).isApprox(point, 1e-12));
      }
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 150);
}

// The sphere's contact is the closest point's: depth = radius - signed distance, touching when > 0.
TEST(BoxContact, TheSphereTouchesWhenTheSignedDistanceIsBelowItsRadius) {
  std::mt19937 rng(2027);
  std::uniform_real_distribution<double> edge(0.03, 0.2), unit(-1.0, 1.0), radius(0.005, 0.09);
  int touching = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Isometry3d pose = random_pose(rng);
    const Eigen::Vector3d half(edge(rng), edge(rng), edge(rng));
    const Eigen::Vector3d centre = pose * Eigen::Vector3d(2 * half.x() * unit(rng), 2 * half.y() * unit(rng),
                                                          2 * half.z() * unit(rng));
    const double r = radius(rng);
    const BoxPoint p = closest_on_box(centre, pose, half);
    BoxContact c;
    ASSERT_EQ(sphere_box_contact(centre, r, pose, half, c), p.signed_distance_m < r);
    if (p.signed_distance_m >= r) continue;
    ++touching;
    EXPECT_DOUBLE_EQ(c.depth_m, r - p.signed_distance_m);
    EXPECT_EQ(c.point_m, p.point_m);
    EXPECT_EQ(c.normal, p.normal);
    EXPECT_EQ(c.centre_m, centre);
  }
  EXPECT_GT(touching, 500);
}

// Random capsules (seed 77): the core point found is as deep as the deepest of
// 20,001 points sampled along the segment (their signed distances from
// closest_on_box, checked above), within the sampling step.
TEST(BoxContact, TheCapsulesDeepestCorePointMatchesADenselySampledSegment) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> edge(0.03, 0.2), unit(-1.0, 1.0), radius(0.005, 0.05);
  constexpr int kSamples = 20001;
  int touching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Isometry3d pose = random_pose(rng);
    const Eigen::Vector3d half(edge(rng), edge(rng), edge(rng));
    const auto random_point = [&] {
      return pose * Eigen::Vector3d(2 * half.x() * unit(rng), 2 * half.y() * unit(rng), 2 * half.z() * unit(rng));
    };
    const Eigen::Vector3d a = random_point(), b = random_point();
    double reference = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kSamples; ++i) {
      const Eigen::Vector3d s = a + (static_cast<double>(i) / (kSamples - 1)) * (b - a);
      reference = std::min(reference, closest_on_box(s, pose, half).signed_distance_m);
    }
    const Eigen::Vector3d core = segment_point_deepest_in_box(a, b, pose, half);
    const double found = closest_on_box(core, pose, half).signed_distance_m;
    const double step = (b - a).norm() / (kSamples - 1);
    EXPECT_LE(found, reference + 1e-9) << "trial " << trial;  // never shallower than the samples' best
    EXPECT_GE(found, reference - step) << "trial " << trial;  // and the samples are within a step of it
    EXPECT_LT(((core - a).cross(b - a)).norm(), 1e-12 + 1e-12 * (b - a).squaredNorm());  // on the segment
    const double r = radius(rng);
    BoxContact c;
    if (capsule_box_contact(a, b, r, pose, half, c)) {
      ++touching;
      EXPECT_NEAR(c.depth_m, r - found, 1e-15);
      EXPECT_EQ(c.centre_m, core);
    } else {
      EXPECT_GE(found, r);
    }
  }
  EXPECT_GT(touching, 100);
}

// A capsule lying flat in a box's top face: the whole overlap is equally
// deep, and its middle carries the contact (the force at the middle of the
// line of contact, not at an arbitrary end of it).
TEST(BoxContact, ACapsuleLyingOnAFaceTouchesAtTheMiddleOfItsOverlap) {
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d half(0.1, 0.1, 0.05);
  BoxContact c;
  // Core 10 mm above the top face, from x = 0.0 to x = 0.3: over the box from 0.0 to 0.1.
  ASSERT_TRUE(capsule_box_contact(Eigen::Vector3d(0.0, 0.0, 0.06), Eigen::Vector3d(0.3, 0.0, 0.06), 0.02, pose, half,
                                  c));
  EXPECT_NEAR(c.depth_m, 0.01, 1e-9);
  EXPECT_NEAR(c.centre_m.x(), 0.05, 1e-6);
  EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(c.point_m.z(), 0.05, 1e-12);
  // A degenerate segment is its sphere.
  BoxContact sphere;
  ASSERT_TRUE(capsule_box_contact(Eigen::Vector3d(0.12, 0, 0), Eigen::Vector3d(0.12, 0, 0), 0.05, pose, half, c));
  ASSERT_TRUE(sphere_box_contact(Eigen::Vector3d(0.12, 0, 0), 0.05, pose, half, sphere));
  EXPECT_EQ(c.depth_m, sphere.depth_m);
  EXPECT_EQ(c.point_m, sphere.point_m);
}

// The coupling: k_o d + b_o (closing speed), pushing only; the damper sees
// only the relative velocity at the point (a box turning under the hand).
TEST(BoxContact, TheCouplingsForceIsTheSpringPlusTheDamperOnTheClosingSpeedOnly) {
  const BoxCoupling coupling{3000.0, 20.0};
  BoxContact c;
  c.depth_m = 0.004;
  c.normal = -Eigen::Vector3d::UnitX();  // the box's -x face, the hand pushing along +x
  EXPECT_DOUBLE_EQ(coupling_normal_force_n(c, coupling, Eigen::Vector3d(0.1, 0.0, 0.0)), 3000 * 0.004 + 20 * 0.1);
  EXPECT_DOUBLE_EQ(coupling_normal_force_n(c, coupling, Eigen::Vector3d(-0.1, 0.3, 0.0)), 3000 * 0.004);  // leaving
  EXPECT_DOUBLE_EQ(coupling_normal_force_n(c, coupling, Eigen::Vector3d(-1.0, 0.0, 0.0)), 12.0);  // never pulls
  // The box turning at 2 rad/s about z: its -x face's point 0.05 m off the centre in y moves at -0.1 m/s along x...
  const Eigen::Vector3d v = box_velocity_at(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d(-0.06, 0.05, 0.0));
  EXPECT_TRUE(v.isApprox(Eigen::Vector3d(-0.1, -0.12, 0.0)));
  // ... so a hand still there closes on it at 0.1 m/s.
  EXPECT_DOUBLE_EQ(coupling_normal_force_n(c, coupling, Eigen::Vector3d::Zero() - v), 3000 * 0.004 + 20 * 0.1);
}

}  // namespace
}  // namespace hx::scene
