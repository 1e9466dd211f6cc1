// Conversions between the IDL geometry types (hx::Vector3, hx::Quaternion,
// hx::Pose) and Eigen, shared by every node.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hx/common.h"

namespace hx {

inline Eigen::Vector3d to_eigen(const hx::Vector3& v) { return {v.x(), v.y(), v.z()}; }

inline Eigen::Quaterniond to_eigen(const hx::Quaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}

/// world_from_x as an Eigen transform (the orientation is normalised).
inline Eigen::Isometry3d to_isometry(const hx::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = to_eigen(p.orientation()).normalized().toRotationMatrix();
  t.translation() = to_eigen(p.position());
  return t;
}

inline void to_msg(const Eigen::Vector3d& in, hx::Vector3& out) {
  out.x(in.x());
  out.y(in.y());
  out.z(in.z());
}

inline void to_msg(const Eigen::Quaterniond& in, hx::Quaternion& out) {
  out.w(in.w());
  out.x(in.x());
  out.y(in.y());
  out.z(in.z());
}

inline void to_msg(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation, hx::Pose& out) {
  to_msg(position, out.position());
  to_msg(orientation, out.orientation());
}

inline void to_msg(const Eigen::Isometry3d& in, hx::Pose& out) {
  to_msg(in.translation(), Eigen::Quaterniond(in.linear()), out);
}

}  // namespace hx
