// Curve queries (paper Sec. VII-A2 "intersection point mode", VIII-C): each
// finger's lookup curve is a polyline; the target is the first point, in curve
// order, where the polyline meets the scene.
//
//   hx::scene::CurveScene scene(model);            // Embree BVH, built once
//   hx::scene::CurveQueryWorkspace workspace(128); // once, max points per finger
//   std::array<hx::scene::CurveView, 5> curves = ...;  // per frame
//   std::array<hx::scene::CurveHit, 5> hits;
//   hx::scene::query_curves(scene, curves, workspace, hits);   // no allocation
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hx/hand/curve_hit.h"
#include "hx/scene/box_contact.h"  // MovingBox
#include "hx/scene/embree_handles.h"
#include "hx/scene/scene_model.h"

namespace hx::scene {

constexpr int kFingerCount = 5;

/// One finger's curve: `point_count` points in the curve's local frame
/// (segment i joins point i and i+1) and where that frame is in the world.
/// The points are not copied: they must stay valid during the call.
struct CurveView {
  const Eigen::Vector3d* local_points = nullptr;
  std::size_t point_count = 0;
  Eigen::Isometry3d world_from_curve = Eigen::Isometry3d::Identity();
};

/// The first hit of one curve: the one curve-hit form, shared with the lookup.
using CurveHit = hand::CurveHit;

/// Conservative occupancy of the scene on a uniform grid: a cell is marked
/// when some triangle may lie in it (the cell meets the triangle's bounds and
/// its plane). A segment whose bounding box meets only unmarked cells cannot
/// hit anything, so the curve query skips it without tracing a ray.
class OccupancyGrid {
 public:
  /// At most `max_cells` cells over the scene's bounds (cubic cells).
  OccupancyGrid(const SceneModel& model, std::size_t max_cells = std::size_t{1} << 25);
  /// True when the box [lo, hi] meets a marked cell.
  bool may_be_occupied(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  double cell_size_m() const { return cell_size_m_; }
  std::size_t cell_count() const { return static_cast<std::size_t>(dims_.prod()); }
  std::size_t occupied_count() const;

 private:
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_.y()) + static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(dims_.x()) +
           static_cast<std::size_t>(x);
  }
  bool test(std::size_t i) const { return (bits_[i >> 6] >> (i & 63)) & 1u; }
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double cell_size_m_ = 1.0;
  double inverse_cell_size_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::uint64_t> bits_;
};

/// Immutable Embree scene over a SceneModel: one triangle geometry per
/// collider (geometry id = collider id), one static scene built at
/// RTC_BUILD_QUALITY_HIGH with RTC_SCENE_FLAG_ROBUST, plus an OccupancyGrid
/// broadphase. Keeps a reference to the model, which must outlive it.
class CurveScene {
 public:
  explicit CurveScene(const SceneModel& model);
  CurveScene(const CurveScene&) = delete;
  CurveScene& operator=(const CurveScene&) = delete;

  const SceneModel& model() const { return model_; }
  RTCScene rtc_scene() const { return scene_.get(); }
  const Eigen::AlignedBox3d& world_bounds() const { return world_bounds_; }
  const OccupancyGrid& occupancy() const { return occupancy_; }
  double build_seconds() const { return build_seconds_; }

 private:
  const SceneModel& model_;
  // Release order: the scene (which references the device) before the device.
  EmbreeDevice device_;
  EmbreeScene scene_;
  OccupancyGrid occupancy_;
  Eigen::AlignedBox3d world_bounds_;
  double build_seconds_ = 0.0;
};

/// Per-call scratch memory, allocated once for curves of up to
/// `max_points_per_curve` points.
class CurveQueryWorkspace {
 public:
  explicit CurveQueryWorkspace(std::size_t max_points_per_curve = 128);
  std::size_t max_points_per_curve() const { return world_points_.size(); }

 private:
  friend bool query_curve(const CurveScene&, const CurveView&, CurveQueryWorkspace&, CurveHit&);
  std::vector<Eigen::Vector3d> world_points_;
};

/// First hit of one curve. Returns false (and leaves `hit` as a miss) when the
/// curve has more points than the workspace holds or fewer than 2.
bool query_curve(const CurveScene& scene, const CurveView& curve, CurveQueryWorkspace& workspace, CurveHit& hit);

/// First hit of each of the five fingers' curves in one call. Returns the
/// number of curves that could not be queried (see query_curve).
int query_curves(const CurveScene& scene, const std::array<CurveView, kFingerCount>& curves,
                 CurveQueryWorkspace& workspace, std::array<CurveHit, kFingerCount>& hits);

/// The curve against `boxes`: when an object is met earlier in curve order than
/// `hit` (the static scene's first hit, or a miss), `hit` becomes that object's
/// (point, normal turned to face the segment's start, material, object_index;
/// collider_id and triangle_index -1). A curve that starts inside an object hits
/// it at its first point. No allocation; at most 128 points (as the workspace).
void query_curve_boxes(const CurveView& curve, const MovingBox* boxes, std::size_t box_count, CurveHit& hit);

/// The segment p(s) = a + s (b - a), s in [0, 1], against a moving object (a
/// cylinder: intersect_segment_cylinder): for a box, slabs in double in the
/// box's frame: true with the entry s and the entered face's outward normal
/// (world); a segment starting inside: s = 0, the normal of the face nearest to a.
bool intersect_segment_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const MovingBox& box, double& s,
                           Eigen::Vector3d& normal_world);

/// The segment against an upright cylinder (radius half_size_m.x, half height
/// half_size_m.z, in its frame): the entry s through the side (the quadratic
/// of the infinite cylinder) or a cap (the z slab), whichever interval starts
/// later, and the outward normal there (radial, or +-z); a segment starting
/// inside: s = 0, the normal of the nearest surface.
bool intersect_segment_cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const MovingBox& cylinder, double& s,
                                Eigen::Vector3d& normal_world);

/// Möller–Trumbore in double: the segment p(s) = a + s (b - a), s in [0, 1],
/// against triangle (v0, v1, v2), both sides. Returns true and s on a hit.
bool intersect_segment_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& v0,
                                const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, double& s);

}  // namespace hx::scene
