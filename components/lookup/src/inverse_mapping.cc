#include "hx/lookup/inverse_mapping.h"

#include "hx/core/config.h"
#include "hx/hand/dexmo_torque.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hx::lookup {

namespace {

int clamp_segment(const FingerCurve& curve, int segment) {
  return std::clamp(segment, 0, std::max(0, curve.segment_count() - 1));
}

// Bend interval of segments [segment - 1, segment + 1] (the hit segment and its neighbours).
void neighbourhood(const FingerCurve& curve, int segment, double& lo, double& hi) {
  const int s = clamp_segment(curve, segment);
  lo = curve.bend(std::max(0, s - 1));
  hi = curve.bend(std::min(curve.vertex_count() - 1, s + 2));
}

}  // namespace

double interpolate_attribute(const FingerCurve& curve, int segment, double fraction, int k) {
  const int s = clamp_segment(curve, segment);
  const double f = std::clamp(fraction, 0.0, 1.0);
  const double a0 = curve.attribute(s, k);
  const double a1 = curve.attribute(std::min(s + 1, curve.vertex_count() - 1), k);
  return a0 + f * (a1 - a0);
}

CurvePoint closest_point_on_curve(const FingerCurve& curve, const Eigen::Vector3d& p) {
  CurvePoint best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (int s = 0; s < curve.segment_count(); ++s) {
    const Eigen::Vector3d& a = curve.points_curve[static_cast<std::size_t>(s)];
    const Eigen::Vector3d d = curve.points_curve[static_cast<std::size_t>(s + 1)] - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (a + t * d - p).norm();
    if (dist < best.distance_m) best = CurvePoint{s, t, dist};
  }
  return best;
}

double refine_bend_on_surface(const hand::HandModel& model, int finger, const FingerCurve& curve, int segment,
                              double fraction, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                              int iterations) {
  const double linear = bend_from_hit(curve, segment, fraction);
  auto g = [&](double bend) { return n.dot(hand::fingertip_in_curve_frame(model, finger, bend) - p); };
  // Bracket: the hit segment first, then its neighbours.
  const int s = clamp_segment(curve, segment);
  double lo = curve.bend(s), hi = curve.bend(s + 1);
  double g_lo = g(lo), g_hi = g(hi);
  if (g_lo * g_hi > 0.0) {
    neighbourhood(curve, s, lo, hi);
    g_lo = g(lo);
    g_hi = g(hi);
    if (g_lo * g_hi > 0.0) return linear;
  }
  if (g_lo == 0.0) return lo;
  if (g_hi == 0.0) return hi;
  // Illinois regula falsi.
  int side = 0;
  double x = linear;
  for (int i = 0; i < iterations; ++i) {
    x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    const double gx = g(x);
    if (gx == 0.0) return x;
    if (gx * g_hi < 0.0) {
      lo = hi; g_lo = g_hi;
      hi = x; g_hi = gx;
      side = 0;
    } else {
      hi = x; g_hi = gx;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
  }
  return x;
}

double refine_bend_closest(const hand::HandModel& model, int finger, const FingerCurve& curve, int segment,
                           double fraction, const Eigen::Vector3d& p, int iterations) {
  double lo = 0.0, hi = 1.0;
  neighbourhood(curve, segment, lo, hi);
  double x = bend_from_hit(curve, segment, fraction);
  constexpr double h = 1e-5;
  for (int i = 0; i < iterations; ++i) {
    const Eigen::Vector3d f0 = hand::fingertip_in_curve_frame(model, finger, x) - p;
    const Eigen::Vector3d fp = hand::fingertip_in_curve_frame(model, finger, std::min(1.0, x + h)) - p;
    const Eigen::Vector3d fm = hand::fingertip_in_curve_frame(model, finger, std::max(0.0, x - h)) - p;
    const double step = std::min(1.0, x + h) - std::max(0.0, x - h);
    const Eigen::Vector3d d1 = (fp - fm) / step;
    const Eigen::Vector3d d2 = (fp - 2.0 * f0 + fm) / (h * h);
    const double grad = f0.dot(d1);
    double hess = d1.squaredNorm() + f0.dot(d2);
    if (!(hess > 0.0)) hess = d1.squaredNorm();
    if (!(hess > 0.0)) break;
    const double next = std::clamp(x - grad / hess, lo, hi);
    if (std::abs(next - x) < 1e-14) { x = next; break; }
    x = next;
  }
  return x;
}

void MaterialTable::set(int material_id, double stiffness) {
  if (!(stiffness >= 0.0 && stiffness <= max_stiffness_)) {
    throw std::invalid_argument("material " + std::to_string(material_id) + ": stiffness " +
                                std::to_string(stiffness) + " outside [0, a_max]");
  }
  auto it = std::lower_bound(entries_.begin(), entries_.end(), material_id,
                             [](const std::pair<int, double>& e, int id) { return e.first < id; });
  if (it != entries_.end() && it->first == material_id) it->second = stiffness;
  else entries_.insert(it, {material_id, stiffness});
}

double MaterialTable::stiffness(int material_id) const {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), material_id,
                             [](const std::pair<int, double>& e, int id) { return e.first < id; });
  return it != entries_.end() && it->first == material_id ? it->second : 0.0;
}

LookupServiceConfig load_lookup_service_config(const ConfigNode& root) {
  if (root.has("use_hand_pose_topic"))
    root.child("use_hand_pose_topic")
        .fail("renamed use_platform_pose: the hand is placed by hx/cable/{platform}/effector and hx/frames/static "
              "(docs/frames.md)");
  // hand_model, side, fixed_hand_pose, command_rate_hz, pose_timeout_ms and
  // max_answer_age_frames are the service node's (components/lookup/node).
  root.expect_only_keys({"samples", "joint_angle_attributes", "mode", "refinement", "refine_iterations",
                         "god_object_contact_margin_m", "materials", "hand_model", "side", "fixed_hand_pose",
                         "command_rate_hz", "pose_timeout_ms", "max_answer_age_frames", "answer_timeout_ms",
                         "use_platform_pose", "pose_prediction_ms", "pose_prediction_noise_mps",
                         "pose_prediction_noise_rad_s", "pose_rest_band_mm", "pose_rest_band_mrad",
                         "pose_rest_window_ms", "grasp_engage_tolerance", "grasp_release_tolerance"});
  LookupServiceConfig config;
  config.lookup.samples = root.get_in_range_or<int>("samples", 2, 1 << 16, 128);
  config.lookup.joint_angle_attributes = root.get_or<bool>("joint_angle_attributes", false);
  const std::string mode = root.get_or<std::string>("mode", "intersection");
  if (mode == "intersection") config.inverse.mode = GoalMode::intersection;
  else if (mode == "god_object") config.inverse.mode = GoalMode::god_object;
  else root.child("mode").fail("expected 'intersection' or 'god_object', got '" + mode + "'");
  const std::string refinement = root.get_or<std::string>("refinement", "none");
  if (refinement == "none") config.inverse.refinement = Refinement::none;
  else if (refinement == "exact") config.inverse.refinement = Refinement::exact;
  else root.child("refinement").fail("expected 'none' or 'exact', got '" + refinement + "'");
  config.inverse.refine_iterations = root.get_in_range_or<int>("refine_iterations", 1, 50, 6);
  config.inverse.god_object_contact_margin_m = root.get_in_range_or<double>("god_object_contact_margin_m", 0.0, 0.05, 0.0);
  if (auto materials = root.optional_child("materials")) {
    if (!materials->is_sequence()) materials->fail("expected a sequence of {id, stiffness}");
    for (std::size_t i = 0; i < materials->size(); ++i) {
      const ConfigNode m = (*materials)[i];
      m.expect_only_keys({"id", "name", "stiffness"});
      config.materials.set(m.get_in_range<int>("id", 0, 1 << 30),
                           m.get_in_range<double>("stiffness", 0.0, hand::kMaxStiffness));
    }
  }
  return config;
}

void commands_from_hits(const hand::HandModel& model, const LookupTables& tables, const MaterialTable& materials,
                        const InverseOptions& options, const CurveFrames& world_from_curve, const CurveHits& hits,
                        FingerTargets& targets) {
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const CurveHit& hit = hits[fs];
    FingerTarget& target = targets[fs];
    target = FingerTarget{};
    if (!hit.hit) continue;
    const FingerCurve& curve = tables.fingers[fs];
    double bend = bend_from_hit(curve, hit.segment, hit.fraction);
    if (options.refinement == Refinement::exact) {
      const Eigen::Isometry3d curve_from_world = world_from_curve[fs].inverse();
      bend = refine_bend_on_surface(model, f, curve, hit.segment, hit.fraction, curve_from_world * hit.point_world,
                                    curve_from_world.linear() * hit.normal_world, options.refine_iterations);
    }
    target.engaged = true;
    target.target_bend = std::clamp(bend, 0.0, 1.0);
    target.material_id = hit.material_id;
    target.stiffness = materials.stiffness(hit.material_id);
  }
}

void commands_from_god_objects(const hand::HandModel& model, const LookupTables& tables, const MaterialTable& materials,
                               const InverseOptions& options, const CurveFrames& world_from_curve,
                               const GodObjects& god_objects, FingerTargets& targets) {
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    FingerTarget& target = targets[fs];
    target = FingerTarget{};
    const GodObject& god_object = god_objects[fs];
    if (!god_object.contact) continue;
    const Eigen::Vector3d god_object_curve = world_from_curve[fs].inverse() * god_object.point_world;
    const FingerCurve& curve = tables.fingers[fs];
    const CurvePoint closest = closest_point_on_curve(curve, god_object_curve);
    double bend = bend_from_hit(curve, closest.segment, closest.fraction);
    if (options.refinement == Refinement::exact) {
      bend = refine_bend_closest(model, f, curve, closest.segment, closest.fraction, god_object_curve,
                                 options.refine_iterations);
    }
    target.engaged = true;
    target.target_bend = std::clamp(bend, 0.0, 1.0);
    target.material_id = god_object.material_id;
    target.stiffness = materials.stiffness(god_object.material_id);
  }
}

void commands_from_proxies(const hand::HandModel& model, const LookupTables& tables, const MaterialTable& materials,
                           const InverseOptions& options, const CurveFrames& world_from_curve,
                           const std::array<Eigen::Vector3d, hand::kFingerCount>& fingertip_world,
                           const WorldQuery& world, FingerTargets& targets) {
  GodObjects god_objects;
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const SurfaceQuery surface = world.closest_surface(fingertip_world[fs]);
    god_objects[fs].contact = surface.material_id >= 0 &&
                              (surface.inside || surface.distance_m <= options.god_object_contact_margin_m);
    god_objects[fs].point_world = surface.surface_point_world;
    god_objects[fs].material_id = surface.material_id;
  }
  commands_from_god_objects(model, tables, materials, options, world_from_curve, god_objects, targets);
}

}  // namespace hx::lookup
