#include "hx/lookup/analytic_world.h"

#include "hx/core/config.h"

#include <cmath>
#include <limits>

namespace hx::lookup {

SegmentEntry intersect_segment(const BoxSolid& box, const Eigen::Vector3d& p0_world, const Eigen::Vector3d& p1_world) {
  const Eigen::Isometry3d box_from_world = box.world_from_box.inverse();
  const Eigen::Vector3d p0 = box_from_world * p0_world;
  const Eigen::Vector3d d = box_from_world * p1_world - p0;
  double t_enter = 0.0, t_exit = 1.0;
  int enter_axis = -1;
  double enter_sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double h = box.half_extents_m[k];
    if (d[k] == 0.0) {
      if (p0[k] < -h || p0[k] > h) return {};
      continue;
    }
    double t0 = (-h - p0[k]) / d[k];
    double t1 = (h - p0[k]) / d[k];
    double sign = -1.0;  // entering through the -h face when moving +
    if (t0 > t1) { std::swap(t0, t1); sign = 1.0; }
    if (t0 > t_enter) { t_enter = t0; enter_axis = k; enter_sign = sign; }
    if (t1 < t_exit) t_exit = t1;
    if (t_enter > t_exit) return {};
  }
  SegmentEntry entry;
  entry.hit = true;
  entry.t = t_enter;
  Eigen::Vector3d normal_box = Eigen::Vector3d::Zero();
  if (enter_axis >= 0) {
    normal_box[enter_axis] = enter_sign;
  } else {  // starts inside: normal of the nearest face
    int axis = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double gap = box.half_extents_m[k] - std::abs(p0[k]);
      if (gap < best) { best = gap; axis = k; }
    }
    normal_box[axis] = p0[axis] >= 0.0 ? 1.0 : -1.0;
  }
  entry.normal = box.world_from_box.linear() * normal_box;
  return entry;
}

SegmentEntry intersect_segment(const HalfSpaceSolid& hs, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  const double s0 = hs.normal.dot(p0) - hs.offset_m;
  const double s1 = hs.normal.dot(p1) - hs.offset_m;
  SegmentEntry entry;
  if (s0 <= 0.0) {
    entry.hit = true;
    entry.t = 0.0;
  } else if (s1 <= 0.0) {
    entry.hit = true;
    entry.t = s0 / (s0 - s1);
  }
  entry.normal = hs.normal;
  return entry;
}

void AnalyticWorld::cast_curves(const LookupTables& tables, const CurveFrames& world_from_curve,
                                CurveHits& hits) const {
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const FingerCurve& curve = tables.fingers[fs];
    CurveHit& out = hits[fs];
    out = CurveHit{};
    Eigen::Vector3d p0 = world_from_curve[fs] * curve.points_curve[0];
    for (int s = 0; s < curve.segment_count() && !out.hit; ++s) {
      const Eigen::Vector3d p1 = world_from_curve[fs] * curve.points_curve[static_cast<std::size_t>(s + 1)];
      double best_t = std::numeric_limits<double>::infinity();
      auto consider = [&](const SegmentEntry& e, int material) {
        if (e.hit && e.t < best_t) {
          best_t = e.t;
          out.hit = true;
          out.segment = s;
          out.fraction = e.t;
          out.normal_world = e.normal;
          out.material_id = material;
        }
      };
      for (const BoxSolid& box : boxes) consider(intersect_segment(box, p0, p1), box.material_id);
      for (const HalfSpaceSolid& hs : half_spaces) consider(intersect_segment(hs, p0, p1), hs.material_id);
      if (out.hit) out.point_world = p0 + out.fraction * (p1 - p0);
      p0 = p1;
    }
  }
}

SurfaceQuery AnalyticWorld::closest_surface(const Eigen::Vector3d& point_world) const {
  SurfaceQuery best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (const BoxSolid& box : boxes) {
    const Eigen::Vector3d p = box.world_from_box.inverse() * point_world;
    const Eigen::Vector3d& h = box.half_extents_m;
    SurfaceQuery q;
    q.material_id = box.material_id;
    const bool inside = (p.array().abs() <= h.array()).all();
    Eigen::Vector3d surface = p, normal = Eigen::Vector3d::Zero();
    if (inside) {
      int axis = 0;
      double gap = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const double g = h[k] - std::abs(p[k]);
        if (g < gap) { gap = g; axis = k; }
      }
      const double sign = p[axis] >= 0.0 ? 1.0 : -1.0;
      surface[axis] = sign * h[axis];
      normal[axis] = sign;
      q.inside = true;
      q.distance_m = gap;
    } else {
      surface = p.cwiseMax(-h).cwiseMin(h);
      q.distance_m = (p - surface).norm();
      normal = (p - surface) / q.distance_m;
    }
    q.surface_point_world = box.world_from_box * surface;
    q.normal_world = box.world_from_box.linear() * normal;
    const bool better = (q.inside && !best.inside) || (q.inside == best.inside && q.distance_m < best.distance_m);
    if (better) best = q;
  }
  for (const HalfSpaceSolid& hs : half_spaces) {
    const double s = hs.normal.dot(point_world) - hs.offset_m;
    SurfaceQuery q;
    q.material_id = hs.material_id;
    q.inside = s <= 0.0;
    q.distance_m = std::abs(s);
    q.surface_point_world = point_world - s * hs.normal;
    q.normal_world = hs.normal;
    const bool better = (q.inside && !best.inside) || (q.inside == best.inside && q.distance_m < best.distance_m);
    if (better) best = q;
  }
  if (!std::isfinite(best.distance_m)) best = SurfaceQuery{};
  return best;
}

AnalyticScene load_analytic_scene(const ConfigNode& root) {
  root.expect_only_keys({"name", "materials", "boxes", "half_spaces"});
  AnalyticScene scene;
  scene.name = root.get_or<std::string>("name", "analytic");
  const ConfigNode materials = root.child("materials");
  if (!materials.is_sequence() || materials.size() == 0) materials.fail("expected a non-empty list of materials");
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const ConfigNode m = materials[i];
    m.expect_only_keys({"name", "stiffness", "friction"});
    AnalyticMaterial material;
    material.name = m.get<std::string>("name");
    material.stiffness = m.get_in_range<double>("stiffness", 0.0, 1.5);
    material.friction = m.get_in_range_or<double>("friction", 0.0, 10.0, 0.5);
    for (const AnalyticMaterial& other : scene.materials)
      if (other.name == material.name) m.child("name").fail("duplicate material '" + material.name + "'");
    scene.materials.push_back(material);
  }
  auto material_id = [&](const ConfigNode& node) {
    const std::string name = node.as<std::string>();
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
      if (scene.materials[i].name == name) return static_cast<int>(i);
    node.fail("unknown material '" + name + "'");
  };
  if (auto boxes = root.optional_child("boxes")) {
    if (!boxes->is_sequence()) boxes->fail("expected a list of boxes");
    for (std::size_t i = 0; i < boxes->size(); ++i) {
      const ConfigNode b = (*boxes)[i];
      b.expect_only_keys({"name", "pose", "size_m", "material"});
      BoxSolid box;
      box.world_from_box = load_pose(b.child("pose"));
      const std::vector<double> size = b.get_vector("size_m", 3);
      for (int k = 0; k < 3; ++k) {
        if (!(size[static_cast<std::size_t>(k)] > 0.0)) b.child("size_m").fail("every size must be > 0");
        box.half_extents_m[k] = 0.5 * size[static_cast<std::size_t>(k)];
      }
      box.material_id = material_id(b.child("material"));
      scene.box_names.push_back(b.get_or<std::string>("name", "box" + std::to_string(i)));
      scene.world.boxes.push_back(box);
    }
  }
  if (auto half_spaces = root.optional_child("half_spaces")) {
    if (!half_spaces->is_sequence()) half_spaces->fail("expected a list of half-spaces");
    for (std::size_t i = 0; i < half_spaces->size(); ++i) {
      const ConfigNode h = (*half_spaces)[i];
      h.expect_only_keys({"normal", "offset_m", "material"});
      HalfSpaceSolid half_space;
      const std::vector<double> n = h.get_vector("normal", 3);
      half_space.normal << n[0], n[1], n[2];
      if (!(half_space.normal.norm() > 1e-9)) h.child("normal").fail("the normal must not be zero");
      half_space.normal.normalize();
      half_space.offset_m = h.get<double>("offset_m");
      half_space.material_id = material_id(h.child("material"));
      scene.world.half_spaces.push_back(half_space);
    }
  }
  if (scene.world.boxes.empty() && scene.world.half_spaces.empty()) root.fail("the scene has no solids");
  return scene;
}

AnalyticScene load_analytic_scene_file(const std::string& path) { return load_analytic_scene(load_config(path)); }

}  // namespace hx::lookup
