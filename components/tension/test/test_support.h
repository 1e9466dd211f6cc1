// Shared helpers of the hx_tension tests and benchmarks: the platform file
// and random effector poses in the hand workspace (fixed seeds).
#pragma once

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "hx/tension/geometry.h"

namespace hx::tension::testing {

inline std::string source_dir() {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  return dir ? std::string(dir) : std::string(HX_TENSION_SOURCE_DIR);
}

inline std::string platform_file() { return source_dir() + "/config/cable/platform.yaml"; }

inline Geometry platform_geometry() { return load_geometry_file(platform_file()); }

/// Workspace of the randomized tests: centre within +-position_half_range_m
/// of the frame centre on each axis, rotation by up to max_angle_rad about a
/// uniformly random axis, radius uniform in the grasp range.
struct PoseSampler {
  double position_half_range_m = 0.2;
  double max_angle_rad = 30.0 * M_PI / 180.0;

  EffectorPose operator()(const Geometry& geometry, std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> fraction(0.0, 1.0);
    EffectorPose pose;
    pose.position_m = position_half_range_m * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
    while (axis.norm() < 1e-3) axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(max_angle_rad * fraction(rng), axis.normalized()));
    pose.grasp_radius_m = geometry.grasp_radius_min_m +
                          fraction(rng) * (geometry.grasp_radius_max_m - geometry.grasp_radius_min_m);
    return pose;
  }
};

/// Rotation angle between two orientations (rad).
inline double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.inverse() * b).angle();
}

}  // namespace hx::tension::testing
