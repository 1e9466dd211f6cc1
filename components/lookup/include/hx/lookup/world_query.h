// The world-geometry side of the glove loop: cast the five placed curves
// against the scene (intersection mode) and query the surface near a proxy
// point (god-object mode). The scene service implements it from DDS topics;
// AnalyticWorld (analytic_world.h) is the in-process implementation for tests.
#pragma once

#include "hx/hand/curve_hit.h"
#include "hx/hand/hand_model.h"
#include "hx/lookup/lookup_table.h"

#include <Eigen/Geometry>

#include <array>

namespace hx::lookup {

/// First hit along one curve (vertex 0 → last), in the world: the one
/// curve-hit form, shared with the scene's curve query.
using CurveHit = hand::CurveHit;
using CurveHits = hand::CurveHits;
using CurveFrames = std::array<Eigen::Isometry3d, hand::kFingerCount>;

/// Surface information near a point (god-object / proxy queries).
struct SurfaceQuery {
  bool inside = false;         ///< the point is inside a solid
  double distance_m = 0.0;     ///< unsigned distance to the closest surface point
  Eigen::Vector3d surface_point_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_world = Eigen::Vector3d::Zero();
  int material_id = -1;        ///< -1: no geometry
};

class WorldQuery {
 public:
  virtual ~WorldQuery() = default;
  /// For each finger f: the first intersection of the polyline
  /// world_from_curve[f] * tables.fingers[f].points_curve with the world.
  virtual void cast_curves(const LookupTables& tables, const CurveFrames& world_from_curve,
                           CurveHits& hits) const = 0;
  /// Closest surface point to `point_world` (and whether it is inside).
  virtual SurfaceQuery closest_surface(const Eigen::Vector3d& point_world) const = 0;
};

}  // namespace hx::lookup
