// Forward model F: glove parameters -> joint angles -> world transforms of
// every link and fingertip. Model/Data split: HandData is allocated once from
// the model; forward_kinematics() does not allocate.
#pragma once

#include "hx/hand/hand_model.h"

#include <array>
#include <vector>

namespace hx::hand {

/// Glove parameters, normalised as the Dexmo API reports them.
struct GloveParameters {
  std::array<double, kFingerCount> bend{};       ///< β, 0 extended .. 1 flexed (primary bar)
  std::array<double, kFingerCount> abduction{};  ///< 0..1 onto the joint range (thumb: CMC abduction)
  double thumb_cmc_flex = 0.0;                   ///< 0..1 onto the joint range
};

/// Workspace for one hand (Pinocchio-style Data).
struct HandData {
  explicit HandData(const HandModel& model);
  /// joint_angles_rad[f][j]: angle q of DH row j of finger f.
  std::array<std::vector<double>, kFingerCount> joint_angles_rad;
  /// world_from_link[f][k]: frame k of finger f; k = 0 is the base (after the
  /// fixed CMC transform), k = j + 1 the frame after DH row j; the last is
  /// the fingertip frame.
  std::array<std::vector<Eigen::Isometry3d>, kFingerCount> world_from_link;
  std::array<Eigen::Vector3d, kFingerCount> fingertip_world;
  /// World pose of each lookup curve's local frame (frame `first_driven`).
  std::array<Eigen::Isometry3d, kFingerCount> world_from_curve;
};

/// Joint angle of a sensed joint for the normalised reading s (clamped to 0..1).
double sensed_angle_rad(const DhJoint& joint, double normalised);
/// Joint angle of a driven joint for bend β (clamped to 0..1).
double driven_angle_rad(const DhJoint& joint, double bend);

/// Fills data.joint_angles_rad from the glove parameters.
void compute_joint_angles(const HandModel& model, const GloveParameters& glove, HandData& data);

/// F: joint angles and every link transform, world_from_wrist = pose of the
/// wrist frame (the palm pose) in the world.
void forward_kinematics(const HandModel& model, const Eigen::Isometry3d& world_from_wrist,
                        const GloveParameters& glove, HandData& data);

/// Fingertip of finger f in its curve frame (frame `first_driven`) for bend
/// β, independent of the sensed joints. No allocation.
Eigen::Vector3d fingertip_in_curve_frame(const HandModel& model, int finger, double bend);

/// Pose of each curve frame in the world (sensed DOFs + palm pose). No allocation.
void place_curves(const HandModel& model, const Eigen::Isometry3d& world_from_wrist,
                  const GloveParameters& glove,
                  std::array<Eigen::Isometry3d, kFingerCount>& world_from_curve);

/// Power-grasp radius: distance from the MCP (origin of the curve frame) to the
/// fingertip for the pose in `data` (after forward_kinematics).
double power_grasp_radius_m(const HandModel& model, const HandData& data, int finger);

}  // namespace hx::hand
