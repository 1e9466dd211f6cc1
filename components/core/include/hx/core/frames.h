// The lab's frame tree (docs/frames.md): the static transforms between named
// frames, from one owner (hx_frames, config/frames.yaml) on the latched topic
// hx/frames/static, applied the same way by every consumer.
//
// A branch per device (docs/frames.md), named after it:
//
//   world          the scene's frame, z up (meshes, curve hits, god objects)
//   platform_<p>   platform p's frame, origin at its centre; its effector's
//                  pose (EffectorState.platform_from_effector) is in it
//   effector_<p>   platform p's effector, moving (platform_from_effector)
//   palm_<g>       glove g's hand model root (the wrist frame of
//                  hand/right.yaml), mounted on an effector
//
//   hx::FrameTree tree = hx::load_frame_tree_file("config/frames.yaml");
//   Eigen::Isometry3d world_from_platform = tree.get(hx::frames::kWorld, hx::frames::platform({}));  // platform_a
//
// A transform is named target_from_source: it maps a point given in the
// source frame to the same point in the target frame.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "hx/core/config.h"
#include "hx/core/topic_registry.h"

namespace hx {

namespace frames {
inline constexpr const char* kWorld = "world";
/// The frames of the devices `d` names: platform_a, effector_a, palm_right.
inline std::string platform(const DeviceNames& d) { return "platform_" + d.platform; }
inline std::string effector(const DeviceNames& d) { return "effector_" + d.platform; }
inline std::string palm(const DeviceNames& d) { return "palm_" + d.glove; }
}  // namespace frames

struct FrameLink {
  std::string parent;
  std::string child;
  Eigen::Isometry3d parent_from_child = Eigen::Isometry3d::Identity();
};

class FrameTree {
 public:
  /// Adds parent_from_child. Throws std::invalid_argument naming the pair when
  /// a name is empty or longer than 31 characters, a value is not finite, the
  /// rotation is not a rotation, the child has a parent already, or the pair
  /// would close a cycle.
  void add(const std::string& parent, const std::string& child, const Eigen::Isometry3d& parent_from_child);
  /// target_from_source, composed along the tree; nullopt when the two frames
  /// are not connected (or either is unknown).
  std::optional<Eigen::Isometry3d> find(const std::string& target, const std::string& source) const;
  /// As find(); throws std::runtime_error naming both frames when not connected.
  Eigen::Isometry3d get(const std::string& target, const std::string& source) const;
  bool has(const std::string& frame) const;
  bool empty() const { return transforms_.empty(); }
  const std::vector<FrameLink>& transforms() const { return transforms_; }
  /// Every frame: the roots first, then each child after its parent.
  std::vector<std::string> frames() const;

 private:
  /// root_from_frame and the root's name.
  std::optional<std::pair<std::string, Eigen::Isometry3d>> to_root(const std::string& frame) const;
  std::vector<FrameLink> transforms_;
};

/// roll, pitch, yaw (deg) of a rotation, R = Rz(yaw) Ry(pitch) Rx(roll), as
/// config files give them (pitch in [-90, 90]).
Eigen::Vector3d rpy_deg(const Eigen::Matrix3d& r);

/// A pose in configuration: {position: [x, y, z] (m), rpy_deg: [roll, pitch,
/// yaw]} (rotation Rz(yaw) Ry(pitch) Rx(roll); rpy_deg optional).
Eigen::Isometry3d load_pose(const ConfigNode& node);
/// config/frames.yaml: `transforms:` a list of {parent, child, position,
/// rpy_deg}. Throws ConfigError naming the file, the line and the value.
FrameTree load_frame_tree(const ConfigNode& root);
FrameTree load_frame_tree_file(const std::string& path);

}  // namespace hx
