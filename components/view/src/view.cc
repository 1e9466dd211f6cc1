#include "hx/view/view.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace hx::view {

namespace {

// Line widths in pixels: the strings widest, so that each stays visible and
// coloured at the workspace's view, then the devices' outlines.
constexpr double kStringPx = 4.0;
constexpr double kDevicePx = 3.0;
constexpr double kFramePx = 2.0;
// The wrench request's arrow: 1 cm per newton (30 N, the gateway's limit: 30 cm).
constexpr double kArrowMPerN = 0.01;
constexpr double kArrowMinM = 0.04;
constexpr double kArrowMinN = 0.05;

foxglove::base::Pose identity_pose() {
  foxglove::base::Pose p;
  p.orientation().w(1.0);
  return p;
}

foxglove::Point3 point(const Eigen::Vector3d& v) {
  foxglove::Point3 p;
  p.x(v.x());
  p.y(v.y());
  p.z(v.z());
  return p;
}

foxglove::base::Color rgba(double r, double g, double b, double a) {
  foxglove::base::Color c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

foxglove::SceneEntity entity(const std::string& id, const std::string& frame, int64_t stamp_ns) {
  foxglove::SceneEntity e;
  e.timestamp(to_time(stamp_ns));
  e.frame_id(frame);
  e.id(id);
  e.frame_locked(true);
  return e;
}

foxglove::SpherePrimitive sphere(const Eigen::Vector3d& centre, double diameter, const foxglove::base::Color& color) {
  foxglove::SpherePrimitive s;
  s.pose(identity_pose());
  s.pose().position().x(centre.x());
  s.pose().position().y(centre.y());
  s.pose().position().z(centre.z());
  s.size().x(diameter);
  s.size().y(diameter);
  s.size().z(diameter);
  s.color(color);
  return s;
}

// thickness in metres, or in pixels when `pixels` (scale_invariant: the
// devices' lines stay visible however far the camera is).
foxglove::LinePrimitive line(foxglove::LineType type, double thickness, const foxglove::base::Color& color,
                             bool pixels = false) {
  foxglove::LinePrimitive l;
  l.type(type);
  l.pose(identity_pose());
  l.thickness(thickness);
  l.scale_invariant(pixels);
  l.color(color);
  return l;
}

// A few distinct, muted colours, by material id.
foxglove::base::Color material_color(int id) {
  static const double palette[][3] = {{0.62, 0.60, 0.55}, {0.55, 0.42, 0.30}, {0.36, 0.48, 0.62},
                                      {0.60, 0.36, 0.36}, {0.40, 0.58, 0.42}, {0.58, 0.52, 0.30},
                                      {0.50, 0.40, 0.60}, {0.35, 0.55, 0.58}};
  const auto& c = palette[static_cast<std::size_t>(std::max(id, 0)) % (sizeof(palette) / sizeof(palette[0]))];
  return rgba(c[0], c[1], c[2], 1.0);
}

}  // namespace

foxglove::Time to_time(int64_t stamp_ns) {
  foxglove::Time t;
  const int64_t ns = std::max<int64_t>(stamp_ns, 0);
  t.sec(static_cast<uint32_t>(ns / 1'000'000'000));
  t.nsec(static_cast<uint32_t>(ns % 1'000'000'000));
  return t;
}

DisplayMesh cluster_vertices(const scene::Collider& collider, double cell_m) {
  DisplayMesh out;
  out.name = collider.name;
  out.material_id = collider.material_id;
  out.cell_m = cell_m;
  const double inv = 1.0 / cell_m;
  std::unordered_map<uint64_t, uint32_t> cell_index;
  std::vector<Eigen::Vector3d> sum;
  std::vector<uint32_t> count;
  std::vector<uint32_t> cluster_of(collider.world_vertices.size());
  cell_index.reserve(collider.world_vertices.size());
  for (std::size_t i = 0; i < collider.world_vertices.size(); ++i) {
    const Eigen::Vector3d v = collider.world_vertices[i].cast<double>();
    // 21 bits per axis: +-1 M cells (+-2 km at 2 mm), ample for a lab scene.
    const auto key_of = [&](double x) { return static_cast<uint64_t>(static_cast<int64_t>(std::floor(x * inv)) + (1 << 20)) & 0x1FFFFF; };
    const uint64_t key = key_of(v.x()) | key_of(v.y()) << 21 | key_of(v.z()) << 42;
    const auto [it, fresh] = cell_index.emplace(key, static_cast<uint32_t>(sum.size()));
    if (fresh) {
      sum.emplace_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    sum[it->second] += v;
    ++count[it->second];
    cluster_of[i] = it->second;
  }
  // Only the clusters a kept triangle uses become vertices.
  std::vector<int64_t> vertex_of(sum.size(), -1);
  std::unordered_map<uint64_t, bool> seen;  // a triangle kept once (sorted cluster triple)
  for (const Eigen::Vector3i& t : collider.triangles) {
    const uint32_t a = cluster_of[static_cast<std::size_t>(t[0])], b = cluster_of[static_cast<std::size_t>(t[1])],
                   c = cluster_of[static_cast<std::size_t>(t[2])];
    if (a == b || b == c || a == c) continue;  // collapsed
    std::array<uint64_t, 3> s{a, b, c};
    std::sort(s.begin(), s.end());
    if (s[2] < (1u << 21)) {
      if (!seen.emplace(s[0] | s[1] << 21 | s[2] << 42, true).second) continue;
    }
    for (const uint32_t k : {a, b, c}) {
      if (vertex_of[k] < 0) {
        vertex_of[k] = static_cast<int64_t>(out.vertices.size());
        out.vertices.push_back((sum[k] / count[k]).cast<float>());
      }
      out.indices.push_back(static_cast<uint32_t>(vertex_of[k]));
    }
  }
  return out;
}

DecimatedScene decimate_scene(const scene::SceneModel& model, std::size_t max_triangles, double min_cell_m) {
  DecimatedScene out;
  out.triangles_in = model.triangle_count();
  for (double fraction = 1.0 / 1024.0;; fraction *= 2.0) {
    out.meshes.clear();
    out.triangles_out = 0;
    for (const scene::Collider& c : model.colliders) {
      const double cell = std::max(min_cell_m, fraction * c.world_bounds.diagonal().norm());
      DisplayMesh m = cluster_vertices(c, cell);
      out.triangles_out += m.indices.size() / 3;
      if (!m.indices.empty()) out.meshes.push_back(std::move(m));
    }
    out.relative_cell = fraction;
    if (out.triangles_out <= max_triangles || fraction >= 1.0) return out;
  }
}

foxglove::SceneUpdate scene_update(const DecimatedScene& scene, const std::vector<scene::Material>& materials,
                                   int64_t stamp_ns) {
  foxglove::SceneUpdate update;
  foxglove::SceneEntityDeletion clear;
  clear.timestamp(to_time(stamp_ns));
  clear.type(foxglove::ALL);
  update.deletions().push_back(clear);
  // One entity per material, its meshes in one triangle list: a viewer
  // draws a handful of lists, not a thousand (software WebGL in a browser
  // test drew 3 frames/s with one entity per collider).
  std::vector<int> ids;
  for (const DisplayMesh& m : scene.meshes)
    if (std::find(ids.begin(), ids.end(), m.material_id) == ids.end()) ids.push_back(m.material_id);
  std::sort(ids.begin(), ids.end());
  for (const int id : ids) {
    const std::string name = id >= 0 && static_cast<std::size_t>(id) < materials.size()
                                 ? materials[static_cast<std::size_t>(id)].name
                                 : std::to_string(id);
    foxglove::SceneEntity e = entity("scene/" + name, "world", stamp_ns);
    foxglove::TriangleListPrimitive t;
    t.pose(identity_pose());
    t.color(material_color(id));
    std::size_t colliders = 0;
    for (const DisplayMesh& m : scene.meshes) {
      if (m.material_id != id) continue;
      ++colliders;
      const auto base = static_cast<uint32_t>(t.points().size());
      for (const Eigen::Vector3f& v : m.vertices) t.points().push_back(point(v.cast<double>()));
      for (const uint32_t i : m.indices) t.indices().push_back(base + i);
    }
    foxglove::KeyValuePair material, count;
    material.key("material");
    material.value(name);
    count.key("colliders");
    count.value(std::to_string(colliders));
    e.metadata().push_back(material);
    e.metadata().push_back(count);
    e.triangles().push_back(std::move(t));
    update.entities().push_back(std::move(e));
  }
  return update;
}

foxglove::base::Color tension_color(double tension_n, double tension_min_n, double tension_max_n) {
  const double span = tension_max_n - tension_min_n;
  double u = span > 0.0 ? (tension_n - tension_min_n) / span : 0.0;
  u = std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 0.0;
  // blue (0) -> green (0.5) -> red (1)
  const double r = std::clamp(2.0 * u - 1.0, 0.0, 1.0), b = std::clamp(1.0 - 2.0 * u, 0.0, 1.0);
  return rgba(r, 1.0 - r - b, b, 1.0);
}

foxglove::base::Color platform_color(std::size_t k) {
  static const double palette[kDeviceColors][3] = {{0.95, 0.75, 0.20}, {0.85, 0.35, 0.85}, {0.30, 0.85, 0.85},
                                                    {0.95, 0.45, 0.25}, {0.55, 0.85, 0.30}, {0.55, 0.55, 1.00}};
  const auto& c = palette[k % kDeviceColors];
  return rgba(c[0], c[1], c[2], 1.0);
}

foxglove::base::Color hand_color(std::size_t k) {
  static const double palette[kDeviceColors][3] = {{0.95, 0.80, 0.65}, {0.60, 0.80, 1.00}, {0.80, 1.00, 0.60},
                                                    {1.00, 0.65, 0.80}, {0.85, 0.70, 1.00}, {1.00, 0.95, 0.55}};
  const auto& c = palette[k % kDeviceColors];
  return rgba(c[0], c[1], c[2], 1.0);
}

namespace {

foxglove::TextPrimitive label(const std::string& text, const Eigen::Vector3d& at, const foxglove::base::Color& color) {
  foxglove::TextPrimitive t;
  t.pose(identity_pose());
  t.pose().position().x(at.x());
  t.pose().position().y(at.y());
  t.pose().position().z(at.z());
  t.billboard(true);
  t.font_size(14.0);
  t.scale_invariant(true);
  t.color(color);
  t.text(text);
  return t;
}

// A device colour lighter, for the lines that surround (a platform's frame).
foxglove::base::Color toward_grey(const foxglove::base::Color& c) {
  return rgba(0.5 * c.r() + 0.35, 0.5 * c.g() + 0.35, 0.5 * c.b() + 0.35, 1.0);
}

// The force the scene asks for (hx/cable/{p}/wrench_request, platform frame)
// as an arrow from the effector's centre: kArrowMPerN long, at least
// kArrowMinM; no arrow below kArrowMinN (the entity still replaces the last one).
foxglove::SceneEntity wrench_arrow(const std::string& prefix, const Eigen::Vector3d& at, const Eigen::Vector3d& force_n,
                                   int64_t stamp_ns) {
  foxglove::SceneEntity e = entity(prefix + "/wrench", prefix, stamp_ns);
  const double n = force_n.norm();
  foxglove::KeyValuePair kv;
  kv.key("force N");
  kv.value(std::isfinite(n) ? std::to_string(n) : "-");
  e.metadata().push_back(kv);
  if (!(n >= kArrowMinN) || !force_n.allFinite()) return e;
  foxglove::ArrowPrimitive a;
  a.pose(identity_pose());
  a.pose().position().x(at.x());
  a.pose().position().y(at.y());
  a.pose().position().z(at.z());
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), force_n / n);
  a.pose().orientation().x(q.x());
  a.pose().orientation().y(q.y());
  a.pose().orientation().z(q.z());
  a.pose().orientation().w(q.w());
  const double length = std::max(kArrowMinM, kArrowMPerN * n);
  a.head_length(0.25 * length);
  a.shaft_length(0.75 * length);
  a.shaft_diameter(0.012);
  a.head_diameter(0.032);
  a.color(rgba(1.0, 0.1, 0.75, 1.0));  // pink: no tension's, no device's colour
  e.arrows().push_back(a);
  return e;
}

void add_platform(const LiveInputs::Platform& in, const foxglove::base::Color& color, int64_t stamp_ns,
                  foxglove::SceneUpdate& update) {
  const tension::Geometry& g = *in.geometry;
  const std::string prefix = "platform_" + in.name;
  const std::string frame_id = prefix;  // hx::frames::platform

  // The frame: the box's 12 edges between the anchors (A1..A8 at (+-a, +-b, +-c)).
  foxglove::SceneEntity frame = entity(prefix + "/frame", frame_id, stamp_ns);
  foxglove::LinePrimitive edges = line(foxglove::LINE_LIST, kFramePx, toward_grey(color), true);
  const double a = g.half_width_x_m, b = g.half_width_y_m, c = g.half_width_z_m;
  for (int axis = 0; axis < 3; ++axis)
    for (const double s1 : {-1.0, 1.0})
      for (const double s2 : {-1.0, 1.0}) {
        Eigen::Vector3d p, q;
        if (axis == 0) p = {-a, s1 * b, s2 * c}, q = {a, s1 * b, s2 * c};
        if (axis == 1) p = {s1 * a, -b, s2 * c}, q = {s1 * a, b, s2 * c};
        if (axis == 2) p = {s1 * a, s2 * b, -c}, q = {s1 * a, s2 * b, c};
        edges.points().push_back(point(p));
        edges.points().push_back(point(q));
      }
  frame.lines().push_back(std::move(edges));
  frame.texts().push_back(label("platform " + in.name, Eigen::Vector3d(-a, -b, c + 0.03), color));
  update.entities().push_back(std::move(frame));

  if (!in.effector) return;
  const std::array<Eigen::Vector3d, tension::kStringCount> attach = tension::attachment_points(g, *in.effector);
  foxglove::SceneEntity strings = entity(prefix + "/strings", frame_id, stamp_ns);
  for (int i = 0; i < tension::kStringCount; ++i) {
    const auto is = static_cast<std::size_t>(i);
    const double t = in.tension_n ? (*in.tension_n)[is] : std::nan("");
    foxglove::LinePrimitive s = line(foxglove::LINE_STRIP, kStringPx,
                                     in.tension_n ? tension_color(t, g.tension_min_n, g.tension_max_n)
                                                  : rgba(0.6, 0.6, 0.6, 1.0),
                                     true);
    s.points().push_back(point(g.frame_anchor[is]));
    s.points().push_back(point(attach[is]));
    strings.lines().push_back(std::move(s));
    foxglove::KeyValuePair kv;
    kv.key("string " + std::to_string(i + 1) + " N");
    kv.value(std::isfinite(t) ? std::to_string(t) : "-");
    strings.metadata().push_back(kv);
  }
  // The colour scale's ends, for a viewer's legend (Tmin blue .. Tmax red).
  for (const auto& [key, value] : {std::pair{"tension_min_n", g.tension_min_n}, std::pair{"tension_max_n", g.tension_max_n}}) {
    foxglove::KeyValuePair kv;
    kv.key(key);
    kv.value(std::to_string(value));
    strings.metadata().push_back(kv);
  }
  update.entities().push_back(std::move(strings));
  if (in.wrench_force_n) update.entities().push_back(wrench_arrow(prefix, in.effector->position_m, *in.wrench_force_n, stamp_ns));

  // The effector circle (its plane: the effector's local x-z, docs in geometry.h).
  foxglove::SceneEntity circle = entity(prefix + "/effector", frame_id, stamp_ns);
  foxglove::LinePrimitive ring = line(foxglove::LINE_LOOP, kDevicePx, color, true);
  const Eigen::Matrix3d r = in.effector->orientation.toRotationMatrix();
  for (int k = 0; k < 48; ++k) {
    const double phi = 2.0 * M_PI * k / 48.0;
    ring.points().push_back(point(in.effector->position_m +
                                  in.effector->grasp_radius_m * (std::cos(phi) * r.col(0) + std::sin(phi) * r.col(2))));
  }
  circle.lines().push_back(std::move(ring));
  circle.spheres().push_back(sphere(in.effector->position_m, 0.01, color));
  update.entities().push_back(std::move(circle));
}

void add_hand(const LiveInputs::Hand& in, const foxglove::base::Color& color, int64_t stamp_ns,
              foxglove::SceneUpdate& update) {
  const std::string prefix = "hand_" + in.name;
  foxglove::SceneEntity model = entity(prefix + "/model", "world", stamp_ns);
  foxglove::LinePrimitive palm = line(foxglove::LINE_LOOP, kDevicePx, color, true);
  foxglove::LinePrimitive fingers = line(foxglove::LINE_LIST, kDevicePx, color, true);
  Eigen::Vector3d top = Eigen::Vector3d::Zero();
  for (const LiveInputs::Finger& f : in.fingers) {
    palm.points().push_back(point(f.base_world));
    fingers.points().push_back(point(f.base_world));
    fingers.points().push_back(point(f.fingertip_world));
    top += f.base_world / kFingers;
  }
  model.lines().push_back(std::move(palm));
  model.lines().push_back(std::move(fingers));
  model.texts().push_back(label("hand " + in.name, top + Eigen::Vector3d(0.0, 0.0, 0.06), color));
  update.entities().push_back(std::move(model));
  foxglove::SceneEntity curves = entity(prefix + "/curves", "world", stamp_ns);
  foxglove::SceneEntity hits = entity(prefix + "/hits", "world", stamp_ns);
  foxglove::SceneEntity proxies = entity(prefix + "/god_objects", "world", stamp_ns);
  for (const LiveInputs::Finger& f : in.fingers) {
    foxglove::LinePrimitive l = line(foxglove::LINE_STRIP, kFramePx, color, true);
    for (const Eigen::Vector3d& p : f.curve_world) l.points().push_back(point(p));
    if (!l.points().empty()) curves.lines().push_back(std::move(l));
    curves.spheres().push_back(sphere(f.fingertip_world, 0.008, rgba(0.9, 0.9, 0.95, 1.0)));
    if (f.hit_world) hits.spheres().push_back(sphere(*f.hit_world, 0.010, rgba(1.0, 0.25, 0.2, 1.0)));
    if (f.proxy_world) proxies.spheres().push_back(sphere(*f.proxy_world, 0.016, rgba(0.3, 1.0, 0.4, 0.5)));
  }
  update.entities().push_back(std::move(curves));
  update.entities().push_back(std::move(hits));
  update.entities().push_back(std::move(proxies));
}

void add_objects(const std::vector<LiveInputs::Object>& objects, bool live, int64_t stamp_ns,
                 foxglove::SceneUpdate& update) {
  if (objects.empty()) return;
  const foxglove::base::Color color = live ? rgba(0.35, 0.72, 0.95, 0.9) : rgba(0.5, 0.5, 0.5, 0.6);
  foxglove::SceneEntity e = entity("world/objects", "world", stamp_ns);
  for (const LiveInputs::Object& o : objects) {
    // A cube, or a cylinder (Foxglove's stands on its z, as hx_world's).
    foxglove::base::Pose pose = identity_pose();
    const Eigen::Vector3d t = o.world_from_object.translation();
    const Eigen::Quaterniond q(o.world_from_object.linear());
    pose.position().x(t.x());
    pose.position().y(t.y());
    pose.position().z(t.z());
    pose.orientation().x(q.x());
    pose.orientation().y(q.y());
    pose.orientation().z(q.z());
    pose.orientation().w(q.w());
    if (o.cylinder) {
      foxglove::CylinderPrimitive c;
      c.pose(pose);
      c.size().x(o.size_m.x());
      c.size().y(o.size_m.y());
      c.size().z(o.size_m.z());
      c.bottom_scale(1.0);
      c.top_scale(1.0);
      c.color(color);
      e.cylinders().push_back(std::move(c));
    } else {
      foxglove::CubePrimitive c;
      c.pose(pose);
      c.size().x(o.size_m.x());
      c.size().y(o.size_m.y());
      c.size().z(o.size_m.z());
      c.color(color);
      e.cubes().push_back(std::move(c));
    }
    e.texts().push_back(label(o.name, t + Eigen::Vector3d(0.0, 0.0, 0.5 * o.size_m.norm() + 0.02), color));
  }
  foxglove::KeyValuePair kv;
  kv.key("live");
  kv.value(live ? "true" : "false");
  e.metadata().push_back(kv);
  update.entities().push_back(std::move(e));
}

foxglove::FrameTransform transform(const std::string& parent, const std::string& child, const Eigen::Isometry3d& x,
                                   int64_t stamp_ns) {
  foxglove::FrameTransform t;
  t.timestamp(to_time(stamp_ns));
  t.parent_frame_id(parent);
  t.child_frame_id(child);
  t.translation().x(x.translation().x());
  t.translation().y(x.translation().y());
  t.translation().z(x.translation().z());
  const Eigen::Quaterniond q(x.linear());
  t.rotation().x(q.x());
  t.rotation().y(q.y());
  t.rotation().z(q.z());
  t.rotation().w(q.w());
  return t;
}

}  // namespace

foxglove::SceneUpdate live_update(const LiveInputs& in, int64_t stamp_ns) {
  foxglove::SceneUpdate update;
  for (std::size_t k = 0; k < in.platforms.size(); ++k) add_platform(in.platforms[k], platform_color(k), stamp_ns, update);
  for (std::size_t k = 0; k < in.hands.size(); ++k) add_hand(in.hands[k], hand_color(k), stamp_ns, update);
  add_objects(in.objects, in.objects_live, stamp_ns, update);
  return update;
}

foxglove::FrameTransforms frame_transforms(
    const std::vector<FrameLink>& tree,
    const std::vector<std::pair<std::string, std::optional<Eigen::Isometry3d>>>& platforms_from_effector,
    int64_t stamp_ns) {
  foxglove::FrameTransforms out;
  for (const FrameLink& link : tree)
    out.transforms().push_back(transform(link.parent, link.child, link.parent_from_child, stamp_ns));
  for (const auto& [name, platform_from_effector] : platforms_from_effector) {
    DeviceNames d;
    d.platform = name;
    const std::string platform = frames::platform(d);
    const bool placed = std::any_of(tree.begin(), tree.end(), [&](const FrameLink& l) { return l.child == platform; });
    if (!placed) out.transforms().push_back(transform(frames::kWorld, platform, Eigen::Isometry3d::Identity(), stamp_ns));
    if (platform_from_effector)
      out.transforms().push_back(transform(platform, frames::effector(d), *platform_from_effector, stamp_ns));
  }
  return out;
}

std::string device_list_error(std::string_view option, const std::vector<std::string>& names) {
  const std::string o(option);
  if (names.empty()) return o + ": at least one device name";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (const std::string e = device_name_error(names[i]); !e.empty()) return o + ": '" + names[i] + "': " + e;
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) != names.begin() + static_cast<std::ptrdiff_t>(i))
      return o + ": '" + names[i] + "' is given twice";
  }
  return "";
}

}  // namespace hx::view
