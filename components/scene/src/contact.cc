#include "hx/scene/contact.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <spdlog/spdlog.h>

#include "hx/scene/curve_query.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

namespace hx::scene {

struct ContactScene::Impl {
  std::vector<std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>> meshes;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::size_t triangle_count = 0;
};

struct ContactWorkspace::Impl {
  std::shared_ptr<fcl::Sphered> sphere = std::make_shared<fcl::Sphered>(0.01);
  std::shared_ptr<fcl::Capsuled> capsule = std::make_shared<fcl::Capsuled>(0.01, 0.0);
  fcl::CollisionObjectd sphere_object{sphere};
  fcl::CollisionObjectd capsule_object{capsule};
  fcl::CollisionRequestd collision_request{64, true};
  fcl::CollisionResultd collision_result;
  fcl::DistanceRequestd distance_request{true};
  fcl::DistanceResultd distance_result;
};

namespace {

// Ericson, Real-Time Collision Detection 5.1.5.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Ericson 5.1.9: closest points of segments p1-q1 and p2-q2.
void closest_points_of_segments(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                                const Eigen::Vector3d& q2, Eigen::Vector3d& c1, Eigen::Vector3d& c2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-30 && e <= 1e-30) {
    c1 = p1;
    c2 = p2;
    return;
  }
  if (a <= 1e-30) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-30) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom != 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + d1 * s;
  c2 = p2 + d2 * t;
}

/// The shape's core (a point, or a segment for a capsule) and radius.
struct Core {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  ///< == a for a sphere
  double radius = 0.0;
};

/// Exact closest points between a core and a triangle (double).
double core_triangle_distance(const Core& core, const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                              const Eigen::Vector3d& v2, Eigen::Vector3d& on_core, Eigen::Vector3d& on_triangle) {
  if ((core.b - core.a).squaredNorm() == 0.0) {
    on_core = core.a;
    on_triangle = closest_point_on_triangle(core.a, v0, v1, v2);
    return (on_core - on_triangle).norm();
  }
  double s = 0.0;
  if (intersect_segment_triangle(core.a, core.b, v0, v1, v2, s)) {
    on_core = on_triangle = core.a + s * (core.b - core.a);
    return 0.0;
  }
  double best = std::numeric_limits<double>::max();
  auto consider = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& t) {
    const double d = (c - t).norm();
    if (d < best) {
      best = d;
      on_core = c;
      on_triangle = t;
    }
  };
  consider(core.a, closest_point_on_triangle(core.a, v0, v1, v2));
  consider(core.b, closest_point_on_triangle(core.b, v0, v1, v2));
  const Eigen::Vector3d* corners[3] = {&v0, &v1, &v2};
  for (int e = 0; e < 3; ++e) {
    Eigen::Vector3d c1, c2;
    closest_points_of_segments(core.a, core.b, *corners[e], *corners[(e + 1) % 3], c1, c2);
    consider(c1, c2);
  }
  return best;
}

int collider_of(const fcl::CollisionObjectd* object) {
  return static_cast<int>(reinterpret_cast<std::intptr_t>(object->getUserData()));
}

struct CollisionQuery {
  const fcl::CollisionObjectd* query = nullptr;
  ContactWorkspace::Impl* workspace = nullptr;
  const SceneModel* model = nullptr;
  Core core;
  double deepest = -1.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int collider_id = -1;
};

bool collision_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto& q = *static_cast<CollisionQuery*>(data);
  fcl::CollisionObjectd* scene_object = o1 == q.query ? o2 : o1;
  fcl::CollisionResultd& result = q.workspace->collision_result;
  result.clear();
  fcl::collide(scene_object, q.query, q.workspace->collision_request, result);
  // FCL finds the overlapping triangles (contact.b1); their penetration is
  // computed exactly here (FCL's own depth for mesh-vs-shape is unreliable).
  const int collider_id = collider_of(scene_object);
  const Collider& collider = q.model->colliders[static_cast<std::size_t>(collider_id)];
  for (std::size_t i = 0; i < result.numContacts(); ++i) {
    const fcl::Contactd& c = result.getContact(i);
    const auto& tri = collider.triangles[static_cast<std::size_t>(c.b1)];
    const Eigen::Vector3d v0 = collider.world_vertices[static_cast<std::size_t>(tri[0])].cast<double>();
    const Eigen::Vector3d v1 = collider.world_vertices[static_cast<std::size_t>(tri[1])].cast<double>();
    const Eigen::Vector3d v2 = collider.world_vertices[static_cast<std::size_t>(tri[2])].cast<double>();
    Eigen::Vector3d on_core = Eigen::Vector3d::Zero(), on_triangle = Eigen::Vector3d::Zero();
    const double distance = core_triangle_distance(q.core, v0, v1, v2, on_core, on_triangle);
    const double depth = q.core.radius - distance;
    if (depth > q.deepest) {
      q.deepest = depth;
      q.point = on_triangle;
      if (distance > 1e-12) {
        q.normal = (on_core - on_triangle) / distance;
      } else {  // the core touches the triangle: its normal, turned toward the query's centre
        q.normal = (v1 - v0).cross(v2 - v0).normalized();
        if (q.normal.dot(0.5 * (q.core.a + q.core.b) - on_triangle) < 0.0) q.normal = -q.normal;
      }
      q.collider_id = collider_id;
    }
  }
  return false;  // visit every overlapping collider
}

struct DistanceQuery {
  const fcl::CollisionObjectd* query = nullptr;
  ContactWorkspace::Impl* workspace = nullptr;
  double best = std::numeric_limits<double>::max();
  Eigen::Vector3d scene_point = Eigen::Vector3d::Zero();
  int collider_id = -1;
};

bool distance_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
  auto& q = *static_cast<DistanceQuery*>(data);
  fcl::CollisionObjectd* scene_object = o1 == q.query ? o2 : o1;
  fcl::DistanceResultd& result = q.workspace->distance_result;
  result.clear();
  fcl::distance(scene_object, q.query, q.workspace->distance_request, result);
  if (result.min_distance < q.best) {
    q.best = result.min_distance;
    q.scene_point = result.nearest_points[0];
    q.collider_id = collider_of(scene_object);
  }
  dist = q.best;
  return q.best <= 0.0;  // touching: nothing can be nearer
}

fcl::CollisionObjectd& place_sphere(ContactWorkspace::Impl& ws, double radius, const Eigen::Vector3d& center) {
  ws.sphere->radius = radius;
  ws.sphere->computeLocalAABB();
  ws.sphere_object.setTransform(Eigen::Matrix3d::Identity(), center);
  ws.sphere_object.computeAABB();
  return ws.sphere_object;
}

Core sphere_core(double radius, const Eigen::Vector3d& center) { return Core{center, center, radius}; }

/// Deepest contact of `object` with the scene; false when there is none.
bool deepest_contact(const ContactScene& scene, ContactWorkspace::Impl& ws, fcl::CollisionObjectd& object,
                     const Core& core, CollisionQuery& q) {
  q = CollisionQuery{&object, &ws, &scene.model(), core};
  scene.impl().manager.collide(&object, &q, collision_callback);
  return q.collider_id >= 0;
}

/// Separation of `object` from the scene, searched up to `max_distance`.
void closest(const ContactScene& scene, ContactWorkspace::Impl& ws, fcl::CollisionObjectd& object,
             double max_distance, DistanceQuery& q) {
  q = DistanceQuery{&object, &ws, max_distance};
  scene.impl().manager.distance(&object, &q, distance_callback);
}

/// Projection of `goal` onto {x : n_i . (x - origin) >= 0 for all planes},
/// exact for up to three planes (tries every active set).
Eigen::Vector3d project_onto_planes(const Eigen::Vector3d& goal, const Eigen::Vector3d& origin,
                                    const Eigen::Vector3d* normals, int count) {
  auto feasible = [&](const Eigen::Vector3d& x) {
    for (int i = 0; i < count; ++i)
      if (normals[i].dot(x - origin) < -1e-12) return false;
    return true;
  };
  if (feasible(goal)) return goal;
  Eigen::Vector3d best = origin;
  double best_distance = (origin - goal).norm();
  for (int mask = 1; mask < (1 << count); ++mask) {
    // Fixed maximum sizes: no heap allocation.
    using Active = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor, 3, 3>;
    using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
    using Lambda = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
    int rows = 0;
    for (int i = 0; i < count; ++i) rows += (mask >> i) & 1;
    Active active(rows, 3);
    rows = 0;
    for (int i = 0; i < count; ++i)
      if (mask & (1 << i)) active.row(rows++) = normals[i].transpose();
    // x = goal - N^T lambda with N (x - origin) = 0.
    const Gram gram = active * active.transpose();
    Eigen::FullPivLU<Gram> lu(gram);
    if (lu.rank() < rows) continue;
    const Lambda lambda = lu.solve(Lambda(active * (goal - origin)));
    const Eigen::Vector3d x = goal - active.transpose() * lambda;
    const double d = (x - goal).norm();
    if (d < best_distance && feasible(x)) {
      best = x;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace

ContactScene::ContactScene(const SceneModel& model, const Eigen::AlignedBox3d& reachable_bounds)
    : model_(model), impl_(std::make_unique<Impl>()) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  std::vector<fcl::CollisionObjectd*> raw;
  for (std::size_t id = 0; id < model.colliders.size(); ++id) {
    const Collider& c = model.colliders[id];
    if (!c.world_bounds.intersects(reachable_bounds)) continue;
    impl_->triangle_count += c.triangles.size();
    vertices.clear();
    triangles.clear();
    for (const auto& v : c.world_vertices) vertices.push_back(v.cast<double>());
    for (const auto& t : c.triangles)
      triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
    auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    mesh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
    mesh->addSubModel(vertices, triangles);
    mesh->endModel();
    auto object = std::make_unique<fcl::CollisionObjectd>(mesh);
    object->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(id)));
    object->computeAABB();
    raw.push_back(object.get());
    impl_->meshes.push_back(std::move(mesh));
    impl_->objects.push_back(std::move(object));
  }
  impl_->manager.registerObjects(raw);
  impl_->manager.setup();
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("scene: FCL OBBRSS models of {} of {} colliders ({} triangles) built in {:.3f} s",
               impl_->objects.size(), model.colliders.size(), impl_->triangle_count, build_seconds_);
}

std::size_t ContactScene::modelled_collider_count() const { return impl_->objects.size(); }
std::size_t ContactScene::modelled_triangle_count() const { return impl_->triangle_count; }

ContactScene::~ContactScene() = default;

ContactWorkspace::ContactWorkspace() : impl_(std::make_unique<Impl>()) {
  impl_->collision_result.clear();
}
ContactWorkspace::~ContactWorkspace() = default;

void effector_contact(const ContactScene& scene, const EffectorShape& shape,
                      const Eigen::Isometry3d& world_from_effector, double max_distance_m,
                      ContactWorkspace& workspace, EffectorContact& contact) {
  ContactWorkspace::Impl& ws = workspace.impl();
  fcl::CollisionObjectd* object = nullptr;
  const Eigen::Vector3d center = world_from_effector * shape.center_in_effector;
  if (shape.kind == EffectorShape::Kind::kSphere) {
    object = &place_sphere(ws, shape.radius_m, center);
  } else {
    ws.capsule->radius = shape.radius_m;
    ws.capsule->lz = shape.length_m;
    ws.capsule->computeLocalAABB();
    ws.capsule_object.setTransform(world_from_effector.linear(), center);
    ws.capsule_object.computeAABB();
    object = &ws.capsule_object;
  }
  contact = EffectorContact{};
  Core core = sphere_core(shape.radius_m, center);
  if (shape.kind == EffectorShape::Kind::kCapsule) {
    const Eigen::Vector3d half = 0.5 * shape.length_m * world_from_effector.linear().col(2);
    core.a = center - half;
    core.b = center + half;
  }
  CollisionQuery cq;
  if (deepest_contact(scene, ws, *object, core, cq)) {
    contact.in_contact = true;
    contact.penetration_depth_m = std::max(0.0, cq.deepest);
    contact.world_point = cq.point;
    contact.world_normal = cq.normal.normalized();
    contact.collider_id = cq.collider_id;
  } else {
    DistanceQuery dq;
    closest(scene, ws, *object, max_distance_m, dq);
    contact.closest_distance_m = std::min(dq.best, max_distance_m);
    if (dq.collider_id >= 0) {
      contact.collider_id = dq.collider_id;
      contact.world_point = dq.scene_point;
      // Normal: from the scene point toward the shape's nearest point (its core for a sphere or capsule).
      Eigen::Vector3d core = center;
      if (shape.kind == EffectorShape::Kind::kCapsule) {
        const Eigen::Vector3d axis = world_from_effector.linear().col(2);
        const double s = std::clamp(axis.dot(dq.scene_point - center), -0.5 * shape.length_m, 0.5 * shape.length_m);
        core = center + s * axis;
      }
      const Eigen::Vector3d d = core - dq.scene_point;
      contact.world_normal = d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
    }
  }
  if (contact.collider_id >= 0)
    contact.material_id = scene.model().colliders[static_cast<std::size_t>(contact.collider_id)].material_id;
}

Eigen::Vector3d update_god_object(const ContactScene& scene, const GodObjectOptions& options,
                                  const Eigen::Vector3d& goal, ContactWorkspace& workspace, GodObject& state) {
  ContactWorkspace::Impl& ws = workspace.impl();
  const double r = options.radius_m;
  const double skin = options.skin_m;

  // Pushes p out of the scene along the deepest contact normal of the sphere
  // grown by the skin ("projection"); returns false if it did not converge.
  auto depenetrate = [&](Eigen::Vector3d& p, Eigen::Vector3d& normal, int& collider) {
    for (int i = 0; i < 4 * options.max_constraints; ++i) {
      CollisionQuery q;
      if (!deepest_contact(scene, ws, place_sphere(ws, r + skin, p), sphere_core(r + skin, p), q) || q.deepest <= 0.0)
        return true;
      const Eigen::Vector3d n = q.normal;
      p += n * (q.deepest + 1e-9);
      normal = n;
      collider = q.collider_id;
    }
    return false;
  };

  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int collider = -1;
  if (!state.initialized) {
    state = GodObject{};
    state.initialized = true;
    state.proxy = goal;
    depenetrate(state.proxy, normal, collider);
  }

  // Free space, within the clearance measured last time: nothing to ask the scene.
  if (state.free_clearance_m > 0.0 && (goal - state.free_center).norm() <= state.free_clearance_m - 2.0 * skin) {
    state.proxy = goal;
    return state.proxy;
  }
  state.free_clearance_m = 0.0;

  Eigen::Vector3d p = state.proxy;
  Eigen::Vector3d target = goal;
  Eigen::Vector3d planes[3];
  int plane_count = 0;
  bool touched = false;
  for (int iteration = 0; iteration <= options.max_constraints; ++iteration) {
    const Eigen::Vector3d move = target - p;
    const double length = move.norm();
    if (length < 1e-12) break;
    const Eigen::Vector3d direction = move / length;
    double travelled = 0.0;
    bool blocked = false;
    for (int step = 0; step < options.max_advance_steps && travelled < length; ++step) {
      DistanceQuery q;
      closest(scene, ws, place_sphere(ws, r, p), length - travelled + 2.0 * skin, q);
      const double remaining = length - travelled;
      if (q.collider_id < 0 || q.best - skin >= remaining) {  // free up to the target
        p = target;
        travelled = length;
        break;
      }
      Eigen::Vector3d n = p - q.scene_point;
      n = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : -direction;
      if (q.best > 1.5 * skin) {  // conservative advancement: nothing is nearer than q.best
        const double advance = q.best - skin;
        p += advance * direction;
        travelled += advance;
        continue;
      }
      if (direction.dot(n) < -1e-9) {  // moving into the nearest surface: a constraint
        // Settle at exactly `skin` from it (everything else is at least q.best away).
        p -= (q.best - skin) * n;
        blocked = true;
        normal = n;
        collider = q.collider_id;
        break;
      }
      // Sliding along (or leaving) the surface: a short step, then projection out.
      const double advance = std::min(remaining, 0.5 * r);
      p += advance * direction;
      travelled += advance;
      depenetrate(p, normal, collider);
    }
    if (!blocked) break;
    touched = true;
    if (plane_count < 3) planes[plane_count++] = normal;
    target = project_onto_planes(goal, p, planes, plane_count);
    if (plane_count >= options.max_constraints) break;  // pinned in a corner
  }
  state.proxy = p;
  // Contact state: the sphere grown by twice the skin touches the scene.
  CollisionQuery q;
  state.in_contact =
      deepest_contact(scene, ws, place_sphere(ws, r + 2.0 * skin, p), sphere_core(r + 2.0 * skin, p), q) || touched;
  if (q.collider_id >= 0) {
    state.contact_point = q.point;
    Eigen::Vector3d n = p - q.point;
    state.contact_normal = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : q.normal.normalized();
    state.collider_id = q.collider_id;
  } else if (touched) {
    state.contact_normal = normal;
    state.contact_point = p - (r + skin) * normal;
    state.collider_id = collider;
  } else {
    state.in_contact = false;
    state.collider_id = -1;
    if (options.free_space_cache_m > 0.0) {  // measure the clearance for the next updates
      DistanceQuery clearance;
      closest(scene, ws, place_sphere(ws, r, p), options.free_space_cache_m, clearance);
      state.free_center = p;
      state.free_clearance_m = clearance.collider_id >= 0 ? std::min(clearance.best, options.free_space_cache_m)
                                                          : options.free_space_cache_m;
    }
  }
  state.material_id = state.collider_id >= 0
                          ? scene.model().colliders[static_cast<std::size_t>(state.collider_id)].material_id
                          : -1;
  return state.proxy;
}

Wrench7 render_haptic_wrench(const ContactScene& scene, const HapticParameters& parameters,
                             const EffectorSample& sample, ContactWorkspace& workspace, GodObject& state) {
  Wrench7 wrench = Wrench7::Zero();
  const Eigen::Vector3d center = sample.world_from_effector * parameters.sphere_center_in_effector;
  update_god_object(scene, parameters.proxy, center, workspace, state);
  const Eigen::Vector3d offset = state.proxy - center;
  if (!state.in_contact || state.material_id < 0 || offset.norm() < 1e-9) return wrench;
  const double a = scene.model().materials[static_cast<std::size_t>(state.material_id)].glove_stiffness;
  const double k = parameters.stiffness_n_per_m_per_a * a;
  const Eigen::Vector3d n = state.contact_normal;
  // Velocity of the sphere centre (the effector's angular velocity is not
  // part of the sample; the origin's velocity stands for it).
  const double normal_speed = sample.linear_velocity_m_per_s.dot(n);
  Eigen::Vector3d force = k * offset - parameters.damping_n_s_per_m * normal_speed * n;
  const double normal_force = force.dot(n);
  if (normal_force < 0.0) force -= normal_force * n;  // never pull toward the surface
  const double magnitude = force.norm();
  if (magnitude > parameters.force_limit_n) force *= parameters.force_limit_n / magnitude;
  const Eigen::Vector3d moment = (center - sample.world_from_effector.translation()).cross(force);
  wrench.head<3>() = force;
  wrench.segment<3>(3) = moment;
  wrench(6) = 0.0;
  return wrench;
}

void effector_core(const EffectorShape& shape, const Eigen::Isometry3d& world_from_effector, Eigen::Vector3d& a_m,
                   Eigen::Vector3d& b_m) {
  const Eigen::Vector3d center = world_from_effector * shape.center_in_effector;
  a_m = b_m = center;
  if (shape.kind != EffectorShape::Kind::kCapsule) return;
  const Eigen::Vector3d half = 0.5 * shape.length_m * world_from_effector.linear().col(2);  // as effector_contact
  a_m = center - half;
  b_m = center + half;
}

Wrench7 add_box_contacts(const Wrench7& static_wrench, const EffectorShape& shape, const BoxCoupling& coupling,
                         double force_limit_n, const EffectorSample& sample, const MovingBox* boxes,
                         std::size_t box_count, BoxReactions& reactions) {
  reactions.count = 0;
  Eigen::Vector3d a, b;
  effector_core(shape, sample.world_from_effector, a, b);
  const Eigen::Vector3d core = b - a;
  const double core_squared = core.squaredNorm();
  std::array<Eigen::Vector3d, kMaxBoxReactions> core_points;     // where each force acts on the hand
  Eigen::Vector3d total = static_wrench.head<3>();
  for (std::size_t i = 0; i < box_count && reactions.count < kMaxBoxReactions; ++i) {
    const MovingBox& box = boxes[i];
    if (box.cylinder) continue;  // passed over, as the demo environment's hand passes over the seed's cylinder
    const Eigen::Vector3d box_centre = box.world_from_box.translation();
    // Cannot touch: the core's nearest point to the box's centre is beyond the box's bounding sphere.
    const double s = core_squared > 0.0 ? std::clamp((box_centre - a).dot(core) / core_squared, 0.0, 1.0) : 0.0;
    if ((a + s * core - box_centre).norm() >= box.bounding_radius_m + shape.radius_m) continue;
    BoxContact c;
    const bool touching = a == b ? sphere_box_contact(a, shape.radius_m, box.world_from_box, box.half_size_m, c)
                                 : capsule_box_contact(a, b, shape.radius_m, box.world_from_box, box.half_size_m, c);
    if (!touching) continue;
    const Eigen::Vector3d relative =
        sample.linear_velocity_m_per_s -
        box_velocity_at(box.linear_velocity_mps, box.angular_velocity_radps, box_centre, c.point_m);
    const Eigen::Vector3d f = coupling_normal_force_n(c, coupling, relative) * c.normal;
    core_points[reactions.count] = c.centre_m;
    reactions.contacts[reactions.count++] = {box.object_index, f, -f, c.point_m};
    total += f;
  }
  if (reactions.count == 0) return static_wrench;
  // One limit for the sum: every contact scaled alike.
  const double norm = total.norm();
  const double scale = norm > force_limit_n ? force_limit_n / norm : 1.0;
  const Eigen::Vector3d origin = sample.world_from_effector.translation();
  Wrench7 wrench = static_wrench;
  wrench.head<6>() *= scale;  // the static force and its moment
  for (std::size_t k = 0; k < reactions.count; ++k) {
    BoxReaction& r = reactions.contacts[k];
    r.force_on_hand_n *= scale;
    r.force_n = -r.force_on_hand_n;
    wrench.head<3>() += r.force_on_hand_n;
    wrench.segment<3>(3) += (core_points[k] - origin).cross(r.force_on_hand_n);
  }
  return wrench;
}

int effector_box_contact(const EffectorShape& shape, const Eigen::Isometry3d& world_from_effector,
                         const MovingBox* boxes, std::size_t box_count, double max_distance_m,
                         EffectorContact& contact) {
  Eigen::Vector3d a, b;
  effector_core(shape, world_from_effector, a, b);
  double nearest = contact.in_contact ? -contact.penetration_depth_m : contact.closest_distance_m;
  int reported = -1;
  for (std::size_t i = 0; i < box_count; ++i) {
    const MovingBox& box = boxes[i];
    if (box.cylinder) continue;  // not rendered (add_box_contacts)
    const Eigen::Vector3d core = a == b ? a : segment_point_deepest_in_box(a, b, box.world_from_box, box.half_size_m);
    const BoxPoint p = closest_on_box(core, box.world_from_box, box.half_size_m);
    const double separation = p.signed_distance_m - shape.radius_m;
    if (separation >= max_distance_m || separation >= nearest) continue;
    nearest = separation;
    reported = static_cast<int>(i);
    contact = EffectorContact{};
    contact.in_contact = separation < 0.0;
    contact.penetration_depth_m = std::max(0.0, -separation);
    contact.closest_distance_m = std::max(0.0, separation);
    contact.world_point = p.point_m;
    contact.world_normal = p.normal;
    contact.material_id = box.material_id;
  }
  return reported;
}

}  // namespace hx::scene
