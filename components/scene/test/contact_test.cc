// contact: FCL effector contact against brute-force point-triangle distances,
// god-object proxy behaviour on hand-computed cases, haptic wrench.
#include "hx/scene/contact.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <string>

// Counts heap allocations so that the test can report what a haptic frame allocates.
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hx::scene {
namespace {

std::string scene_path(const std::string& name) {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return std::string(root != nullptr ? root : "/work/main") + "/config/scenes/" + name;
}

const SceneModel& small_model() {
  static const SceneModel model = load_scene(scene_path("small.yaml"));
  return model;
}
const ContactScene& small_contact_scene() {
  static const ContactScene scene(small_model());
  return scene;
}

// Closest point on a triangle, derived independently of the library's
// Voronoi-region routine (Ericson 5.1.5): the projection onto the plane when
// it falls inside the triangle (barycentric test), else the nearest of the
// closest points on the three edges.
Eigen::Vector3d closest_point_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (n2 > 0) {
    const Eigen::Vector3d q = p - n * ((p - a).dot(n) / n2);
    const double u = (b - q).cross(c - q).dot(n) / n2;  // weight of a
    const double v = (c - q).cross(a - q).dot(n) / n2;  // weight of b
    if (u >= 0 && v >= 0 && u + v <= 1) return q;
  }
  Eigen::Vector3d best = closest_point_on_segment(p, a, b);
  for (const Eigen::Vector3d& e : {closest_point_on_segment(p, b, c), closest_point_on_segment(p, c, a)})
    if ((p - e).squaredNorm() < (p - best).squaredNorm()) best = e;
  return best;
}

double brute_force_distance_to_scene(const SceneModel& model, const Eigen::Vector3d& p) {
  double best = 1e30;
  for (const Collider& c : model.colliders)
    for (const auto& t : c.triangles)
      best = std::min(best, (p - closest_point_on_triangle(p, c.world_vertices[t[0]].cast<double>(),
                                                           c.world_vertices[t[1]].cast<double>(),
                                                           c.world_vertices[t[2]].cast<double>()))
                                .norm());
  return best;
}

Eigen::Isometry3d at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p;
  return t;
}

TEST(EffectorContact, SphereAboveBookReportsDistanceAndUpNormal) {
  const ContactScene& scene = small_contact_scene();
  ContactWorkspace workspace;
  EffectorShape sphere;
  sphere.radius_m = 0.02;
  EffectorContact contact;
  effector_contact(scene, sphere, at({0.01, 0.0, 0.05}), 1.0, workspace, contact);
  EXPECT_FALSE(contact.in_contact);
  EXPECT_NEAR(contact.closest_distance_m, 0.03, 1e-6);
  EXPECT_NEAR(contact.world_point.z(), 0.0, 1e-6);
  EXPECT_NEAR(contact.world_normal.z(), 1.0, 1e-6);
  EXPECT_EQ(small_model().colliders[contact.collider_id].name, "book");
  EXPECT_EQ(small_model().materials[contact.material_id].name, "paper");
  // Nothing within 1 cm: the bound is reported.
  effector_contact(scene, sphere, at({0.01, 0.0, 0.05}), 0.01, workspace, contact);
  EXPECT_NEAR(contact.closest_distance_m, 0.01, 1e-12);
}

TEST(EffectorContact, PenetratingSphereAndCapsuleReportDepthAndNormal) {
  const ContactScene& scene = small_contact_scene();
  ContactWorkspace workspace;
  EffectorShape sphere;
  sphere.radius_m = 0.02;
  EffectorContact contact;
  effector_contact(scene, sphere, at({0.0, 0.01, 0.015}), 1.0, workspace, contact);
  ASSERT_TRUE(contact.in_contact);
  EXPECT_NEAR(contact.penetration_depth_m, 0.005, 1e-5);
  EXPECT_NEAR(contact.world_normal.z(), 1.0, 1e-3);
  EXPECT_EQ(small_model().colliders[contact.collider_id].name, "book");
  // A horizontal capsule (effector z turned along world x), 1 cm above the book.
  EffectorShape capsule;
  capsule.kind = EffectorShape::Kind::kCapsule;
  capsule.radius_m = 0.01;
  capsule.length_m = 0.1;
  Eigen::Isometry3d pose = at({0.0, 0.0, 0.02});
  pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  effector_contact(scene, capsule, pose, 1.0, workspace, contact);
  EXPECT_FALSE(contact.in_contact);
  EXPECT_NEAR(contact.closest_distance_m, 0.01, 1e-6);
  EXPECT_NEAR(contact.world_normal.z(), 1.0, 1e-6);
  pose.translation().z() = 0.006;  // 4 mm into the book
  effector_contact(scene, capsule, pose, 1.0, workspace, contact);
  ASSERT_TRUE(contact.in_contact);
  EXPECT_NEAR(contact.penetration_depth_m, 0.004, 1e-5);
}

// Randomized: the closest distance of a sphere equals the brute-force
// point-to-triangle distance minus the radius.
TEST(EffectorContact, ClosestDistanceAgreesWithBruteForce) {
  const ContactScene& scene = small_contact_scene();
  ContactWorkspace workspace;
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  EffectorShape sphere;
  sphere.radius_m = 0.01;
  int separated = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Eigen::Vector3d center(0.5 * unit(rng), 0.4 * unit(rng), 0.1 * unit(rng) + 0.05);
    const double reference = brute_force_distance_to_scene(small_model(), center) - sphere.radius_m;
    EffectorContact contact;
    effector_contact(scene, sphere, at(center), 1.0, workspace, contact);
    if (reference > 1e-6) {
      ASSERT_FALSE(contact.in_contact) << trial;
      EXPECT_NEAR(contact.closest_distance_m, reference, 2e-6) << trial;
      ++separated;
    } else if (reference < -1e-6) {
      EXPECT_TRUE(contact.in_contact) << trial;
    }
  }
  EXPECT_GT(separated, 50);
}

TEST(GodObject, FreeSpaceFollowsTheGoalExactly) {
  ContactWorkspace workspace;
  GodObject state;
  GodObjectOptions options;
  const Eigen::Vector3d goal(0.0, 0.0, 0.2);
  EXPECT_TRUE(update_god_object(small_contact_scene(), options, goal, workspace, state).isApprox(goal));
  EXPECT_FALSE(state.in_contact);
  const Eigen::Vector3d next(0.01, 0.02, 0.15);
  EXPECT_LT((update_god_object(small_contact_scene(), options, next, workspace, state) - next).norm(), 1e-12);
}

TEST(GodObject, StaysOnTheBookTopAndSlidesWithTheGoal) {
  ContactWorkspace workspace;
  GodObject state;
  GodObjectOptions options;
  const double rest_z = options.radius_m + options.skin_m;  // book top at z = 0
  update_god_object(small_contact_scene(), options, {0.0, 0.0, 0.05}, workspace, state);
  // Push down through the book (its bottom is at z = -0.03): the proxy must not pop through.
  for (int i = 1; i <= 40; ++i) {
    const Eigen::Vector3d goal(0.001 * i, 0.0005 * i, 0.05 - 0.002 * i);
    const Eigen::Vector3d proxy = update_god_object(small_contact_scene(), options, goal, workspace, state);
    if (goal.z() > rest_z + 1e-4) {
      EXPECT_LT((proxy - goal).norm(), 1e-9) << i;
    } else {
      EXPECT_NEAR(proxy.z(), rest_z, 2e-5) << i;
      EXPECT_NEAR(proxy.x(), goal.x(), 1e-5) << i;  // slides with the goal's tangential motion
      EXPECT_NEAR(proxy.y(), goal.y(), 1e-5) << i;
      EXPECT_TRUE(state.in_contact);
      EXPECT_NEAR(state.contact_normal.z(), 1.0, 1e-3);
      EXPECT_EQ(small_model().colliders[state.collider_id].name, "book");
    }
  }
  // Goal back out above the surface: the proxy follows it again.
  const Eigen::Vector3d up(0.04, 0.02, 0.05);
  EXPECT_LT((update_god_object(small_contact_scene(), options, up, workspace, state) - up).norm(), 1e-9);
  EXPECT_FALSE(state.in_contact);
}

TEST(GodObject, FreeSpaceCacheChangesNothingButTheQueries) {
  // A random walk (fixed seed) from far above the book down into it, along
  // it and out again: with the free-space cache the proxy, the contact flag,
  // normal and collider are those of the update without it, step by step.
  const ContactScene& scene = small_contact_scene();
  ContactWorkspace cached_ws, plain_ws;
  GodObject cached, plain;
  GodObjectOptions with_cache, without_cache;
  without_cache.free_space_cache_m = 0.0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> step(0.0, 0.0015);
  Eigen::Vector3d goal(0.0, 0.0, 0.12);
  int contacts = 0, cache_hits = 0;
  for (int i = 0; i < 4000; ++i) {
    goal += Eigen::Vector3d(step(rng), step(rng), step(rng) - (i < 2000 ? 0.0001 : -0.0001));
    const double clearance_before = cached.free_clearance_m;
    const Eigen::Vector3d a = update_god_object(scene, with_cache, goal, cached_ws, cached);
    const Eigen::Vector3d b = update_god_object(scene, without_cache, goal, plain_ws, plain);
    if (clearance_before > 0.0 && cached.free_clearance_m == clearance_before) ++cache_hits;
    ASSERT_LT((a - b).norm(), 1e-12) << i;
    ASSERT_EQ(cached.in_contact, plain.in_contact) << i;
    if (plain.in_contact) {
      ++contacts;
      EXPECT_EQ(cached.collider_id, plain.collider_id) << i;
      EXPECT_LT((cached.contact_normal - plain.contact_normal).norm(), 1e-12) << i;
    }
  }
  std::printf("%d updates in contact, %d answered from the free-space cache\n", contacts, cache_hits);
  EXPECT_GT(contacts, 200);
  EXPECT_GT(cache_hits, 500);
}

TEST(HapticWrench, SpringForceFromMaterialStiffnessLimitedAndZeroInFreeSpace) {
  const ContactScene& scene = small_contact_scene();
  ContactWorkspace workspace;
  GodObject state;
  HapticParameters parameters;
  parameters.stiffness_n_per_m_per_a = 1000.0;
  parameters.damping_n_s_per_m = 0.0;
  parameters.force_limit_n = 40.0;
  parameters.sphere_center_in_effector = Eigen::Vector3d(0.0, 0.0, -0.05);  // tool 5 cm below the effector origin
  EffectorSample sample;
  sample.world_from_effector = at({0.0, 0.0, 0.2});
  EXPECT_TRUE(render_haptic_wrench(scene, parameters, sample, workspace, state).isZero());
  const double rest_z = parameters.proxy.radius_m + parameters.proxy.skin_m;
  double last_fz = 0.0;
  for (int i = 0; i < 200; ++i) {  // descend 1 mm per frame to 5 mm below the rest height
    const double z = std::max(rest_z - 0.005, 0.2 - 0.001 * i);
    sample.world_from_effector = at({0.0, 0.0, z + 0.05});
    const Wrench7 w = render_haptic_wrench(scene, parameters, sample, workspace, state);
    last_fz = w(2);
  }
  const double k = 1000.0 * small_model().materials[static_cast<std::size_t>(small_model().material_id("paper"))].glove_stiffness;
  EXPECT_NEAR(last_fz, k * 0.005, 0.05);
  // Moment about the effector origin of a vertical force at a point straight below it: zero.
  sample.world_from_effector = at({0.0, 0.0, rest_z - 0.005 + 0.05});
  sample.world_from_effector.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Wrench7 tilted = render_haptic_wrench(scene, parameters, sample, workspace, state);
  const Eigen::Vector3d lever = sample.world_from_effector.linear() * parameters.sphere_center_in_effector;
  EXPECT_LT((tilted.segment<3>(3) - lever.cross(tilted.head<3>())).norm(), 1e-9);
  EXPECT_EQ(tilted(6), 0.0);
  // Deep push: limited.
  parameters.force_limit_n = 2.0;
  sample.world_from_effector = at({0.0, 0.0, rest_z - 0.02 + 0.05});
  const Wrench7 limited = render_haptic_wrench(scene, parameters, sample, workspace, state);
  EXPECT_NEAR(limited.head<3>().norm(), 2.0, 1e-9);
  // What one steady-state haptic frame allocates (FCL internals), reported, not hidden.
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) render_haptic_wrench(scene, parameters, sample, workspace, state);
  std::printf("heap allocations per haptic frame in contact: %.1f\n", (g_allocations.load() - before) / 100.0);
}

}  // namespace
}  // namespace hx::scene
