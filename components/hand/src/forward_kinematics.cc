#include "hx/hand/forward_kinematics.h"

#include <algorithm>

namespace hx::hand {

namespace {

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

double sensed_reading(const GloveParameters& glove, int finger, const DhJoint& joint) {
  return joint.sensed_input == SensedInput::thumb_cmc_flex ? glove.thumb_cmc_flex
                                                           : glove.abduction[static_cast<std::size_t>(finger)];
}

// wrist_from_link in the right-hand (model) frame.
Eigen::Isometry3d right_wrist_from_curve(const HandModel& model, int f, const GloveParameters& glove) {
  const FingerModel& finger = model.finger(f);
  Eigen::Isometry3d t = finger.wrist_from_base;
  for (int j = 0; j < finger.first_driven; ++j) {
    const DhJoint& joint = finger.joints[static_cast<std::size_t>(j)];
    t = t * dh_transform(joint, sensed_angle_rad(joint, sensed_reading(glove, f, joint)));
  }
  return t;
}

}  // namespace

HandData::HandData(const HandModel& model) {
  for (int f = 0; f < kFingerCount; ++f) {
    const std::size_t n = model.finger(f).joints.size();
    joint_angles_rad[static_cast<std::size_t>(f)].assign(n, 0.0);
    world_from_link[static_cast<std::size_t>(f)].assign(n + 1, Eigen::Isometry3d::Identity());
    fingertip_world[static_cast<std::size_t>(f)].setZero();
    world_from_curve[static_cast<std::size_t>(f)].setIdentity();
  }
}

double sensed_angle_rad(const DhJoint& joint, double normalised) {
  return joint.min_rad + clamp01(normalised) * (joint.max_rad - joint.min_rad);
}

double driven_angle_rad(const DhJoint& joint, double bend) {
  return joint.angle_at_bend0_rad + clamp01(bend) * (joint.angle_at_bend1_rad - joint.angle_at_bend0_rad);
}

void compute_joint_angles(const HandModel& model, const GloveParameters& glove, HandData& data) {
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerModel& finger = model.finger(f);
    std::vector<double>& q = data.joint_angles_rad[static_cast<std::size_t>(f)];
    for (std::size_t j = 0; j < finger.joints.size(); ++j) {
      const DhJoint& joint = finger.joints[j];
      q[j] = joint.driven ? driven_angle_rad(joint, glove.bend[static_cast<std::size_t>(f)])
                          : sensed_angle_rad(joint, sensed_reading(glove, f, joint));
    }
  }
}

void forward_kinematics(const HandModel& model, const Eigen::Isometry3d& world_from_wrist,
                        const GloveParameters& glove, HandData& data) {
  compute_joint_angles(model, glove, data);
  const bool left = model.side() == Side::left;
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerModel& finger = model.finger(f);
    const auto fs = static_cast<std::size_t>(f);
    std::vector<Eigen::Isometry3d>& links = data.world_from_link[fs];
    Eigen::Isometry3d wrist_from_link = finger.wrist_from_base;  // right-hand frame
    links[0] = world_from_wrist * (left ? mirror_x(wrist_from_link) : wrist_from_link);
    for (std::size_t j = 0; j < finger.joints.size(); ++j) {
      wrist_from_link = wrist_from_link * dh_transform(finger.joints[j], data.joint_angles_rad[fs][j]);
      links[j + 1] = world_from_wrist * (left ? mirror_x(wrist_from_link) : wrist_from_link);
    }
    data.fingertip_world[fs] = links.back().translation();
    data.world_from_curve[fs] = links[static_cast<std::size_t>(finger.first_driven)];
  }
}

Eigen::Vector3d fingertip_in_curve_frame(const HandModel& model, int f, double bend) {
  const FingerModel& finger = model.finger(f);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t j = static_cast<std::size_t>(finger.first_driven); j < finger.joints.size(); ++j) {
    t = t * dh_transform(finger.joints[j], driven_angle_rad(finger.joints[j], bend));
  }
  Eigen::Vector3d p = t.translation();
  if (model.side() == Side::left) p.x() = -p.x();
  return p;
}

void place_curves(const HandModel& model, const Eigen::Isometry3d& world_from_wrist,
                  const GloveParameters& glove,
                  std::array<Eigen::Isometry3d, kFingerCount>& world_from_curve) {
  const bool left = model.side() == Side::left;
  for (int f = 0; f < kFingerCount; ++f) {
    const Eigen::Isometry3d t = right_wrist_from_curve(model, f, glove);
    world_from_curve[static_cast<std::size_t>(f)] = world_from_wrist * (left ? mirror_x(t) : t);
  }
}

double power_grasp_radius_m(const HandModel& model, const HandData& data, int f) {
  const auto fs = static_cast<std::size_t>(f);
  return (data.fingertip_world[fs] -
          data.world_from_link[fs][static_cast<std::size_t>(model.finger(f).first_driven)].translation())
      .norm();
}

}  // namespace hx::hand
