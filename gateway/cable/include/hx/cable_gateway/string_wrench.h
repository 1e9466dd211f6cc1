// The wrench that the 8 string tensions apply to the effector (paper eqs.
// 3-5): net force, moment about the effector centre P and grasp force.
#pragma once

#include <Eigen/Core>

#include "hx/tension/geometry.h"

namespace hx::cable_gateway {

struct StringWrench {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_nm = Eigen::Vector3d::Zero();  // about P, world axes
  /// Generalised force on the grasp radius r: sum t_i u_i . dP_i/dr, with
  /// dP_i/dr = (P_i - P) / r. Positive opens the hand (strings pull the
  /// attachment points outward); the fingers close against it.
  double grasp_force_n = 0.0;
};

/// K t with hx_tension's 7x8 structure matrix: u_i = (A_i - P_i) / l_i,
/// f = sum t_i u_i, m = sum (P_i - P) x t_i u_i, g = sum t_i u_i . (P_i - P) / r.
StringWrench string_wrench(const tension::Geometry& geometry, const tension::EffectorPose& pose,
                           const tension::StringArray& tensions_n);

}  // namespace hx::cable_gateway
