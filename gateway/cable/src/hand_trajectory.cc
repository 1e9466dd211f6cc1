#include "hx/cable_gateway/hand_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hx::cable_gateway {

HandTarget ConstantHandTrajectory::sample(double) const {
  HandTarget target;
  target.pose = pose_;
  return target;
}

HandTarget LineHandTrajectory::sample(double t_s) const {
  HandTarget target;
  target.pose = start_;
  target.pose.position_m += velocity_mps_ * std::clamp(t_s, 0.0, duration_s_);
  return target;
}

HandTarget SinusoidHandTrajectory::sample(double t_s) const {
  HandTarget target;
  target.pose = centre_;
  target.pose.position_m += amplitude_m_ * std::sin(2.0 * M_PI * frequency_hz_ * t_s);
  return target;
}

HandTarget WallPushHandTrajectory::sample(double t_s) const {
  HandTarget target;
  target.pose = start_;
  const double x_end = wall_x_m_ + overshoot_m_;
  const double x = std::min(start_.position_m.x() + speed_mps_ * t_s, x_end);
  target.pose.position_m.x() = x;
  if (x >= wall_x_m_) {
    const double t_wall = (wall_x_m_ - start_.position_m.x()) / speed_mps_;
    const double ramp = std::clamp((t_s - t_wall) / 0.05, 0.0, 1.0);
    target.push_force_n.x() = push_force_n_ * ramp;
  }
  return target;
}

HandTarget GraspClosingHandTrajectory::sample(double t_s) const {
  HandTarget target;
  target.pose = pose_;
  const double travel = std::max(0.0, t_s - start_s_) * rate_mps_;
  const double open = pose_.grasp_radius_m;
  target.pose.grasp_radius_m =
      closed_radius_m_ < open ? std::max(closed_radius_m_, open - travel) : std::min(closed_radius_m_, open + travel);
  const double distance = move_m_.norm();
  if (distance > 0.0 && move_speed_mps_ > 0.0) {
    const double moved = std::clamp((t_s - move_start_s_) * move_speed_mps_, 0.0, distance);
    target.pose.position_m += move_m_ * (moved / distance);
  }
  return target;
}

WaypointHandTrajectory::WaypointHandTrajectory(const tension::EffectorPose& pose, std::vector<Waypoint> waypoints)
    : pose_(pose), waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("no waypoint");
  for (std::size_t i = 1; i < waypoints_.size(); ++i)
    if (!(waypoints_[i].t_s > waypoints_[i - 1].t_s))
      throw std::invalid_argument("waypoint " + std::to_string(i) + "'s t_s (" + std::to_string(waypoints_[i].t_s) +
                                  ") is not after the one before (" + std::to_string(waypoints_[i - 1].t_s) + ")");
}

HandTarget WaypointHandTrajectory::sample(double t_s) const {
  HandTarget target;
  target.pose = pose_;
  const auto after = std::upper_bound(waypoints_.begin(), waypoints_.end(), t_s,
                                      [](double t, const Waypoint& w) { return t < w.t_s; });
  if (after == waypoints_.begin()) {
    target.pose.position_m = waypoints_.front().position_m;
  } else if (after == waypoints_.end()) {
    target.pose.position_m = waypoints_.back().position_m;
  } else {
    const Waypoint& a = *(after - 1);
    const double alpha = (t_s - a.t_s) / (after->t_s - a.t_s);
    target.pose.position_m = a.position_m + alpha * (after->position_m - a.position_m);
  }
  return target;
}

BvhHandTrajectory::BvhHandTrajectory(const BvhClip& clip, const BvhMapping& mapping)
    : frame_time_s_(clip.frame_time_s), grasp_radius_m_(mapping.grasp_radius_m) {
  const int joint = clip.find_joint(mapping.joint_name);
  if (joint < 0) throw std::runtime_error("BVH clip has no joint named '" + mapping.joint_name + "'");
  const int kept = clip.frame_count - mapping.first_frame;
  if (mapping.first_frame < 0 || kept < 2) {
    throw std::runtime_error("BVH clip has " + std::to_string(clip.frame_count) + " frames; first_frame " +
                             std::to_string(mapping.first_frame) + " leaves fewer than 2");
  }
  // platform_from_file: Y up -> z up, +90 deg about x: (x, y, z) -> (x, -z, y).
  Eigen::Matrix3d platform_from_file;
  platform_from_file << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  std::vector<Eigen::Isometry3d> world_from_joint(clip.joints.size());
  position_m_.resize(kept);
  orientation_.resize(kept);
  Eigen::Quaterniond first_rotation = Eigen::Quaterniond::Identity();
  for (int f = 0; f < kept; ++f) {
    forward_kinematics(clip, mapping.first_frame + f, world_from_joint);
    const Eigen::Isometry3d root_from_hand = world_from_joint[0].inverse() * world_from_joint[joint];
    position_m_[f] = platform_from_file * root_from_hand.translation() * mapping.metres_per_unit;
    const Eigen::Quaterniond rotation(platform_from_file * root_from_hand.linear() * platform_from_file.transpose());
    if (f == 0) first_rotation = rotation;
    // Rotation relative to the first frame, scaled along its axis.
    Eigen::AngleAxisd relative(rotation * first_rotation.conjugate());
    relative.angle() *= mapping.rotation_scale;
    orientation_[f] = Eigen::Quaterniond(relative).normalized();
  }
  if (mapping.smoothing_frames > 1) {
    const int half = mapping.smoothing_frames / 2;
    const std::vector<Eigen::Vector3d> raw = position_m_;
    for (int f = 0; f < kept; ++f) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (int j = std::max(0, f - half); j <= std::min(kept - 1, f + half); ++j, ++n) sum += raw[j];
      position_m_[f] = sum / n;
    }
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : position_m_) mean += p;
  mean /= static_cast<double>(position_m_.size());
  double largest_ratio = 0.0;
  for (const auto& p : position_m_) {
    for (int k = 0; k < 3; ++k) largest_ratio = std::max(largest_ratio, std::abs(p[k] - mean[k]) / mapping.fit_half_extent_m[k]);
  }
  fit_scale_ = largest_ratio > 1.0 ? 1.0 / largest_ratio : 1.0;
  for (auto& p : position_m_) p = mapping.centre_m + (p - mean) * fit_scale_;
}

HandTarget BvhHandTrajectory::sample(double t_s) const {
  // Back and forth: frames 0 .. n-1 .. 0, period 2 (n - 1) frames.
  const double last = frame_count() - 1;
  double frame_float = std::fmod(std::max(0.0, t_s) / frame_time_s_, 2.0 * last);
  if (frame_float > last) frame_float = 2.0 * last - frame_float;
  const int f0 = std::min(static_cast<int>(frame_float), frame_count() - 2);
  const int f1 = f0 + 1;
  const double alpha = frame_float - f0;
  HandTarget target;
  // Catmull-Rom through f0 and f1 (end tangents mirrored by the back-and-forth loop).
  const Eigen::Vector3d& p0 = position_m_[f0 > 0 ? f0 - 1 : f1];
  const Eigen::Vector3d& p1 = position_m_[f0];
  const Eigen::Vector3d& p2 = position_m_[f1];
  const Eigen::Vector3d& p3 = position_m_[f1 + 1 < frame_count() ? f1 + 1 : f0];
  const double a2 = alpha * alpha, a3 = a2 * alpha;
  target.pose.position_m = 0.5 * ((2.0 * p1) + (p2 - p0) * alpha + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * a2 +
                                  (3.0 * p1 - p0 - 3.0 * p2 + p3) * a3);
  target.pose.orientation = orientation_[f0].slerp(alpha, orientation_[f1]);
  target.pose.grasp_radius_m = grasp_radius_m_;
  return target;
}

double BvhHandTrajectory::max_speed_mps() const {
  double best = 0.0;
  for (int f = 1; f < frame_count(); ++f) {
    best = std::max(best, (position_m_[f] - position_m_[f - 1]).norm() / frame_time_s_);
  }
  return best;
}

namespace {

Eigen::Vector3d vector3(const hx::ConfigNode& node, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!node.has(key)) return fallback;
  const std::vector<double> v = node.get_vector(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

tension::EffectorPose pose_from(const hx::ConfigNode& node) {
  tension::EffectorPose pose;
  pose.position_m = vector3(node, "position_m", Eigen::Vector3d::Zero());
  pose.grasp_radius_m = node.get_in_range_or<double>("grasp_radius_m", 0.001, 1.0, 0.085);
  return pose;
}

}  // namespace

std::unique_ptr<HandTrajectory> load_hand_trajectory(const hx::ConfigNode& node) {
  const std::string type = node.get<std::string>("type");
  if (type == "constant") {
    node.expect_only_keys({"type", "position_m", "grasp_radius_m"});
    return std::make_unique<ConstantHandTrajectory>(pose_from(node));
  }
  if (type == "sinusoid") {
    node.expect_only_keys({"type", "position_m", "grasp_radius_m", "amplitude_m", "frequency_hz"});
    return std::make_unique<SinusoidHandTrajectory>(pose_from(node), vector3(node, "amplitude_m", Eigen::Vector3d::Zero()),
                                                    node.get_in_range<double>("frequency_hz", 0.0, 100.0));
  }
  if (type == "wall_push") {
    node.expect_only_keys({"type", "position_m", "grasp_radius_m", "wall_x_m", "speed_mps", "push_force_n", "overshoot_m"});
    return std::make_unique<WallPushHandTrajectory>(
        pose_from(node), node.get_in_range<double>("wall_x_m", -10.0, 10.0),
        node.get_in_range<double>("speed_mps", 0.0, 10.0), node.get_in_range<double>("push_force_n", 0.0, 100.0),
        node.get_in_range_or<double>("overshoot_m", 0.0, 1.0, 0.02));
  }
  if (type == "grasp_closing") {
    node.expect_only_keys({"type", "position_m", "grasp_radius_m", "closed_radius_m", "rate_mps", "start_s", "move_m",
                           "move_speed_mps", "move_start_s"});
    return std::make_unique<GraspClosingHandTrajectory>(
        pose_from(node), node.get_in_range<double>("closed_radius_m", 0.001, 1.0),
        node.get_in_range<double>("rate_mps", 0.0, 10.0), node.get_in_range_or<double>("start_s", 0.0, 1e6, 0.0),
        vector3(node, "move_m", Eigen::Vector3d::Zero()), node.get_in_range_or<double>("move_speed_mps", 0.0, 10.0, 0.0),
        node.get_in_range_or<double>("move_start_s", 0.0, 1e6, 0.0));
  }
  if (type == "waypoints") {
    node.expect_only_keys({"type", "grasp_radius_m", "waypoints"});
    const hx::ConfigNode list = node.child("waypoints");
    if (!list.is_sequence() || list.size() == 0) list.fail("expected a list of {t_s, position_m}");
    std::vector<WaypointHandTrajectory::Waypoint> waypoints;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const hx::ConfigNode w = list[i];
      w.expect_only_keys({"t_s", "position_m"});
      waypoints.push_back({w.get_in_range<double>("t_s", 0.0, 1e6), vector3(w, "position_m", Eigen::Vector3d::Zero())});
      if (!waypoints.back().position_m.allFinite() || waypoints.back().position_m.cwiseAbs().maxCoeff() > 10.0)
        w.child("position_m").fail("must be finite and within 10 m of the platform's centre");
      if (i > 0 && !(waypoints[i].t_s > waypoints[i - 1].t_s))
        w.child("t_s").fail("must be after the waypoint before (" + std::to_string(waypoints[i - 1].t_s) + " s)");
    }
    return std::make_unique<WaypointHandTrajectory>(pose_from(node), std::move(waypoints));
  }
  if (type == "bvh") {
    node.expect_only_keys({"type", "file", "joint", "first_frame", "metres_per_unit", "centre_m", "fit_half_extent_m",
                           "rotation_scale", "grasp_radius_m", "smoothing_frames"});
    const std::string file = hx::resolve_relative_to(node.file(), node.get<std::string>("file"));
    BvhMapping mapping;
    mapping.joint_name = node.get_or<std::string>("joint", mapping.joint_name);
    mapping.first_frame = node.get_in_range_or<int>("first_frame", 0, 1 << 30, mapping.first_frame);
    mapping.metres_per_unit = node.get_in_range_or<double>("metres_per_unit", 1e-6, 10.0, mapping.metres_per_unit);
    mapping.centre_m = vector3(node, "centre_m", mapping.centre_m);
    mapping.fit_half_extent_m = vector3(node, "fit_half_extent_m", mapping.fit_half_extent_m);
    if ((mapping.fit_half_extent_m.array() <= 0.0).any()) node.child("fit_half_extent_m").fail("must be positive");
    mapping.rotation_scale = node.get_in_range_or<double>("rotation_scale", 0.0, 1.0, mapping.rotation_scale);
    mapping.grasp_radius_m = node.get_in_range_or<double>("grasp_radius_m", 0.001, 1.0, mapping.grasp_radius_m);
    mapping.smoothing_frames = node.get_in_range_or<int>("smoothing_frames", 1, 121, mapping.smoothing_frames);
    try {
      return std::make_unique<BvhHandTrajectory>(load_bvh_file(file), mapping);
    } catch (const std::runtime_error& e) {
      node.child("file").fail(e.what());
    }
  }
  node.child("type").fail("expected constant, sinusoid, wall_push, grasp_closing, waypoints or bvh, got '" + type + "'");
}

}  // namespace hx::cable_gateway
