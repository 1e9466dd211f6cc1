#include "hx/tension/structure_matrix.h"

namespace hx::tension {

StructureMatrix7 structure_matrix_with_grasp(const Geometry& geometry, const EffectorPose& pose) {
  const auto points = attachment_points(geometry, pose);
  const Eigen::Matrix3d world_from_effector = pose.orientation.normalized().toRotationMatrix();
  StructureMatrix7 k;
  for (int i = 0; i < kStringCount; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const Eigen::Vector3d lever = points[s] - pose.position_m;  // P_i - P = r e_i
    const Eigen::Vector3d to_anchor = geometry.frame_anchor[s] - points[s];
    const Eigen::Vector3d u = to_anchor / to_anchor.norm();
    const Eigen::Vector3d radial_direction = world_from_effector * attachment_direction_in_effector(i);
    k.block<3, 1>(0, i) = u;
    k.block<3, 1>(3, i) = lever.cross(u);
    k(6, i) = u.dot(radial_direction);
  }
  return k;
}

StructureMatrix6 structure_matrix(const Geometry& geometry, const EffectorPose& pose) {
  return structure_matrix_with_grasp(geometry, pose).topRows<6>();
}

LengthJacobian length_jacobian(const Geometry& geometry, const EffectorPose& pose) {
  return -structure_matrix_with_grasp(geometry, pose).transpose();
}

}  // namespace hx::tension
