// hx::FrameTree <-> hx::FrameTransforms (hx/frames/static), shared by the
// owner (hx_frames) and every consumer, so that each applies the tree alike.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "hx/core/frames.h"
#include "hx/core/msg_eigen.h"
#include "hx/frames.h"

namespace hx {

inline void to_message(const FrameTree& tree, hx::FrameTransforms& out) {
  out.transforms().clear();
  for (const FrameLink& t : tree.transforms()) {
    hx::FrameTransform m;
    m.parent(t.parent);
    m.child(t.child);
    to_msg(t.parent_from_child, m.parent_from_child());
    out.transforms().push_back(m);
  }
}

/// Throws std::invalid_argument naming the transform when the message is not
/// a tree (FrameTree::add) or a quaternion is not unit within 1e-6.
inline FrameTree from_message(const hx::FrameTransforms& message) {
  FrameTree tree;
  for (const hx::FrameTransform& m : message.transforms()) {
    const hx::Quaternion& q = m.parent_from_child().orientation();
    const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
    if (!(std::fabs(norm - 1.0) < 1e-6))
      throw std::invalid_argument(std::string(m.parent().to_string()) + "_from_" + m.child().to_string() +
                                  ": the orientation is not a unit quaternion (norm " + std::to_string(norm) + ")");
    tree.add(m.parent().to_string(), m.child().to_string(), to_isometry(m.parent_from_child()));
  }
  return tree;
}

}  // namespace hx
