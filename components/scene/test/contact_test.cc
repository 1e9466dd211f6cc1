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

// The effector against hx_world's boxes, by hand: a 40 mm sphere 5 mm into
// the -x face of a box at 0.1 m/s gets k_o d + b_o v = 3000 x 0.005 + 20 x
// 0.1 = 17 N along -x, the box the opposite at its face; with a static 25 N
// upward the sum (30.2 N) is limited to 30 N, both scaled alike.
TEST(BoxHaptics, TheHandPushingABoxFaceByHandAndTheSumUnderOneLimit) {
  MovingBox box;
  box.place(Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.05)), Eigen::Vector3d(0.12, 0.12, 0.10));
  box.object_index = 3;
  EffectorShape shape;
  shape.radius_m = 0.04;
  EffectorSample sample;
  sample.world_from_effector = at({-0.095, 0.0, -0.05});
  sample.linear_velocity_m_per_s = Eigen::Vector3d(0.1, 0.0, 0.0);
  BoxReactions reactions;
  const Wrench7 alone = add_box_contacts(Wrench7::Zero(), shape, BoxCoupling{}, 30.0, sample, &box, 1, reactions);
  ASSERT_EQ(reactions.count, 1u);
  EXPECT_EQ(reactions.contacts[0].object_index, 3);
  EXPECT_TRUE(alone.head<3>().isApprox(Eigen::Vector3d(-17.0, 0.0, 0.0)));
  EXPECT_TRUE(alone.segment<3>(3).isZero());  // the sphere's centre is the effector origin
  EXPECT_TRUE(reactions.contacts[0].force_n.isApprox(Eigen::Vector3d(17.0, 0.0, 0.0)));
  EXPECT_TRUE(reactions.contacts[0].point_m.isApprox(Eigen::Vector3d(-0.06, 0.0, -0.05)));
  Wrench7 static_wrench = Wrench7::Zero();
  static_wrench(2) = 25.0;
  const Wrench7 both = add_box_contacts(static_wrench, shape, BoxCoupling{}, 30.0, sample, &box, 1, reactions);
  const double scale = 30.0 / std::hypot(17.0, 25.0);
  EXPECT_NEAR(both.head<3>().norm(), 30.0, 1e-12);
  EXPECT_TRUE(both.head<3>().isApprox(scale * Eigen::Vector3d(-17.0, 0.0, 25.0)));
  EXPECT_TRUE(reactions.contacts[0].force_n.isApprox(scale * Eigen::Vector3d(17.0, 0.0, 0.0)));
  // Leaving the box (moving back at 0.1 m/s): the spring only; out of reach: the static wrench unchanged.
  sample.linear_velocity_m_per_s = Eigen::Vector3d(-0.1, 0.0, 0.0);
  EXPECT_TRUE(add_box_contacts(Wrench7::Zero(), shape, BoxCoupling{}, 30.0, sample, &box, 1, reactions)
                  .head<3>()
                  .isApprox(Eigen::Vector3d(-15.0, 0.0, 0.0)));
  sample.world_from_effector = at({-0.11, 0.0, -0.05});
  EXPECT_EQ(add_box_contacts(static_wrench, shape, BoxCoupling{}, 30.0, sample, &box, 1, reactions), static_wrench);
  EXPECT_EQ(reactions.count, 0u);
  // A cylinder there is passed over (as the demo environment's hand passes over the seed's).
  box.place(box.world_from_box, Eigen::Vector3d(0.12, 0.12, 0.10), true);
  sample.world_from_effector = at({-0.095, 0.0, -0.05});
  EXPECT_EQ(add_box_contacts(static_wrench, shape, BoxCoupling{}, 30.0, sample, &box, 1, reactions), static_wrench);
  EXPECT_EQ(reactions.count, 0u);
  EffectorContact contact;
  contact.closest_distance_m = 0.1;
  EXPECT_EQ(effector_box_contact(shape, sample.world_from_effector, &box, 1, 0.1, contact), -1);
}

// Random boxes around a sphere or capsule, moving and turning, with a random
// static wrench (seed 4): each box's reaction is exactly minus the hand's
// share from it; each share is the coupling's force on the closest point
// (k_o d + b_o closing speed along the box's normal) times one common
// factor; the request is the scaled static force plus the shares, within
// the limit; its moment that of each share at its core point. No allocation.
TEST(BoxHaptics, EachBoxGetsExactlyTheOppositeOfTheHandsShareUnderOneLimit) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), edge(0.02, 0.1);
  const BoxCoupling coupling{3000.0, 20.0};
  constexpr double kLimit = 30.0;
  std::array<MovingBox, 12> boxes;
  int limited = 0, contacts = 0;
  for (int trial = 0; trial < 400; ++trial) {
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const Eigen::Quaterniond q = Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
      boxes[i].place(Eigen::Translation3d(0.12 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng))) * q,
                     2.0 * Eigen::Vector3d(edge(rng), edge(rng), edge(rng)));
      boxes[i].linear_velocity_mps = 0.2 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      boxes[i].angular_velocity_radps = 2.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      boxes[i].object_index = static_cast<int>(i) + 10;
    }
    EffectorShape shape;
    shape.radius_m = 0.03;
    if (trial % 2) {
      shape.kind = EffectorShape::Kind::kCapsule;
      shape.length_m = 0.08;
      shape.center_in_effector = Eigen::Vector3d(0.0, 0.0, 0.02);
    }
    EffectorSample sample;
    sample.world_from_effector = Eigen::Translation3d(0.02 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng))) *
                                 Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1.0).normalized());
    sample.linear_velocity_m_per_s = 0.3 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    Wrench7 static_wrench = Wrench7::Zero();
    static_wrench.head<3>() = 10.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    static_wrench.segment<3>(3) = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    BoxReactions reactions;
    const long allocations = g_allocations.load();
    const Wrench7 w = add_box_contacts(static_wrench, shape, coupling, kLimit, sample, boxes.data(), boxes.size(), reactions);
    EXPECT_EQ(g_allocations.load(), allocations);
    if (reactions.count == 0) {
      EXPECT_EQ(w, static_wrench);
      continue;
    }
    // The reference, from the geometry checked by brute force in box_contact_test.
    Eigen::Vector3d a, b;
    effector_core(shape, sample.world_from_effector, a, b);
    Eigen::Vector3d unscaled = static_wrench.head<3>();
    std::array<Eigen::Vector3d, kMaxBoxReactions> expected, core;
    std::size_t n = 0;
    for (const MovingBox& box : boxes) {
      const Eigen::Vector3d c = segment_point_deepest_in_box(a, b, box.world_from_box, box.half_size_m);
      const BoxPoint p = closest_on_box(c, box.world_from_box, box.half_size_m);
      if (p.signed_distance_m >= shape.radius_m || n == kMaxBoxReactions) continue;
      const Eigen::Vector3d v_box = box.linear_velocity_mps +
                                    box.angular_velocity_radps.cross(p.point_m - box.world_from_box.translation());
      const double closing = std::max(0.0, -(sample.linear_velocity_m_per_s - v_box).dot(p.normal));
      expected[n] = (3000.0 * (shape.radius_m - p.signed_distance_m) + 20.0 * closing) * p.normal;
      core[n] = c;
      unscaled += expected[n++];
    }
    ASSERT_EQ(reactions.count, n) << "trial " << trial;
    const double scale = unscaled.norm() > kLimit ? kLimit / unscaled.norm() : 1.0;
    limited += scale < 1.0;
    Eigen::Vector3d force = scale * static_wrench.head<3>();
    Eigen::Vector3d moment = scale * static_wrench.segment<3>(3);
    for (std::size_t k = 0; k < n; ++k) {
      const BoxReaction& r = reactions.contacts[k];
      ++contacts;
      EXPECT_EQ(r.force_n, Eigen::Vector3d(-r.force_on_hand_n)) << "trial " << trial;  // exactly
      EXPECT_LT((r.force_on_hand_n - scale * expected[k]).norm(), 1e-9 * (1.0 + expected[k].norm()));
      EXPECT_NEAR(closest_on_box(r.point_m, boxes[static_cast<std::size_t>(r.object_index - 10)].world_from_box,
                                 boxes[static_cast<std::size_t>(r.object_index - 10)].half_size_m)
                      .signed_distance_m,
                  0.0, 1e-12);  // on the box's surface
      force += r.force_on_hand_n;
      moment += (core[k] - sample.world_from_effector.translation()).cross(r.force_on_hand_n);
    }
    EXPECT_LT((w.head<3>() - force).norm(), 1e-12 * (1.0 + force.norm()));
    EXPECT_LT((w.segment<3>(3) - moment).norm(), 1e-12 * (1.0 + moment.norm()));
    EXPECT_LE(w.head<3>().norm(), kLimit * (1.0 + 1e-12));
  }
  EXPECT_GT(contacts, 200);
  EXPECT_GT(limited, 20);
}

// The contact report: the nearest of the static contact and the boxes'.
TEST(BoxHaptics, TheContactReportIsTheNearestOfTheStaticSceneAndTheBoxes) {
  MovingBox box;
  box.place(Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.0, 0.0)), Eigen::Vector3d(0.1, 0.1, 0.1));
  box.material_id = 2;
  EffectorShape shape;
  shape.radius_m = 0.02;
  EffectorContact contact;  // the static scene: 30 mm away
  contact.closest_distance_m = 0.03;
  contact.collider_id = 5;
  contact.material_id = 1;
  EXPECT_EQ(effector_box_contact(shape, at({0.09, 0.0, 0.0}), &box, 1, 0.1, contact), -1);  // the box: 40 mm
  EXPECT_EQ(contact.collider_id, 5);
  EXPECT_EQ(effector_box_contact(shape, at({0.135, 0.0, 0.0}), &box, 1, 0.1, contact), 0);  // 5 mm into the box
  EXPECT_TRUE(contact.in_contact);
  EXPECT_NEAR(contact.penetration_depth_m, 0.005, 1e-15);
  EXPECT_EQ(contact.closest_distance_m, 0.0);
  EXPECT_TRUE(contact.world_point.isApprox(Eigen::Vector3d(0.15, 0.0, 0.0)));
  EXPECT_TRUE(contact.world_normal.isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_EQ(contact.collider_id, -1);
  EXPECT_EQ(contact.material_id, 2);
  EffectorContact deeper;  // the static scene 8 mm in: it stays
  deeper.in_contact = true;
  deeper.penetration_depth_m = 0.008;
  deeper.collider_id = 5;
  EXPECT_EQ(effector_box_contact(shape, at({0.135, 0.0, 0.0}), &box, 1, 0.1, deeper), -1);
  EXPECT_EQ(deeper.collider_id, 5);
}

}  // namespace
}  // namespace hx::scene
