// Biovision hierarchy (BVH) motion-capture clips: parser and forward
// kinematics. Used as the simulated user's hand trajectory (CMU clip
// /usr/share/assimp/models/BVH/01_01.bvh, Debian assimp-testmodels).
//
// Format: "HIERARCHY" then a tree of ROOT/JOINT/End Site blocks, each with
// OFFSET x y z and (not End Site) CHANNELS n <names>; then "MOTION",
// "Frames: N", "Frame Time: dt" and N lines of channel values in the order
// the channels were declared (depth first). Angles are in degrees.
//
// Conventions (the de facto BVH convention, as assimp and Blender read it):
// a joint's local transform is translate(OFFSET + position channels) times the
// rotations in the order listed, each about the joint's own (intrinsic) axis:
// "Zrotation Yrotation Xrotation" means R = Rz * Ry * Rx. The world transform
// is parent_world * local.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hx::cable_gateway {

enum class BvhChannel { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

struct BvhJoint {
  std::string name;       // "End Site" blocks are named "<parent>_end"
  int parent = -1;        // index into BvhClip::joints, -1 for the root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // file units
  std::vector<BvhChannel> channels;
  int first_channel = 0;  // index of channels[0] within a motion frame
  bool is_end_site = false;
};

/// A parsed clip: skeleton plus frame_count x channel_count values.
struct BvhClip {
  std::vector<BvhJoint> joints;  // parents precede children
  int channel_count = 0;
  int frame_count = 0;
  double frame_time_s = 0.0;
  std::vector<double> motion;    // row-major, frame by frame

  double duration_s() const { return frame_count * frame_time_s; }
  /// Index of the joint named `name`, -1 when absent.
  int find_joint(const std::string& name) const;
  const double* frame(int index) const { return motion.data() + static_cast<std::size_t>(index) * channel_count; }
};

/// Parses BVH text; `name` stands for the file in messages. Throws
/// std::runtime_error "name:line: message" on any syntax error, an unknown
/// channel, a wrong number of values in a frame, or a non-finite value.
BvhClip parse_bvh(const std::string& text, const std::string& name);
/// Reads and parses a file (error "path: cannot open" when unreadable).
BvhClip load_bvh_file(const std::string& path);

/// world_from_joint of every joint at `frame` (file units). `world_from_joint`
/// must have joints.size() entries (no allocation).
void forward_kinematics(const BvhClip& clip, int frame, std::vector<Eigen::Isometry3d>& world_from_joint);
/// The local rotation a joint's rotation channels give for one frame.
Eigen::Matrix3d channel_rotation(const BvhJoint& joint, const double* frame_values);

}  // namespace hx::cable_gateway
