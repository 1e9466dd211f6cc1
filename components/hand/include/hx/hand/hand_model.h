// Kinematic hand model in Denavit–Hartenberg parameters from the wrist.
//
// Frames (right hand): wrist frame x toward the ulnar side (little finger),
// y distal (toward the fingertips), z dorsal (back of the hand). A left hand
// is the right hand reflected by a scale of -1 in x (mirrored()).
//
// Each finger is a fixed transform wrist_from_base (the carpometacarpal
// projection to the MCP, or to the thumb CMC) followed by DH rows
//   frame_{j+1} = frame_j * Rz(theta_offset + q_j) * Tz(d) * Tx(a) * Rx(alpha)
// where q_j is the joint angle. A joint is either sensed (set from a glove
// sensor: MCP abduction, thumb CMC flex/abduction) or driven (a linear
// function of the finger's bend β in [0, 1], the primary-bar rotation).
// The origin of the last frame is the fingertip.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hx {
class ConfigNode;
}

namespace hx::hand {

constexpr int kFingerCount = 5;
enum Finger : int { kThumb = 0, kIndex = 1, kMiddle = 2, kRing = 3, kLittle = 4 };
/// "thumb", "index", "middle", "ring", "little".
const char* finger_name(int finger);

enum class Side { right, left };

/// Which glove sensor sets a sensed joint (normalised 0..1 onto its range).
enum class SensedInput { abduction, thumb_cmc_flex };

struct DhJoint {
  std::string name;
  double a_m = 0.0;
  double alpha_rad = 0.0;
  double d_m = 0.0;
  double theta_offset_rad = 0.0;
  double min_rad = 0.0;  ///< anatomical range (checked at load)
  double max_rad = 0.0;
  bool driven = false;
  SensedInput sensed_input = SensedInput::abduction;  ///< when !driven
  double angle_at_bend0_rad = 0.0;                     ///< when driven: q(β) = q0 + β (q1 - q0)
  double angle_at_bend1_rad = 0.0;
};

struct FingerModel {
  std::string name;
  Eigen::Isometry3d wrist_from_base = Eigen::Isometry3d::Identity();
  std::vector<DhJoint> joints;
  /// Index of the first driven joint: frame `first_driven` (the frame after
  /// the sensed joints, the parent of the first actuated joint) is the frame
  /// the lookup curve is stored in.
  int first_driven = 0;
};

/// Immutable hand model. Build it with load_hand_model() or the constructor
/// (which validates and throws std::invalid_argument on a broken model).
class HandModel {
 public:
  HandModel(Side side, double hand_length_m, std::array<FingerModel, kFingerCount> fingers);

  Side side() const { return side_; }
  double hand_length_m() const { return hand_length_m_; }
  const FingerModel& finger(int f) const { return fingers_[static_cast<std::size_t>(f)]; }
  /// A hash of every parameter (changes whenever the model changes).
  std::uint64_t hash() const { return hash_; }
  /// MCP-to-fingertip length with every driven joint at zero (sum of the
  /// driven rows' a; for the thumb MCP-to-tip).
  double finger_length_m(int f) const;

 private:
  Side side_;
  double hand_length_m_;
  std::array<FingerModel, kFingerCount> fingers_;
  std::uint64_t hash_ = 0;
};

/// Parses a hand model (config/hand/right.yaml layout). Errors name file:line.
HandModel load_hand_model(const ConfigNode& root);
HandModel load_hand_model_file(const std::string& path);

/// The same hand reflected by -1 in x (right <-> left). Joint angles are
/// unchanged; every position and frame is mirrored by the kinematics.
HandModel mirrored(const HandModel& model);

/// S T S with S = diag(-1, 1, 1): the reflection of a rigid transform
/// (still a proper rigid transform, det R = +1).
Eigen::Isometry3d mirror_x(const Eigen::Isometry3d& transform);

/// One DH row: Rz(theta) Tz(d) Tx(a) Rx(alpha).
Eigen::Isometry3d dh_transform(const DhJoint& joint, double q_rad);

}  // namespace hx::hand
