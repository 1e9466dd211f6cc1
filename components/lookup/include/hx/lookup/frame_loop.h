// The lookup service's bookkeeping between the frames it publishes and the
// hits that answer them (the node, components/lookup/node, only converts
// samples): the frames' rate limit, the recent frames by seq, and when a
// god object counts as in contact.
#pragma once

#include <algorithm>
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
/// 30 Hz the intervals are 30 or 40 ms, 33.3 ms on average. `rate_hz` <= 0:
/// no limit, every state is due (the lookup follows the glove's own rate).
class FrameSchedule {
 public:
  explicit FrameSchedule(double rate_hz, int64_t early_ns = 1'000'000)
      : period_ns_(rate_hz > 0.0 ? static_cast<int64_t>(1e9 / rate_hz) : 0), early_ns_(early_ns) {}
  /// True when a state arriving at `now_ns` should place frames.
  bool due(int64_t now_ns) {
    if (period_ns_ == 0) return true;
    if (next_ns_ != 0 && now_ns + early_ns_ < next_ns_) return false;
    next_ns_ = next_ns_ == 0 ? now_ns + period_ns_ : next_ns_ + period_ns_;
    if (next_ns_ <= now_ns) next_ns_ = now_ns + period_ns_;  // behind (a gap): restart from now
    return true;
  }
  /// 0: every state.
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

/// The platform pose for the glove, held still while the hand rests: the
/// effector estimate is forward kinematics of quantized string lengths, so
/// a hand at rest is placed a little differently each frame (counts
/// flipping), and the fingers the glove stops on a surface would follow
/// that noise. While each new pose stays within `band_m` / `band_rad` of
/// the mean of the poses since the hand came to rest, the mean of those of
/// the last `window_ns` (by the poses' stamps, at most kMaxWindow of them)
/// is used (translation: the mean; rotation: the normalized mean
/// quaternion); a pose outside the band (the hand moves: 0.3 m/s is 3 mm per
/// 100 Hz frame) starts again from itself, with no lag. The window is a
/// time, not a count of frames, so the same setting holds at any glove rate
/// (1 s: 30 poses at 30 Hz, 100 at 100 Hz). A slow drift within the band
/// lags by up to the band. band 0 or window_ns <= 0: every pose as it is.
/// No allocation.
class PoseRestFilter {
 public:
  static constexpr int kMaxWindow = 256;
  PoseRestFilter(double band_m = 0.0, double band_rad = 0.0, int64_t window_ns = 0)
      : band_m_(band_m), band_rad_(band_rad), window_ns_(window_ns) {}

  /// `pose` estimated at `stamp_ns` (stamps increase; an acquisition stamp,
  /// so a replay averages the same poses).
  Eigen::Isometry3d filter(const Eigen::Isometry3d& pose, int64_t stamp_ns) {
    const bool within = count_ > 0 && window_ns_ > 0 && band_m_ > 0.0 &&
                        (pose.translation() - mean_.translation()).norm() <= band_m_ &&
                        Eigen::AngleAxisd(pose.linear() * mean_.linear().transpose()).angle() <= band_rad_;
    if (!within) {
      count_ = 0;
      head_ = 0;
      ++restarts_;
    }
    ring_[static_cast<std::size_t>(head_)] = {pose, stamp_ns};
    head_ = (head_ + 1) % kMaxWindow;
    count_ = std::min(count_ + 1, kMaxWindow);
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    const Eigen::Quaterniond reference(pose.linear());
    int used = 0;
    for (; used < count_; ++used) {  // newest first, back to the window's start
      const Stamped& p = ring_[static_cast<std::size_t>((head_ - 1 - used + kMaxWindow) % kMaxWindow)];
      if (used > 0 && p.stamp_ns <= stamp_ns - window_ns_) break;
      t += p.pose.translation();
      Eigen::Quaterniond r(p.pose.linear());
      if (r.dot(reference) < 0.0) r.coeffs() = -r.coeffs();  // one hemisphere
      q += r.coeffs();
    }
    averaged_ = used;
    mean_ = Eigen::Isometry3d::Identity();
    mean_.translation() = t / static_cast<double>(used);
    mean_.linear() = Eigen::Quaterniond(q / q.norm()).toRotationMatrix();
    return mean_;
  }
  /// Starts again from the next pose (the hand was placed otherwise meanwhile).
  void reset() {
    count_ = 0;
    head_ = 0;
  }
  /// Poses averaged in the last output (1: the pose as it was).
  int averaged() const { return averaged_; }
  /// Times a pose outside the band started the average again.
  uint64_t restarts() const { return restarts_; }

 private:
  struct Stamped {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    int64_t stamp_ns = 0;
  };
  double band_m_;
  double band_rad_;
  int64_t window_ns_;
  std::array<Stamped, kMaxWindow> ring_{};
  int head_ = 0;
  int count_ = 0;  // poses since the hand came to rest (at most kMaxWindow)
  int averaged_ = 0;
  uint64_t restarts_ = 0;
  Eigen::Isometry3d mean_ = Eigen::Isometry3d::Identity();
};

/// A frame as published: what a hit echoing its seq is interpreted against.
struct PublishedFrame {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  uint64_t glove_state_seq = 0;
  CurveFrames world_from_curve;
  std::array<Eigen::Vector3d, hand::kFingerCount> fingertip_world;
  int64_t effector_stamp_ns = 0;  ///< the estimate that placed the hand (0: fixed_hand_pose)
  int64_t answer_deadline_ns = 0;  ///< no hits for it by then (monotonic): a safe command answers it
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
