#include "hx/scene/curve_query.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace hx::scene {

namespace {

void log_embree_error(void* /*user*/, RTCError code, const char* message) {
  spdlog::error("embree: error {}: {}", static_cast<int>(code), message != nullptr ? message : "");
}

// Segments are tested in packets of this many rays (rtcOccluded16: one
// traversal for 16 short, coherent rays).
constexpr int kPacketWidth = 16;
// Segment i is the ray org = p_i, dir = p_{i+1} - p_i, t in [0, 1 + eps]:
// the tiny overlap keeps a hit exactly on a shared curve point from falling
// between two float-rounded segments.
constexpr float kSegmentOverlap = 1e-6f;

Eigen::Vector3d vertex(const Collider& c, int triangle, int corner) {
  return c.world_vertices[static_cast<std::size_t>(c.triangles[static_cast<std::size_t>(triangle)][corner])]
      .cast<double>();
}

}  // namespace

EmbreeDevice::EmbreeDevice(const std::string& config) : device_(rtcNewDevice(config.empty() ? nullptr : config.c_str())) {
  if (!device_) {
    throw std::runtime_error("embree: rtcNewDevice failed (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(device_.get(), log_embree_error, nullptr);
}

OccupancyGrid::OccupancyGrid(const SceneModel& model, std::size_t max_cells) {
  Eigen::AlignedBox3d bounds = model.world_bounds();
  if (bounds.isEmpty()) bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  const Eigen::Vector3d extent = bounds.sizes().cwiseMax(1e-3);
  cell_size_m_ = std::cbrt(extent.prod() / static_cast<double>(max_cells));
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / cell_size_m_)));
  while (static_cast<std::size_t>(dims_.cast<long long>().prod()) > max_cells) {  // rounding up overshot
    cell_size_m_ *= 1.01;
    for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / cell_size_m_)));
  }
  inverse_cell_size_ = 1.0 / cell_size_m_;
  origin_ = bounds.min();
  bits_.assign((cell_count() + 63) / 64, 0);
  const Eigen::Vector3d half_cell = Eigen::Vector3d::Constant(0.5 * cell_size_m_);
  for (const Collider& c : model.colliders) {
    for (const auto& t : c.triangles) {
      const Eigen::Vector3d v0 = c.world_vertices[static_cast<std::size_t>(t[0])].cast<double>();
      const Eigen::Vector3d v1 = c.world_vertices[static_cast<std::size_t>(t[1])].cast<double>();
      const Eigen::Vector3d v2 = c.world_vertices[static_cast<std::size_t>(t[2])].cast<double>();
      const Eigen::Vector3d lo = v0.cwiseMin(v1).cwiseMin(v2);
      const Eigen::Vector3d hi = v0.cwiseMax(v1).cwiseMax(v2);
      Eigen::Vector3i a, b;
      for (int k = 0; k < 3; ++k) {
        // The same monotonic cell function as may_be_occupied: a point inside
        // both a triangle's and a segment's bounds has one cell index inside
        // both index ranges, so no margin is needed.
        a[k] = std::clamp(static_cast<int>(std::floor((lo[k] - origin_[k]) * inverse_cell_size_)), 0, dims_[k] - 1);
        b[k] = std::clamp(static_cast<int>(std::floor((hi[k] - origin_[k]) * inverse_cell_size_)), 0, dims_[k] - 1);
      }
      const Eigen::Vector3d normal = (v1 - v0).cross(v2 - v0);
      const bool test_plane = (b - a).prod() > 27 && normal.norm() > 0.0;
      const double plane_reach = normal.cwiseAbs().dot(half_cell) * 1.01 + 1e-9 * normal.norm();  // margin for rounding
      for (int z = a.z(); z <= b.z(); ++z)
        for (int y = a.y(); y <= b.y(); ++y)
          for (int x = a.x(); x <= b.x(); ++x) {
            if (test_plane) {
              const Eigen::Vector3d center = origin_ + cell_size_m_ * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
              if (std::abs(normal.dot(center - v0)) > plane_reach) continue;
            }
            const std::size_t i = index(x, y, z);
            bits_[i >> 6] |= std::uint64_t{1} << (i & 63);
          }
    }
  }
}

std::size_t OccupancyGrid::occupied_count() const {
  std::size_t n = 0;
  for (std::uint64_t w : bits_) n += static_cast<std::size_t>(__builtin_popcountll(w));
  return n;
}

bool OccupancyGrid::may_be_occupied(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  int a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    const double l = std::floor((lo[k] - origin_[k]) * inverse_cell_size_);
    const double h = std::floor((hi[k] - origin_[k]) * inverse_cell_size_);
    if (h < 0.0 || l >= dims_[k]) return false;  // outside the scene: nothing there
    a[k] = std::max(0, static_cast<int>(l));
    b[k] = std::min(dims_[k] - 1, static_cast<int>(h));
  }
  for (int z = a[2]; z <= b[2]; ++z)
    for (int y = a[1]; y <= b[1]; ++y)
      for (int x = a[0]; x <= b[0]; ++x)
        if (test(index(x, y, z))) return true;
  return false;
}

CurveScene::CurveScene(const SceneModel& model) : model_(model), occupancy_(model) {
  const auto start = std::chrono::steady_clock::now();
  scene_ = EmbreeScene(rtcNewScene(device_.get()));
  rtcSetSceneBuildQuality(scene_.get(), RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene_.get(), RTC_SCENE_FLAG_ROBUST);
  for (std::size_t id = 0; id < model.colliders.size(); ++id) {
    const Collider& c = model.colliders[id];
    EmbreeGeometry geometry(rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
    rtcSetGeometryBuildQuality(geometry.get(), RTC_BUILD_QUALITY_HIGH);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                                                 RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                                 c.world_vertices.size()));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0,
                                                                   RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                                   c.triangles.size()));
    if (vertices == nullptr || indices == nullptr) throw std::runtime_error("embree: buffer allocation failed");
    for (std::size_t v = 0; v < c.world_vertices.size(); ++v)
      std::memcpy(vertices + 3 * v, c.world_vertices[v].data(), 3 * sizeof(float));
    for (std::size_t t = 0; t < c.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) indices[3 * t + k] = static_cast<unsigned>(c.triangles[t][k]);
    rtcCommitGeometry(geometry.get());
    rtcAttachGeometryByID(scene_.get(), geometry.get(), static_cast<unsigned>(id));
    // The scene now holds its own reference; ours is released here.
  }
  rtcCommitScene(scene_.get());
  if (rtcGetDeviceError(device_.get()) != RTC_ERROR_NONE) throw std::runtime_error("embree: scene build failed");
  world_bounds_ = model.world_bounds();
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("scene: Embree BVH over {} colliders + occupancy grid ({} of {} cells of {:.3f} m) built in {:.3f} s",
               model.colliders.size(), occupancy_.occupied_count(), occupancy_.cell_count(), occupancy_.cell_size_m(),
               build_seconds_);
}

CurveQueryWorkspace::CurveQueryWorkspace(std::size_t max_points_per_curve)
    : world_points_(max_points_per_curve) {}

bool intersect_segment_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& v0,
                                const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, double& s) {
  const Eigen::Vector3d dir = b - a;
  const Eigen::Vector3d e1 = v1 - v0;
  const Eigen::Vector3d e2 = v2 - v0;
  const Eigen::Vector3d p = dir.cross(e2);
  const double det = e1.dot(p);
  if (det == 0.0) return false;  // segment parallel to the triangle's plane
  const double inv_det = 1.0 / det;
  const Eigen::Vector3d tv = a - v0;
  const double u = tv.dot(p) * inv_det;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = tv.cross(e1);
  const double v = dir.dot(q) * inv_det;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = e2.dot(q) * inv_det;
  if (t < 0.0 || t > 1.0) return false;
  s = t;
  return true;
}

bool query_curve(const CurveScene& scene, const CurveView& curve, CurveQueryWorkspace& workspace, CurveHit& hit) {
  hit = CurveHit{};
  const std::size_t n = curve.point_count;
  if (n < 2 || n > workspace.world_points_.size() || curve.local_points == nullptr) return false;
  Eigen::Vector3d* world = workspace.world_points_.data();
  Eigen::AlignedBox3d curve_bounds;
  for (std::size_t i = 0; i < n; ++i) {
    world[i] = curve.world_from_curve * curve.local_points[i];
    curve_bounds.extend(world[i]);
  }
  // Broadphase: a curve outside the scene's bounds cannot hit.
  if (!curve_bounds.intersects(scene.world_bounds())) return true;

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRay16 packet;
  alignas(64) int valid[kPacketWidth];
  // Broadphase: a packet of consecutive segments whose bounds meet only empty
  // occupancy cells cannot hit anything and is skipped untraced.
  const OccupancyGrid& occupancy = scene.occupancy();
  const std::size_t segment_count = n - 1;
  for (std::size_t first = 0; first < segment_count; first += kPacketWidth) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kPacketWidth, segment_count - first));
    Eigen::Vector3d lo = world[first], hi = world[first];
    for (int k = 1; k <= lanes; ++k) {
      lo = lo.cwiseMin(world[first + static_cast<std::size_t>(k)]);
      hi = hi.cwiseMax(world[first + static_cast<std::size_t>(k)]);
    }
    if (!occupancy.may_be_occupied(lo, hi)) continue;
    // Phase 1: which of these segments meet the scene at all (any-hit).
    for (int k = 0; k < kPacketWidth; ++k) {
      const bool active = k < lanes;
      valid[k] = active ? -1 : 0;
      const std::size_t segment = first + static_cast<std::size_t>(active ? k : 0);
      const Eigen::Vector3d& a = world[segment];
      const Eigen::Vector3d& b = world[segment + 1];
      packet.org_x[k] = static_cast<float>(a.x());
      packet.org_y[k] = static_cast<float>(a.y());
      packet.org_z[k] = static_cast<float>(a.z());
      packet.dir_x[k] = static_cast<float>(b.x() - a.x());
      packet.dir_y[k] = static_cast<float>(b.y() - a.y());
      packet.dir_z[k] = static_cast<float>(b.z() - a.z());
      packet.tnear[k] = 0.0f;
      packet.tfar[k] = 1.0f + kSegmentOverlap;
      packet.time[k] = 0.0f;
      packet.mask[k] = 0xFFFFFFFFu;
      packet.id[k] = static_cast<unsigned>(k);
      packet.flags[k] = 0;
    }
    rtcOccluded16(valid, scene.rtc_scene(), &context, &packet);
    // Phase 2: in curve order, the nearest hit of the first occluded segment.
    for (int k = 0; k < lanes; ++k) {
      if (packet.tfar[k] >= 0.0f) continue;  // not occluded: rtcOccluded sets tfar = -inf on a hit
      RTCRayHit ray_hit;
      ray_hit.ray.org_x = packet.org_x[k];
      ray_hit.ray.org_y = packet.org_y[k];
      ray_hit.ray.org_z = packet.org_z[k];
      ray_hit.ray.dir_x = packet.dir_x[k];
      ray_hit.ray.dir_y = packet.dir_y[k];
      ray_hit.ray.dir_z = packet.dir_z[k];
      ray_hit.ray.tnear = 0.0f;
      ray_hit.ray.tfar = 1.0f + kSegmentOverlap;
      ray_hit.ray.time = 0.0f;
      ray_hit.ray.mask = 0xFFFFFFFFu;
      ray_hit.ray.id = 0;
      ray_hit.ray.flags = 0;
      ray_hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      ray_hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      RTCIntersectContext single;
      rtcInitIntersectContext(&single);
      rtcIntersect1(scene.rtc_scene(), &single, &ray_hit);
      if (ray_hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;  // float disagreement: keep scanning
      const std::size_t segment = first + static_cast<std::size_t>(k);
      const Collider& collider = scene.model().colliders[ray_hit.hit.geomID];
      const int triangle = static_cast<int>(ray_hit.hit.primID);
      const Eigen::Vector3d& a = world[segment];
      const Eigen::Vector3d& b = world[segment + 1];
      const Eigen::Vector3d v0 = vertex(collider, triangle, 0);
      const Eigen::Vector3d v1 = vertex(collider, triangle, 1);
      const Eigen::Vector3d v2 = vertex(collider, triangle, 2);
      // Refine in double on the same triangle (Embree's t is float).
      double s = static_cast<double>(ray_hit.ray.tfar);
      intersect_segment_triangle(a, b, v0, v1, v2, s);
      s = std::clamp(s, 0.0, 1.0);
      Eigen::Vector3d normal = (v1 - v0).cross(v2 - v0);
      const double length = normal.norm();
      normal = length > 0.0 ? Eigen::Vector3d(normal / length) : Eigen::Vector3d::UnitZ();
      if (normal.dot(b - a) > 0.0) normal = -normal;
      hit.hit = true;
      hit.segment = static_cast<int>(segment);
      hit.fraction = s;
      hit.point_world = a + s * (b - a);
      hit.normal_world = normal;
      hit.collider_id = static_cast<int>(ray_hit.hit.geomID);
      hit.material_id = collider.material_id;
      hit.triangle_index = triangle;
      return true;
    }
  }
  return true;
}

bool intersect_segment_cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const MovingBox& cylinder, double& s,
                                Eigen::Vector3d& normal_world) {
  const Eigen::Vector3d p = cylinder.box_from_world * a, d = cylinder.box_from_world.linear() * (b - a);
  const double r = cylinder.half_size_m.x(), hz = cylinder.half_size_m.z();
  const double radial = p.head<2>().norm();
  if (radial <= r && std::abs(p.z()) <= hz) {  // starts inside: out through the nearest surface
    const Eigen::Vector3d n = r - radial < hz - std::abs(p.z()) && radial > 0.0
                                  ? Eigen::Vector3d(p.x() / radial, p.y() / radial, 0.0)
                                  : Eigen::Vector3d(0.0, 0.0, p.z() >= 0.0 ? 1.0 : -1.0);
    s = 0.0;
    normal_world = cylinder.world_from_box.linear() * n;
    return true;
  }
  // The side: |p.xy + t d.xy|^2 <= r^2, a t interval (all t when parallel and within).
  double side_enter = -std::numeric_limits<double>::infinity(), side_leave = std::numeric_limits<double>::infinity();
  const double qa = d.head<2>().squaredNorm(), qb = p.head<2>().dot(d.head<2>()), qc = radial * radial - r * r;
  if (qa == 0.0) {
    if (qc > 0.0) return false;
  } else {
    const double discriminant = qb * qb - qa * qc;
    if (discriminant < 0.0) return false;
    const double root = std::sqrt(discriminant);
    side_enter = (-qb - root) / qa;
    side_leave = (-qb + root) / qa;
  }
  // The caps: |p.z + t d.z| <= hz.
  double cap_enter = -std::numeric_limits<double>::infinity(), cap_leave = std::numeric_limits<double>::infinity();
  if (d.z() == 0.0) {
    if (std::abs(p.z()) > hz) return false;
  } else {
    cap_enter = (-hz - p.z()) / d.z();
    cap_leave = (hz - p.z()) / d.z();
    if (cap_enter > cap_leave) std::swap(cap_enter, cap_leave);
  }
  const double enter = std::max(side_enter, cap_enter), leave = std::min({side_leave, cap_leave, 1.0});
  if (!(enter > 0.0) || enter > leave) return false;  // behind, beyond the segment, or only a touch at s = 0
  const Eigen::Vector3d q = p + enter * d;
  const Eigen::Vector3d n = side_enter >= cap_enter ? Eigen::Vector3d(q.x(), q.y(), 0.0).normalized()
                                                    : Eigen::Vector3d(0.0, 0.0, d.z() > 0.0 ? -1.0 : 1.0);
  s = enter;
  normal_world = cylinder.world_from_box.linear() * n;
  return true;
}

bool intersect_segment_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const MovingBox& box, double& s,
                           Eigen::Vector3d& normal_world) {
  if (box.cylinder) return intersect_segment_cylinder(a, b, box, s, normal_world);
  const Eigen::Vector3d p = box.box_from_world * a, d = box.box_from_world.linear() * (b - a);
  const Eigen::Vector3d& h = box.half_size_m;
  if ((p.array().abs() <= h.array()).all()) {  // starts inside: out through the nearest face
    Eigen::Index axis = 0;
    (h - p.cwiseAbs()).minCoeff(&axis);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = p[axis] >= 0.0 ? 1.0 : -1.0;
    s = 0.0;
    normal_world = box.world_from_box.linear() * n;
    return true;
  }
  double enter = 0.0, leave = 1.0;
  int enter_axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(p[k]) > h[k]) return false;  // parallel to this slab and outside it
      continue;
    }
    double t0 = (-h[k] - p[k]) / d[k], t1 = (h[k] - p[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > enter) {
      enter = t0;
      enter_axis = k;
    }
    leave = std::min(leave, t1);
    if (enter > leave) return false;
  }
  if (enter_axis < 0) return false;  // outside at s = 0 yet entering at 0: only a touch
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[enter_axis] = d[enter_axis] > 0.0 ? -1.0 : 1.0;  // the face it enters through
  s = enter;
  normal_world = box.world_from_box.linear() * n;
  return true;
}

void query_curve_boxes(const CurveView& curve, const MovingBox* boxes, std::size_t box_count, CurveHit& hit) {
  const std::size_t n = curve.point_count;
  if (box_count == 0 || n < 2 || n > 128 || curve.local_points == nullptr) return;
  // Segments up to the static hit's only: a box met later changes nothing.
  const std::size_t last = hit.hit ? static_cast<std::size_t>(hit.segment) : n - 2;
  Eigen::Vector3d a = curve.world_from_curve * curve.local_points[0];
  for (std::size_t i = 0; i <= last; ++i) {
    const Eigen::Vector3d b = curve.world_from_curve * curve.local_points[i + 1];
    double best = 2.0;
    Eigen::Vector3d best_normal = Eigen::Vector3d::Zero();
    const MovingBox* best_box = nullptr;
    const Eigen::Vector3d ab = b - a;
    const double length2 = ab.squaredNorm();
    for (std::size_t k = 0; k < box_count; ++k) {
      // Broadphase: the segment's distance to the box's centre against its bounding sphere.
      const Eigen::Vector3d c = boxes[k].world_from_box.translation();
      const double t = length2 > 0.0 ? std::clamp((c - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
      if ((a + t * ab - c).squaredNorm() > boxes[k].bounding_radius_m * boxes[k].bounding_radius_m) continue;
      double s = 0.0;
      Eigen::Vector3d normal;
      if (intersect_segment_box(a, b, boxes[k], s, normal) && s < best) {
        best = s;
        best_normal = normal;
        best_box = &boxes[k];
      }
    }
    if (best_box != nullptr && (!hit.hit || i < static_cast<std::size_t>(hit.segment) || best < hit.fraction)) {
      if (best_normal.dot(b - a) > 0.0) best_normal = -best_normal;  // facing the segment's start
      hit.hit = true;
      hit.segment = static_cast<int>(i);
      hit.fraction = best;
      hit.point_world = a + best * (b - a);
      hit.normal_world = best_normal;
      hit.material_id = best_box->material_id;
      hit.collider_id = -1;
      hit.triangle_index = -1;
      hit.object_index = best_box->object_index;
      return;
    }
    if (best_box != nullptr) return;  // on the static hit's segment, after it
    a = b;
  }
}

int query_curves(const CurveScene& scene, const std::array<CurveView, kFingerCount>& curves,
                 CurveQueryWorkspace& workspace, std::array<CurveHit, kFingerCount>& hits) {
  int failures = 0;
  for (int f = 0; f < kFingerCount; ++f)
    if (!query_curve(scene, curves[static_cast<std::size_t>(f)], workspace, hits[static_cast<std::size_t>(f)]))
      ++failures;
  return failures;
}

}  // namespace hx::scene
