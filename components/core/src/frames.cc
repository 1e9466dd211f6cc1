#include "hx/core/frames.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hx {

namespace {
constexpr std::size_t kMaxName = 31;  // FrameLink.parent / child are string<32>

bool finite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

bool rotation(const Eigen::Matrix3d& r) {
  return (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         std::fabs(r.determinant() - 1.0) < 1e-6;
}
}  // namespace

void FrameTree::add(const std::string& parent, const std::string& child, const Eigen::Isometry3d& parent_from_child) {
  const std::string pair = parent + "_from_" + child;
  if (parent.empty() || child.empty() || parent.size() > kMaxName || child.size() > kMaxName)
    throw std::invalid_argument(pair + ": frame names are 1 to 31 characters");
  if (parent == child) throw std::invalid_argument(pair + ": a frame cannot be its own parent");
  if (!finite(parent_from_child)) throw std::invalid_argument(pair + ": a value is not finite");
  if (!rotation(parent_from_child.linear())) throw std::invalid_argument(pair + ": the rotation is not a rotation");
  for (const FrameLink& t : transforms_)
    if (t.child == child)
      throw std::invalid_argument(pair + ": '" + child + "' has a parent already ('" + t.parent + "')");
  // A cycle: the parent's root chain reaches the child.
  for (std::string at = parent;;) {
    if (at == child) throw std::invalid_argument(pair + ": closes a cycle through '" + child + "'");
    const FrameLink* up = nullptr;
    for (const FrameLink& t : transforms_)
      if (t.child == at) up = &t;
    if (!up) break;
    at = up->parent;
  }
  transforms_.push_back({parent, child, parent_from_child});
}

bool FrameTree::has(const std::string& frame) const {
  for (const FrameLink& t : transforms_)
    if (t.parent == frame || t.child == frame) return true;
  return false;
}

std::optional<std::pair<std::string, Eigen::Isometry3d>> FrameTree::to_root(const std::string& frame) const {
  if (!has(frame)) return std::nullopt;
  Eigen::Isometry3d root_from_frame = Eigen::Isometry3d::Identity();
  std::string at = frame;
  for (;;) {
    const FrameLink* up = nullptr;
    for (const FrameLink& t : transforms_)
      if (t.child == at) up = &t;
    if (!up) return std::make_pair(at, root_from_frame);
    root_from_frame = up->parent_from_child * root_from_frame;
    at = up->parent;
  }
}

std::optional<Eigen::Isometry3d> FrameTree::find(const std::string& target, const std::string& source) const {
  if (target == source && has(target)) return Eigen::Isometry3d::Identity();
  const auto t = to_root(target);
  const auto s = to_root(source);
  if (!t || !s || t->first != s->first) return std::nullopt;
  return t->second.inverse(Eigen::Isometry) * s->second;
}

Eigen::Isometry3d FrameTree::get(const std::string& target, const std::string& source) const {
  const auto found = find(target, source);
  if (!found)
    throw std::runtime_error(target + "_from_" + source + ": '" + target + "' and '" + source +
                             "' are not connected in the frame tree (hx/frames/static, config/frames.yaml)");
  return *found;
}

std::vector<std::string> FrameTree::frames() const {
  std::vector<std::string> out;
  const auto listed = [&out](const std::string& f) {
    for (const std::string& o : out)
      if (o == f) return true;
    return false;
  };
  for (const FrameLink& t : transforms_) {
    const auto root = to_root(t.parent);
    if (root && !listed(root->first)) out.push_back(root->first);
  }
  // Children after their parents: repeat until every child is placed.
  for (bool added = true; added;) {
    added = false;
    for (const FrameLink& t : transforms_)
      if (listed(t.parent) && !listed(t.child)) {
        out.push_back(t.child);
        added = true;
      }
  }
  return out;
}

namespace {
/// position and the optional rpy_deg of `node`.
Eigen::Isometry3d read_pose(const ConfigNode& node) {
  const std::vector<double> p = node.get_vector("position", 3);  // finite, or a ConfigError naming it
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() << p[0], p[1], p[2];
  if (node.has("rpy_deg")) {
    const std::vector<double> r = node.get_vector("rpy_deg", 3);
    constexpr double kDeg = M_PI / 180.0;
    pose.linear() = (Eigen::AngleAxisd(r[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(r[1] * kDeg, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(r[0] * kDeg, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  }
  return pose;
}
}  // namespace

Eigen::Vector3d rpy_deg(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * (180.0 / M_PI) + Eigen::Vector3d::Zero();  // + 0: no -0
}

Eigen::Isometry3d load_pose(const ConfigNode& node) {
  node.expect_only_keys({"position", "rpy_deg"});
  return read_pose(node);
}

FrameTree load_frame_tree(const ConfigNode& root) {
  root.expect_only_keys({"transforms"});
  const ConfigNode list = root.child("transforms");
  if (!list.is_sequence()) list.fail("expected a list of {parent, child, position, rpy_deg}");
  FrameTree tree;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode t = list[i];
    t.expect_only_keys({"parent", "child", "position", "rpy_deg"});
    const std::string parent = t.get<std::string>("parent");
    const std::string child = t.get<std::string>("child");
    const Eigen::Isometry3d parent_from_child = read_pose(t);
    try {
      tree.add(parent, child, parent_from_child);
    } catch (const std::invalid_argument& e) {
      t.fail(e.what());
    }
  }
  return tree;
}

FrameTree load_frame_tree_file(const std::string& path) { return load_frame_tree(load_config(path)); }

}  // namespace hx
