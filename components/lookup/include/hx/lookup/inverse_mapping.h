// F⁻¹ from the sampled curves (seed 000, sections VI and VII-A):
//  (a) intersection mode: γ = β_i + f (β_{i+1} − β_i) from a curve hit;
//  (b) god-object mode: γ from the closest curve point to a proxy point.
// Optional refinement re-evaluates the exact forward model F within the hit
// segment. commands_from_hits()/commands_from_proxies() produce per-finger
// targets and stiffness (no hit → stiffness 0). No allocation.
#pragma once

#include "hx/hand/forward_kinematics.h"
#include "hx/lookup/lookup_table.h"
#include "hx/lookup/world_query.h"

#include <array>
#include <utility>
#include <vector>

namespace hx {
class ConfigNode;
}

namespace hx::lookup {

/// Linear interpolation of attribute `k` between the segment's vertices.
double interpolate_attribute(const FingerCurve& curve, int segment, double fraction, int k = 0);
/// γ = β_i + f (β_{i+1} − β_i).
inline double bend_from_hit(const FingerCurve& curve, int segment, double fraction) {
  return interpolate_attribute(curve, segment, fraction, 0);
}

struct CurvePoint {
  int segment = 0;
  double fraction = 0.0;
  double distance_m = 0.0;  ///< from the query point to the curve
};
/// Closest point on the polyline to `point_curve` (curve-frame coordinates).
CurvePoint closest_point_on_curve(const FingerCurve& curve, const Eigen::Vector3d& point_curve);

/// Intersection refinement on the exact curve: the root of
/// n · (F(β) − p) = 0 for β in the hit segment (and its neighbours), with the
/// surface approximated by its tangent plane at the hit (point p, normal n,
/// both in the curve frame). Illinois regula falsi, `iterations` steps; falls
/// back to the linear γ when no sign change brackets a root.
double refine_bend_on_surface(const hand::HandModel& model, int finger, const FingerCurve& curve, int segment,
                              double fraction, const Eigen::Vector3d& point_curve,
                              const Eigen::Vector3d& normal_curve, int iterations);

/// Closest-point refinement on the exact curve: minimises |F(β) − p| within
/// the segment and its neighbours (golden-section after a secant start).
double refine_bend_closest(const hand::HandModel& model, int finger, const FingerCurve& curve, int segment,
                           double fraction, const Eigen::Vector3d& point_curve, int iterations);

/// Material id → stiffness a in [0, a_max]; unknown ids give 0.
class MaterialTable {
 public:
  MaterialTable() = default;
  /// Throws std::invalid_argument for a stiffness outside [0, a_max] or NaN.
  void set(int material_id, double stiffness);
  double stiffness(int material_id) const;
  double max_stiffness() const { return max_stiffness_; }

 private:
  std::vector<std::pair<int, double>> entries_;  // sorted by id
  double max_stiffness_ = 1.5;
};

enum class GoalMode { intersection, god_object };
enum class Refinement { none, exact };

struct InverseOptions {
  GoalMode mode = GoalMode::intersection;
  Refinement refinement = Refinement::none;
  int refine_iterations = 6;
  /// God-object mode: a proxy within this distance outside a surface still
  /// counts as in contact (0: contact only while penetrating).
  double god_object_contact_margin_m = 0.0;
};

/// Lookup service configuration (config/glove/lookup.yaml).
struct LookupServiceConfig {
  LookupOptions lookup;
  InverseOptions inverse;
  MaterialTable materials;
};
LookupServiceConfig load_lookup_service_config(const ConfigNode& root);

struct FingerTarget {
  bool engaged = false;       ///< false: no hit, stiffness 0
  double target_bend = 0.0;   ///< γ in [0, 1]
  double stiffness = 0.0;     ///< a in [0, a_max]
  int material_id = -1;
};
using FingerTargets = std::array<FingerTarget, hand::kFingerCount>;

/// Intersection mode: targets from the curve hits (world coordinates).
void commands_from_hits(const hand::HandModel& model, const LookupTables& tables, const MaterialTable& materials,
                        const InverseOptions& options, const CurveFrames& world_from_curve, const CurveHits& hits,
                        FingerTargets& targets);

/// A god object per finger as a scene reports it: in contact, its world point
/// (on the surface) and the surface's material.
struct GodObject {
  bool contact = false;
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  int material_id = -1;
};
using GodObjects = std::array<GodObject, hand::kFingerCount>;

/// God-object mode from given god objects: γ from the closest curve point to
/// each god object in contact (no contact → stiffness 0).
void commands_from_god_objects(const hand::HandModel& model, const LookupTables& tables, const MaterialTable& materials,
                               const InverseOptions& options, const CurveFrames& world_from_curve,
                               const GodObjects& god_objects, FingerTargets& targets);

/// God-object mode: each fingertip from F is the proxy; when it is inside a
/// solid (or within the margin) its god object is the closest surface point,
/// and γ comes from the closest curve point to the god object.
void commands_from_proxies(const hand::HandModel& model, const LookupTables& tables, const MaterialTable& materials,
                           const InverseOptions& options, const CurveFrames& world_from_curve,
                           const std::array<Eigen::Vector3d, hand::kFingerCount>& fingertip_world,
                           const WorldQuery& world, FingerTargets& targets);

}  // namespace hx::lookup
