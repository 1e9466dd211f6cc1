// Finger-like lookup curves for tests and benchmarks: the fingertip path of a
// finger flexing about its MCP joint, a curling arc in the curve's x-z plane
// (local frame: MCP at the origin, finger extended along +x, flexing toward -z).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <random>
#include <vector>

#include "hx/scene/curve_query.h"

namespace hx::scene::testing {

/// `point_count` points of an arc of `sweep_rad` whose radius shrinks from
/// `radius_m` to (1 - curl) * radius_m as the finger flexes.
inline std::vector<Eigen::Vector3d> finger_arc(std::size_t point_count, double radius_m, double sweep_rad,
                                               double curl) {
  std::vector<Eigen::Vector3d> points(point_count);
  for (std::size_t i = 0; i < point_count; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(point_count - 1);
    const double angle = s * sweep_rad;
    const double r = radius_m * (1.0 - curl * s);
    points[i] = Eigen::Vector3d(r * std::cos(angle), 0.0, -r * std::sin(angle));
  }
  return points;
}

/// Five fingers of a hand whose palm is `palm_height_m` above the book top
/// (z = 0) around `palm_xy`, fingers along +x, spread along y. The thumb's
/// curve is turned sideways so that it usually misses.
struct HandCurves {
  std::array<std::vector<Eigen::Vector3d>, kFingerCount> local_points;
  std::array<CurveView, kFingerCount> views;
};

inline void make_hand_curves(HandCurves& hand, std::mt19937& rng, std::size_t point_count, double palm_height_m,
                             const Eigen::Vector2d& palm_xy) {
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  const double kPi = 3.14159265358979323846;
  for (int f = 0; f < kFingerCount; ++f) {
    const bool thumb = f == 0;
    const double radius = (thumb ? 0.07 : 0.085) + 0.01 * jitter(rng);
    hand.local_points[f] = finger_arc(point_count, radius, 130.0 * kPi / 180.0, 0.35 + 0.05 * jitter(rng));
    Eigen::Isometry3d world_from_curve = Eigen::Isometry3d::Identity();
    world_from_curve.translation() =
        Eigen::Vector3d(palm_xy.x() - 0.06 + 0.01 * jitter(rng), palm_xy.y() - 0.045 + 0.025 * f + 0.005 * jitter(rng),
                        palm_height_m + (thumb ? 0.03 : 0.0) + 0.005 * jitter(rng));
    const double yaw = (thumb ? -1.2 : 0.05 * (f - 2)) + 0.05 * jitter(rng);
    const double roll = thumb ? 0.9 : 0.05 * jitter(rng);
    world_from_curve.linear() =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    hand.views[f].local_points = hand.local_points[f].data();
    hand.views[f].point_count = hand.local_points[f].size();
    hand.views[f].world_from_curve = world_from_curve;
  }
}

}  // namespace hx::scene::testing
