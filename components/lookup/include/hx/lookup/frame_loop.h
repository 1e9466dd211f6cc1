// The lookup service's bookkeeping between the frames it publishes and the
// hits that answer them (the node, components/lookup/node, only converts
// samples): the frames' rate limit, the recent frames by seq, and when a
// god object counts as in contact.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hx/hand/hand_model.h"
#include "hx/lookup/world_query.h"

namespace hx::lookup {

/// A rate limit on a schedule, not a poll: frames are placed from the glove
/// states as they arrive, at most at `rate_hz` on average. A state is taken
/// when the schedule is due (within `early_ns`); the schedule then advances
/// by one period, or restarts from now after a gap. From 100 Hz states at
/// 30 Hz the intervals are 30 or 40 ms, 33.3 ms on average.
class FrameSchedule {
 public:
  explicit FrameSchedule(double rate_hz, int64_t early_ns = 1'000'000)
      : period_ns_(static_cast<int64_t>(1e9 / rate_hz)), early_ns_(early_ns) {}
  /// True when a state arriving at `now_ns` should place frames.
  bool due(int64_t now_ns) {
    if (next_ns_ != 0 && now_ns + early_ns_ < next_ns_) return false;
    next_ns_ = next_ns_ == 0 ? now_ns + period_ns_ : next_ns_ + period_ns_;
    if (next_ns_ <= now_ns) next_ns_ = now_ns + period_ns_;  // behind (a gap): restart from now
    return true;
  }
  int64_t period_ns() const { return period_ns_; }

 private:
  int64_t period_ns_;
  int64_t early_ns_;
  int64_t next_ns_ = 0;
};

/// `parent_from_child` `dt_s` later, moving at a constant linear velocity
/// `v` (of the child's origin) and angular velocity `w` (rad/s), both in the
/// parent's frame: p + v dt, exp([w] dt) R. The lookup predicts the
/// platform's effector pose to when its glove command is in effect
/// (pose_prediction_ms, docs/frames.md).
inline Eigen::Isometry3d predict_pose(const Eigen::Isometry3d& parent_from_child, const Eigen::Vector3d& v,
                                      const Eigen::Vector3d& w, double dt_s) {
  Eigen::Isometry3d out = parent_from_child;
  out.translation() += v * dt_s;
  const double angle = w.norm() * dt_s;
  if (angle != 0.0) out.linear() = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * parent_from_child.linear();
  return out;
}

/// A velocity with its noise taken out, smoothly: v |v|^2 / (|v|^2 + noise^2).
/// Above a few times `noise` it is v; at rest, where the estimate's
/// velocity is quantization noise, it is next to nothing (prediction would
/// carry that noise into the pose).
inline Eigen::Vector3d beyond_noise(const Eigen::Vector3d& v, double noise) {
  const double s2 = v.squaredNorm();
  return s2 + noise * noise > 0.0 ? Eigen::Vector3d(v * (s2 / (s2 + noise * noise))) : v;
}

/// A frame as published: what a hit echoing its seq is interpreted against.
struct PublishedFrame {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  uint64_t glove_state_seq = 0;
  CurveFrames world_from_curve;
  std::array<Eigen::Vector3d, hand::kFingerCount> fingertip_world;
  int64_t effector_stamp_ns = 0;  ///< the estimate that placed the hand (0: fixed_hand_pose)
};

/// The last 32 frames by seq (no allocation).
class FrameHistory {
 public:
  void add(const PublishedFrame& frame) { frames_[frame.seq % frames_.size()] = frame; }
  /// The frame `seq`, or nullptr when it is older than the history or unknown.
  const PublishedFrame* find(uint64_t seq) const {
    const PublishedFrame& f = frames_[seq % frames_.size()];
    return f.seq == seq && seq != 0 ? &f : nullptr;
  }

 private:
  std::array<PublishedFrame, 32> frames_{};
};

/// A god object is in contact when a surface holds it back from the
/// fingertip it follows by more than 0.1 mm (in free space a proxy
/// coincides with its fingertip).
inline constexpr double kGodObjectHeldBackM = 1e-4;
inline bool god_object_in_contact(const Eigen::Vector3d& proxy_world, const Eigen::Vector3d& fingertip_world) {
  return (proxy_world - fingertip_world).norm() > kGodObjectHeldBackM;
}

}  // namespace hx::lookup
