// Structure matrix of the 8-string platform (paper sec. 2.2, eq. 3-5).
//
// The wrench the strings apply to the effector is K t, with t the eight
// string tensions (N) and u_i = (A_i - P_i) / l_i the unit vector from the
// attachment point towards the frame anchor:
//   force rows   (0..2): u_i                       (eq. 3)
//   moment rows  (3..5): (P_i - P) x u_i           (eq. 4, moment about the
//                                                   effector centre P, world axes)
//   grasp row    (6):    u_i . e_i                 (eq. 5)
// where e_i is the unit vector from P to P_i (the outward radial direction of
// the circle at the attachment point of string i).
//
// Grasp row. Eq. 5 of the paper is garbled in the seed's text extraction; what
// survives is a sum over the strings of t_i / l_i times the component of
// P_iA_i that turns the finger mechanism (a cross product with the local
// attachment geometry). In this library's model the grasp DOF is the circle
// radius r, and by virtual work the generalised force conjugate to r is
//   g = sum_i t_i u_i . dP_i/dr = sum_i t_i u_i . e_i,
// i.e. the sum of the radial (outward, opening) components of the string
// forces at the attachment points. This makes the 7x8 matrix exactly minus
// the transpose of the length Jacobian used by the forward kinematics
// (dl/d(p, theta, r) = -K7^T), which the tests check by finite differences.
// g > 0 opens the hand (resists grasping); while every string pulls away from
// the circle, g >= Tmin * sum_i K(6, i) > 0 is unavoidable.
#pragma once

#include <Eigen/Core>

#include "hx/tension/geometry.h"

namespace hx::tension {

using StructureMatrix6 = Eigen::Matrix<double, 6, kStringCount>;
using StructureMatrix7 = Eigen::Matrix<double, 7, kStringCount>;
/// (force_n[3], moment_nm[3]) on the effector, world axes, moment about P.
using Wrench6 = Eigen::Matrix<double, 6, 1>;
/// (force_n[3], moment_nm[3], grasp_force_n).
using Wrench7 = Eigen::Matrix<double, 7, 1>;
using Tensions = Eigen::Matrix<double, kStringCount, 1>;
/// d(lengths)/d(position_m[3], world rotation increment_rad[3], grasp_radius_m).
using LengthJacobian = Eigen::Matrix<double, kStringCount, 7>;

/// 7x8 matrix with the grasp row (eq. 3-5).
StructureMatrix7 structure_matrix_with_grasp(const Geometry& geometry, const EffectorPose& pose);
/// 6x8 matrix without the grasp row (effector blocked at a fixed radius).
StructureMatrix6 structure_matrix(const Geometry& geometry, const EffectorPose& pose);
/// Jacobian of string_lengths() w.r.t. (position, rotation increment applied
/// on the world side: R <- exp([dtheta]x) R, radius). Equals -K7^T.
LengthJacobian length_jacobian(const Geometry& geometry, const EffectorPose& pose);

}  // namespace hx::tension
