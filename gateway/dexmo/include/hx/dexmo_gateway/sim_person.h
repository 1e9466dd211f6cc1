// One simulated person wearing the glove on the platform
// (hx_dexmo_gateway --hand-from-platform, docs/frames.md): the cable
// gateway's simulated hand is the glove wearer's hand, and the wearer
// closes the fingers at the end of that hand's reach, as a person closes
// the hand on an object once it is there: once the hand has moved at least
// `reach_m` from where it was first seen and then stayed below
// `rest_speed_mps` for `rest_time_s`. The intent then holds (the fingers
// stay closed while the hand slides along the object), unless the person
// puts the object down: with `release_after_carry_m` > 0, once the closed
// hand has carried it that far from where it closed and then rested for
// `release_rest_time_s`, the wearer opens the hand, for good (the grasp and
// lift, docs/scene.md "Grasp"). DDS-free: the node
// feeds it hx/cable/{platform}/sim_truth (the sim clock, the hand's pose and velocity).
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace hx::dexmo_gateway {

struct ReachThenGraspConfig {
  double reach_m = 0.010;
  double rest_speed_mps = 0.005;
  double rest_time_s = 0.3;
  double release_after_carry_m = 0.0;  // 0: never opens
  double release_rest_time_s = 1.5;
};

class ReachThenGrasp {
 public:
  explicit ReachThenGrasp(const ReachThenGraspConfig& config = {}) : config_(config) {}

  /// One sample of the hand (platform frame, the sim clock). Returns closing().
  bool add(double sim_time_s, const Eigen::Vector3d& position_m, double speed_mps) {
    if (closing_) return carry(sim_time_s, position_m, speed_mps);
    if (opened_) return false;
    if (!seen_) {
      seen_ = true;
      start_ = position_m;
    }
    reach_m_ = std::max(reach_m_, (position_m - start_).norm());
    if (reach_m_ < config_.reach_m || !(speed_mps < config_.rest_speed_mps)) {
      rest_since_s_ = -1.0;
      return false;
    }
    if (rest_since_s_ < 0.0 || sim_time_s < rest_since_s_) rest_since_s_ = sim_time_s;
    closing_ = sim_time_s - rest_since_s_ >= config_.rest_time_s;
    if (closing_) {
      closed_at_ = position_m;
      rest_since_s_ = -1.0;
    }
    return closing_;
  }
  bool closing() const { return closing_; }
  /// The wearer has opened the hand after carrying (it stays open).
  bool opened() const { return opened_; }
  /// Whether the wearer still watches the hand (to close it, or to open it after a carry).
  bool watching() const { return !opened_ && (!closing_ || config_.release_after_carry_m > 0.0); }
  /// The farthest the hand has been from where it was first seen (m).
  double reach_m() const { return reach_m_; }
  /// The farthest the closed hand has carried from where it closed (m).
  double carry_m() const { return carry_m_; }

 private:
  /// Closed: opens once the hand has carried release_after_carry_m and rested.
  bool carry(double sim_time_s, const Eigen::Vector3d& position_m, double speed_mps) {
    if (config_.release_after_carry_m <= 0.0) return true;
    carry_m_ = std::max(carry_m_, (position_m - closed_at_).norm());
    if (carry_m_ < config_.release_after_carry_m || !(speed_mps < config_.rest_speed_mps)) {
      rest_since_s_ = -1.0;
      return true;
    }
    if (rest_since_s_ < 0.0 || sim_time_s < rest_since_s_) rest_since_s_ = sim_time_s;
    if (sim_time_s - rest_since_s_ < config_.release_rest_time_s) return true;
    closing_ = false;
    opened_ = true;
    return false;
  }

  ReachThenGraspConfig config_;
  bool seen_ = false;
  bool closing_ = false;
  bool opened_ = false;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d closed_at_ = Eigen::Vector3d::Zero();
  double carry_m_ = 0.0;
  double reach_m_ = 0.0;
  double rest_since_s_ = -1.0;
};

}  // namespace hx::dexmo_gateway
