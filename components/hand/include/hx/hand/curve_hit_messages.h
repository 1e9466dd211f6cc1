// A curve hit on DDS (hx::CurveHit, idl/hx/scene.idl) and back: the one
// conversion, for the nodes that send hits (scene service, analytic scene)
// and the one that reads them (lookup service). Header-only, for nodes: they
// link hx_core (the generated types); hx_hand itself stays free of DDS.
#pragma once

#include <algorithm>
#include <cstdint>

#include "hx/core/msg_eigen.h"
#include "hx/hand/curve_hit.h"
#include "hx/scene.h"

namespace hx::hand {

/// The geometric part of `out` (hit, segment, fraction, point, normal,
/// material, collider, the moving object hit). The scene's stiffness and god-object proxy are the
/// sender's to fill. A miss goes out as zeros.
inline void to_message(const CurveHit& hit, hx::CurveHit& out) {
  out.hit(hit.hit && hit.segment >= 0);
  out.segment(out.hit() ? static_cast<uint32_t>(hit.segment) : 0u);
  out.fraction(out.hit() ? hit.fraction : 0.0);
  to_msg(out.hit() ? hit.point_world : Eigen::Vector3d::Zero(), out.point());
  to_msg(out.hit() ? hit.normal_world : Eigen::Vector3d::Zero(), out.normal());
  out.material_id(out.hit() && hit.material_id >= 0 ? static_cast<uint32_t>(hit.material_id) : 0u);
  out.collider(out.hit() && hit.collider_id >= 0 ? static_cast<uint32_t>(hit.collider_id) : 0u);
  out.object_index(out.hit() ? hit.object_index : -1);
}

/// A received hit on a curve of `vertex_count` vertices: a segment past the
/// curve's end is a miss, the fraction is clamped to [0, 1]. (The triangle
/// does not travel.)
inline CurveHit from_message(const hx::CurveHit& in, int vertex_count) {
  CurveHit hit;
  hit.hit = in.hit() && static_cast<int64_t>(in.segment()) + 1 < vertex_count;
  if (!hit.hit) return hit;
  hit.segment = static_cast<int>(in.segment());
  hit.fraction = std::clamp(in.fraction(), 0.0, 1.0);
  hit.point_world = to_eigen(in.point());
  hit.normal_world = to_eigen(in.normal());
  hit.material_id = static_cast<int>(in.material_id());
  hit.collider_id = static_cast<int>(in.collider());
  hit.object_index = in.object_index() >= 0 ? in.object_index() : -1;
  return hit;
}

}  // namespace hx::hand
