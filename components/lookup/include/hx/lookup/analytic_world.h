// In-process WorldQuery over analytic solids: oriented boxes and half-spaces,
// with exact segment intersection (slab method; plane crossing).
#pragma once

#include "hx/core/frames.h"
#include "hx/lookup/world_query.h"

#include <string>
#include <vector>

namespace hx {
class ConfigNode;
}

namespace hx::lookup {

struct BoxSolid {
  Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();  ///< box centre and axes
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Constant(0.05);
  int material_id = 0;
};

/// Solid half-space { x : normal · x <= offset }, normal unit length.
struct HalfSpaceSolid {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
  int material_id = 0;
};

/// Entry of a segment p0 → p1 into a solid: t in [0, 1] and the outward normal
/// at the entry (a segment starting inside enters at t = 0).
struct SegmentEntry {
  bool hit = false;
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};
SegmentEntry intersect_segment(const BoxSolid& box, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1);
SegmentEntry intersect_segment(const HalfSpaceSolid& half_space, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1);

class AnalyticWorld final : public WorldQuery {
 public:
  std::vector<BoxSolid> boxes;
  std::vector<HalfSpaceSolid> half_spaces;

  void cast_curves(const LookupTables& tables, const CurveFrames& world_from_curve, CurveHits& hits) const override;
  SurfaceQuery closest_surface(const Eigen::Vector3d& point_world) const override;
};

/// A pose in YAML: {position: [x, y, z], rpy_deg: [roll, pitch, yaw]}
/// (R = Rz(yaw) Ry(pitch) Rx(roll); rpy_deg optional). Errors name file:line.
using hx::load_pose;

struct AnalyticMaterial {
  std::string name;
  double stiffness = 1.0;  ///< haptic stiffness a, 0..1.5
  double friction = 0.5;
};

/// An analytic scene file (config/scenes/analytic_book.yaml): materials and
/// boxes {name, pose, size_m: [x, y, z], material: name}, optional
/// half_spaces {normal, offset_m, material}.
struct AnalyticScene {
  std::string name;
  std::vector<AnalyticMaterial> materials;  ///< material_id = index
  std::vector<std::string> box_names;
  AnalyticWorld world;
};
AnalyticScene load_analytic_scene(const ConfigNode& root);
AnalyticScene load_analytic_scene_file(const std::string& path);

}  // namespace hx::lookup
