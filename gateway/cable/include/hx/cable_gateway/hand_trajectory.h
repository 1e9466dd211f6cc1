// Reference trajectories of the simulated user's hand (what the user "wants"
// to do; the hand impedance in the sim driver tracks them against the
// strings). Scripted trajectories are for tests; BvhHandTrajectory replays
// real motion capture.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hx/cable_gateway/bvh.h"
#include "hx/core/config.h"
#include "hx/tension/geometry.h"

namespace hx::cable_gateway {

/// One sample of the user's intent: world_from_effector reference, grasp
/// radius reference and an extra force the user pushes with (feed-forward,
/// e.g. pressing into a wall), all in world.
struct HandTarget {
  tension::EffectorPose pose;
  Eigen::Vector3d push_force_n = Eigen::Vector3d::Zero();
};

class HandTrajectory {
 public:
  virtual ~HandTrajectory() = default;
  /// Reference at time t_s >= 0 (seconds since the simulation start). Must
  /// not allocate.
  virtual HandTarget sample(double t_s) const = 0;
};

/// Holds one pose.
class ConstantHandTrajectory final : public HandTrajectory {
 public:
  explicit ConstantHandTrajectory(const tension::EffectorPose& pose) : pose_(pose) {}
  HandTarget sample(double t_s) const override;

 private:
  tension::EffectorPose pose_;
};

/// Straight line from `start` with constant `velocity_mps`, for at most
/// `duration_s` (then holds the end point).
class LineHandTrajectory final : public HandTrajectory {
 public:
  LineHandTrajectory(const tension::EffectorPose& start, const Eigen::Vector3d& velocity_mps, double duration_s)
      : start_(start), velocity_mps_(velocity_mps), duration_s_(duration_s) {}
  HandTarget sample(double t_s) const override;

 private:
  tension::EffectorPose start_;
  Eigen::Vector3d velocity_mps_;
  double duration_s_;
};

/// centre + amplitude * sin(2 pi f t): peak speed 2 pi f |amplitude|.
class SinusoidHandTrajectory final : public HandTrajectory {
 public:
  SinusoidHandTrajectory(const tension::EffectorPose& centre, const Eigen::Vector3d& amplitude_m, double frequency_hz)
      : centre_(centre), amplitude_m_(amplitude_m), frequency_hz_(frequency_hz) {}
  HandTarget sample(double t_s) const override;

 private:
  tension::EffectorPose centre_;
  Eigen::Vector3d amplitude_m_;
  double frequency_hz_;
};

/// Moves along +x from `start` at `speed_mps` to x = wall_x_m + overshoot_m
/// (the reference goes past the wall, as a user's intent does) and, once the
/// reference passes wall_x_m, additionally pushes along +x with push_force_n
/// (ramped over 50 ms).
class WallPushHandTrajectory final : public HandTrajectory {
 public:
  WallPushHandTrajectory(const tension::EffectorPose& start, double wall_x_m, double speed_mps, double push_force_n,
                         double overshoot_m = 0.02)
      : start_(start), wall_x_m_(wall_x_m), speed_mps_(speed_mps), push_force_n_(push_force_n),
        overshoot_m_(overshoot_m) {}
  HandTarget sample(double t_s) const override;

 private:
  tension::EffectorPose start_;
  double wall_x_m_, speed_mps_, push_force_n_, overshoot_m_;
};

/// Holds the pose and closes the grasp radius from `pose.grasp_radius_m` to
/// `closed_radius_m` at `rate_mps`, starting at `start_s`. Optionally (grasp
/// and move) the position then travels by `move_m` in a straight line at
/// `move_speed_mps`, starting at `move_start_s`, and holds the end point.
class GraspClosingHandTrajectory final : public HandTrajectory {
 public:
  GraspClosingHandTrajectory(const tension::EffectorPose& pose, double closed_radius_m, double rate_mps,
                             double start_s = 0.0, const Eigen::Vector3d& move_m = Eigen::Vector3d::Zero(),
                             double move_speed_mps = 0.0, double move_start_s = 0.0)
      : pose_(pose), closed_radius_m_(closed_radius_m), rate_mps_(rate_mps), start_s_(start_s), move_m_(move_m),
        move_speed_mps_(move_speed_mps), move_start_s_(move_start_s) {}
  HandTarget sample(double t_s) const override;

 private:
  tension::EffectorPose pose_;
  double closed_radius_m_, rate_mps_, start_s_;
  Eigen::Vector3d move_m_;
  double move_speed_mps_, move_start_s_;
};

/// Straight lines between timed positions (`waypoints`: [{t_s, position_m}],
/// t_s increasing), held before the first and after the last; the grasp
/// radius constant. A scripted reach, carry and rest (the grasp and lift:
/// config/cable/trajectories/grasp_lift.yaml).
class WaypointHandTrajectory final : public HandTrajectory {
 public:
  struct Waypoint {
    double t_s = 0.0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  };
  /// Throws std::invalid_argument for no waypoint or times that do not increase.
  WaypointHandTrajectory(const tension::EffectorPose& pose, std::vector<Waypoint> waypoints);
  HandTarget sample(double t_s) const override;

 private:
  tension::EffectorPose pose_;
  std::vector<Waypoint> waypoints_;
};

/// How a BVH joint's motion is mapped into the platform workspace.
struct BvhMapping {
  std::string joint_name = "RightHand";
  /// Frames before this one are dropped: the CMU (cgspeed) clips start with
  /// one T-pose reference frame that is not part of the motion (01_01: the
  /// right hand jumps 0.66 m between frames 0 and 1).
  int first_frame = 1;
  /// Metres per file unit. CMU clips (cgspeed conversion) use the ASF length
  /// unit 1/0.45 inch = 0.05644 m (the hips stand 17.9 units = 1.01 m high).
  double metres_per_unit = 0.0254 / 0.45;
  /// Workspace point the clip's mean hand position is moved to.
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  /// If the (centred) motion leaves |p_k - centre_k| <= fit_half_extent_m_k,
  /// it is scaled down uniformly until it fits (never scaled up).
  Eigen::Vector3d fit_half_extent_m = Eigen::Vector3d::Constant(0.2);
  /// The hand's rotation relative to its first frame is scaled by this
  /// (0: keep the effector level, 1: full mocap rotation).
  double rotation_scale = 0.5;
  double grasp_radius_m = 0.085;
  /// Centred moving average over this many frames (odd; 1 = none) of the
  /// mapped positions: optical mocap jitter otherwise gives the simulated
  /// hand 30 m/s^2 accelerations at walking speed.
  int smoothing_frames = 9;
};

/// Replays one joint of a BVH clip, looped. The joint's pose is taken in
/// the root (Hips) frame, so that locomotion and turning of the actor are
/// removed and the hand moves as for a user standing in the frame; BVH is
/// Y up, the platform z up: platform = (x, -z, y) of the file (a rotation
/// of +90 deg about x, right-handed). Positions are smoothed (see
/// BvhMapping::smoothing_frames) and interpolated with Catmull-Rom splines
/// (continuous velocity), orientations with slerp. The clip is looped back and forth (forward,
/// then backward), so that the reference never jumps at the loop point.
/// All frames are precomputed at construction.
class BvhHandTrajectory final : public HandTrajectory {
 public:
  /// Throws std::runtime_error when the joint is missing or fewer than two
  /// frames remain after first_frame.
  BvhHandTrajectory(const BvhClip& clip, const BvhMapping& mapping);
  HandTarget sample(double t_s) const override;

  int frame_count() const { return static_cast<int>(position_m_.size()); }
  double frame_time_s() const { return frame_time_s_; }
  /// One pass through the kept frames (the back-and-forth loop is twice this).
  double duration_s() const { return frame_time_s_ * (frame_count() - 1); }
  /// Uniform scale applied after metres_per_unit to fit (<= 1).
  double fit_scale() const { return fit_scale_; }
  const Eigen::Vector3d& frame_position_m(int frame) const { return position_m_[frame]; }
  const Eigen::Quaterniond& frame_orientation(int frame) const { return orientation_[frame]; }
  /// Largest speed between consecutive frames after mapping (m/s).
  double max_speed_mps() const;

 private:
  std::vector<Eigen::Vector3d> position_m_;
  std::vector<Eigen::Quaterniond> orientation_;
  double frame_time_s_ = 0.0;
  double fit_scale_ = 1.0;
  double grasp_radius_m_ = 0.0;
};

/// Reads a `trajectory` section: {type: constant|sinusoid|bvh, ...}; see
/// config/cable/gateway.yaml. A relative BVH path is the file's that holds
/// the section (hx::resolve_relative_to). Throws hx::ConfigError naming file:line.
std::unique_ptr<HandTrajectory> load_hand_trajectory(const hx::ConfigNode& node);

}  // namespace hx::cable_gateway
