// Demo scene: wall force direction and magnitude vs penetration, the god
// object staying on the surface, grasp latch/release with hysteresis, and
// the grasped object following the hand.
#include "hx/demo_env/demo_environment.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>

namespace hx::demo_env {
namespace {

DemoEnvironmentModel model_without_damping() {
  DemoEnvironmentModel m;
  m.wall_damping_n_s_per_m = 0.0;
  return m;
}

EffectorState at(const Eigen::Vector3d& p, double radius = 0.085) {
  EffectorState e;
  e.position_m = p;
  e.grasp_radius_m = radius;
  return e;
}

TEST(DemoEnvironmentTest, FreeInsideTheFrame) {  // no force away from walls and object
  const auto m = model_without_damping();
  auto data = make_demo_environment_data(m);
  const WrenchRequest w = compute_wrench(m, data, at(Eigen::Vector3d(0.03, -0.02, 0.04)));
  EXPECT_EQ(w.force_n.norm(), 0.0);
  EXPECT_FALSE(w.wall_contact);
  EXPECT_FALSE(w.grasped);
}

TEST(DemoEnvironmentTest, WallForceNormalAndProportionalToPenetration) {  // k * depth, perpendicular
  const auto m = model_without_damping();
  auto data = make_demo_environment_data(m);
  // The sphere (r = 85 mm) touches the +x wall (x = 150 mm) when its centre is at 65 mm.
  const double touch = 0.150 - 0.085;
  for (double depth : {0.001, 0.004, 0.008}) {
    const WrenchRequest w = compute_wrench(m, data, at(Eigen::Vector3d(touch + depth, 0.01, -0.02)));
    EXPECT_TRUE(w.wall_contact);
    EXPECT_NEAR(w.force_n.x(), -m.wall_stiffness_n_per_m * depth, 1e-9);  // pushes back along -x
    EXPECT_NEAR(w.force_n.y(), 0.0, 1e-12);
    EXPECT_NEAR(w.force_n.z(), 0.0, 1e-12);
    EXPECT_EQ(w.moment_nm.norm(), 0.0);
  }
  // -y wall, and the force limit.
  const WrenchRequest deep = compute_wrench(m, data, at(Eigen::Vector3d(0.0, -touch - 0.05, 0.0)));
  EXPECT_NEAR(deep.force_n.y(), m.force_limit_n, 1e-9);
  // A smaller sphere touches later.
  const WrenchRequest small = compute_wrench(m, data, at(Eigen::Vector3d(touch + 0.004, 0.0, 0.0), 0.060));
  EXPECT_FALSE(small.wall_contact);
}

TEST(DemoEnvironmentTest, DampingOnlyWhilePenetratingAndNeverPulls) {  // spring-damper, unilateral
  DemoEnvironmentModel m;
  auto data = make_demo_environment_data(m);
  EffectorState e = at(Eigen::Vector3d(0.065 + 0.002, 0.0, 0.0));
  e.velocity_mps.x() = 0.1;  // going in
  EXPECT_NEAR(compute_wrench(m, data, e).force_n.x(), -(m.wall_stiffness_n_per_m * 0.002 + m.wall_damping_n_s_per_m * 0.1), 1e-9);
  e.velocity_mps.x() = -1.0;  // leaving fast: damping would pull, clipped to zero
  EXPECT_EQ(compute_wrench(m, data, e).force_n.x(), 0.0);
}

TEST(DemoEnvironmentTest, GodObjectStaysOnTheSurface) {  // randomized, fixed seed
  const auto m = model_without_damping();
  auto data = make_demo_environment_data(m);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int contacts = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const WrenchRequest w = compute_wrench(m, data, at(p));
    const Eigen::Vector3d half = m.frame_half_width_m.array() - 0.085;
    // The proxy is inside the shrunk box ...
    ASSERT_TRUE(((data.proxy_m - m.frame_centre_m).cwiseAbs().array() <= half.array() + 1e-12).all());
    if (!w.wall_contact) {
      ASSERT_TRUE(data.proxy_m.isApprox(p));
      continue;
    }
    ++contacts;
    // ... on its surface (some coordinate at the bound) ...
    ASSERT_NEAR(((data.proxy_m - m.frame_centre_m).cwiseAbs() - half).cwiseAbs().minCoeff(), 0.0, 1e-12);
    // ... and the closest such point: no random point of the box is nearer to p.
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d q = m.frame_centre_m + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseMax(-half).cwiseMin(half);
      ASSERT_LE((data.proxy_m - p).norm(), (q - p).norm() + 1e-12);
    }
    // The force points from the effector to the proxy (unless limited, still parallel).
    ASSERT_GT(w.force_n.dot(data.proxy_m - p), 0.0);
  }
  EXPECT_GT(contacts, 1000);
}

TEST(DemoEnvironmentTest, GraspLatchAndReleaseWithHysteresis) {  // latch at R, release beyond R + h
  const auto m = model_without_damping();
  auto data = make_demo_environment_data(m);
  const Eigen::Vector3d c = m.cylinder_centre_m;
  // Open hand around the cylinder: enclosed but not closed: not grasped.
  EXPECT_FALSE(compute_wrench(m, data, at(c, 0.085)).grasped);
  // Closing: latches when r reaches R (+ tolerance).
  EXPECT_FALSE(compute_wrench(m, data, at(c, 0.0615)).grasped);
  EXPECT_TRUE(compute_wrench(m, data, at(c, 0.0605)).grasped);
  // Squeezing: the fingers cannot close further: a stop at R for the gateway (local rendering) ...
  const WrenchRequest squeezed = compute_wrench(m, data, at(c, 0.058));
  EXPECT_TRUE(squeezed.grasped);
  EXPECT_TRUE(squeezed.grasp_stop.active);
  EXPECT_EQ(squeezed.grasp_stop.radius_m, m.cylinder_radius_m);
  EXPECT_EQ(squeezed.grasp_stop.stiffness_n_per_m, m.grasp_stiffness_n_per_m);
  EXPECT_EQ(squeezed.grasp_force_n, 0.0);
  {  // ... or the opening grasp force k (R - r) computed here (remote rendering).
    auto remote = m;
    remote.grasp_local = false;
    auto remote_data = make_demo_environment_data(remote);
    EXPECT_TRUE(compute_wrench(remote, remote_data, at(c, 0.0605)).grasped);
    const WrenchRequest pushed = compute_wrench(remote, remote_data, at(c, 0.058));
    EXPECT_FALSE(pushed.grasp_stop.active);
    EXPECT_NEAR(pushed.grasp_force_n, remote.grasp_stiffness_n_per_m * 0.002, 1e-9);
  }
  EXPECT_NEAR(squeezed.force_n.z(), -m.cylinder_mass_kg * m.gravity_mps2, 1e-9);  // its weight
  // Opening a little (inside the hysteresis band): still held.
  EXPECT_TRUE(compute_wrench(m, data, at(c, 0.064)).grasped);
  // Opening past R + hysteresis: released.
  const WrenchRequest released = compute_wrench(m, data, at(c, 0.0651));
  EXPECT_FALSE(released.grasped);
  EXPECT_EQ(released.grasp_force_n, 0.0);
  EXPECT_FALSE(released.grasp_stop.active);
  EXPECT_EQ(released.force_n.z(), 0.0);
  // Off-centre hand: does not enclose, does not latch even when closed.
  auto data2 = make_demo_environment_data(m);
  EXPECT_FALSE(compute_wrench(m, data2, at(c + Eigen::Vector3d(0.03, 0.0, 0.0), 0.060)).grasped);
  // Above the cylinder (outside its height): the hand passes over it.
  EXPECT_FALSE(compute_wrench(m, data2, at(c + Eigen::Vector3d(0.0, 0.0, 0.08), 0.055)).grasped);
}

TEST(DemoEnvironmentTest, GraspedObjectFollowsTheHand) {  // rigid attachment, released where left
  const auto m = model_without_damping();
  auto data = make_demo_environment_data(m);
  const Eigen::Vector3d grip = m.cylinder_centre_m + Eigen::Vector3d(0.001, -0.001, 0.01);  // slightly off-axis, still enclosing
  ASSERT_TRUE(compute_wrench(m, data, at(grip, 0.060)).grasped);
  const Eigen::Vector3d object_from_hand = m.cylinder_centre_m - grip;
  EffectorState moved = at(grip + Eigen::Vector3d(0.05, 0.02, 0.06), 0.059);
  moved.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const WrenchRequest w = compute_wrench(m, data, moved);
  ASSERT_TRUE(w.grasped);
  const Eigen::Vector3d expected = moved.position_m + moved.orientation * object_from_hand;
  EXPECT_TRUE(data.world_from_object.translation().isApprox(expected, 1e-12));
  EXPECT_TRUE(Eigen::Quaterniond(data.world_from_object.linear()).isApprox(moved.orientation, 1e-12));
  // The weight's moment about the effector centre: lever x (0, 0, -m g).
  const Eigen::Vector3d lever = expected - moved.position_m;
  EXPECT_TRUE(w.moment_nm.isApprox(lever.cross(Eigen::Vector3d(0, 0, -m.cylinder_mass_kg * m.gravity_mps2)), 1e-12));
  // Release: the object stays; the hand moves on.
  compute_wrench(m, data, at(moved.position_m, 0.070));
  EXPECT_FALSE(data.grasped);
  compute_wrench(m, data, at(Eigen::Vector3d::Zero(), 0.070));
  EXPECT_TRUE(data.world_from_object.translation().isApprox(expected, 1e-12));
}

TEST(DemoEnvironmentTest, ConfigOverridesAndValidates) {  // file:line errors
  const auto m = load_demo_environment(hx::parse_config("wall_stiffness_n_per_m: 500\ncylinder_radius_m: 0.05\n", "demo.yaml"));
  EXPECT_DOUBLE_EQ(m.wall_stiffness_n_per_m, 500.0);
  EXPECT_DOUBLE_EQ(m.cylinder_radius_m, 0.05);
  EXPECT_THROW(load_demo_environment(hx::parse_config("wall_stifness: 1\n", "demo.yaml")), hx::ConfigError);
  try {
    load_demo_environment(hx::parse_config("a: 1\nrelease_hysteresis_m: 0.0\nlatch_tolerance_m: 0.002\n", "demo.yaml"));
  } catch (const hx::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("demo.yaml"), std::string::npos);
  }
}

TEST(DemoEnvironmentTest, RepoConfigLoads) {  // config/cable/demo_env.yaml
  const char* dir = std::getenv("HX_SOURCE_DIR");
  if (!dir) GTEST_SKIP() << "HX_SOURCE_DIR not set";
  const auto m = load_demo_environment(hx::load_config(std::string(dir) + "/config/cable/demo_env.yaml"));
  EXPECT_DOUBLE_EQ(m.cylinder_radius_m, 0.060);
  EXPECT_DOUBLE_EQ(2.0 * m.frame_half_width_m.x(), 0.300);
}

// Movable boxes: a model with the walls and the cylinder out of reach.
DemoEnvironmentModel open_room() {
  DemoEnvironmentModel m;
  m.frame_half_width_m = Eigen::Vector3d::Constant(1.0);
  m.cylinder_centre_m = Eigen::Vector3d(0.0, 0.0, -5.0);
  return m;
}

MovableBox box_at(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw = 0.0) {
  MovableBox b;
  b.object_index = 3;
  b.size_m = size;
  b.world_from_box = Eigen::Translation3d(centre) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return b;
}

TEST(DemoEnvironmentBoxes, TheSphereOnAFacePushesAlongItsNormalWithTheOppositeOnTheBox) {
  const DemoEnvironmentModel m = open_room();
  auto data = make_demo_environment_data(m);
  const MovableBox box = box_at(Eigen::Vector3d(0.0, 0.0, -0.05), Eigen::Vector3d(0.12, 0.12, 0.10));
  // Its -x face is at x = -0.06; a 45 mm sphere centred 43 mm from it is 2 mm in.
  ObjectContacts contacts;
  const WrenchRequest w = compute_wrench(m, data, at(Eigen::Vector3d(-0.103, 0.0, -0.05), 0.045), &box, 1, contacts);
  ASSERT_EQ(contacts.count, 1u);
  EXPECT_NEAR(w.force_n.x(), -3000.0 * 0.002, 1e-9);
  EXPECT_NEAR(w.force_n.y(), 0.0, 1e-12);
  EXPECT_NEAR(w.force_n.z(), 0.0, 1e-12);
  EXPECT_EQ(contacts.contacts[0].object_index, 3u);
  EXPECT_TRUE(contacts.contacts[0].force_n.isApprox(-w.force_n, 1e-12));
  EXPECT_TRUE(contacts.contacts[0].point_m.isApprox(Eigen::Vector3d(-0.06, 0.0, -0.05), 1e-12));
  // Not touching: nothing either way.
  const WrenchRequest free = compute_wrench(m, data, at(Eigen::Vector3d(-0.106, 0.0, -0.05), 0.045), &box, 1, contacts);
  EXPECT_EQ(contacts.count, 0u);
  EXPECT_EQ(free.force_n.norm(), 0.0);
}

TEST(DemoEnvironmentBoxes, TheDamperActsOnTheRelativeVelocityAndNeverPulls) {
  const DemoEnvironmentModel m = open_room();
  auto data = make_demo_environment_data(m);
  MovableBox box = box_at(Eigen::Vector3d(0.0, 0.0, -0.05), Eigen::Vector3d(0.12, 0.12, 0.10));
  EffectorState hand = at(Eigen::Vector3d(-0.103, 0.0, -0.05), 0.045);
  ObjectContacts contacts;
  // Hand and box moving together at 0.1 m/s: the spring alone.
  hand.velocity_mps = Eigen::Vector3d(0.1, 0.0, 0.0);
  box.linear_velocity_mps = Eigen::Vector3d(0.1, 0.0, 0.0);
  EXPECT_NEAR(compute_wrench(m, data, hand, &box, 1, contacts).force_n.x(), -6.0, 1e-9);
  // Closing at 0.1 m/s: the damper adds b v.
  box.linear_velocity_mps.setZero();
  EXPECT_NEAR(compute_wrench(m, data, hand, &box, 1, contacts).force_n.x(), -6.0 - 20.0 * 0.1, 1e-9);
  // Separating fast: no pull (the damper only resists going in).
  hand.velocity_mps = Eigen::Vector3d(-1.0, 0.0, 0.0);
  EXPECT_NEAR(compute_wrench(m, data, hand, &box, 1, contacts).force_n.x(), -6.0, 1e-9);
  // A spinning box: its surface point's velocity r x omega counts.
  hand.velocity_mps.setZero();
  box.angular_velocity_radps = Eigen::Vector3d(0.0, 0.0, 1.0);  // the -x face's centre moves along -y: no closing
  EXPECT_NEAR(compute_wrench(m, data, hand, &box, 1, contacts).force_n.x(), -6.0, 1e-9);
}

// Friction, stick-slip (a bristle): the hand sliding over the box's
// surface stretches a spring (the tangential relative velocity at the
// contact integrated over the stamps) and meets a damper, together capped
// at mu N, past which it slips with the stretch held at mu N; the box gets
// the exact opposite; moving with the box, or leaving along the normal,
// stretches nothing; let go, it sticks anew.
TEST(DemoEnvironmentBoxes, FrictionSticksThenSlipsAtMuTimesTheNormalForce) {
  DemoEnvironmentModel m = open_room();
  m.object_friction = 0.5;
  m.object_friction_stiffness_n_per_m = 1000.0;
  m.object_friction_damping_n_s_per_m = 20.0;
  auto data = make_demo_environment_data(m);
  // The sphere under the box's bottom face (z = -0.10), 2 mm in: N = 6 N up, cap 3 N.
  MovableBox box = box_at(Eigen::Vector3d(0.0, 0.0, -0.05), Eigen::Vector3d(0.12, 0.12, 0.10));
  EffectorState hand = at(Eigen::Vector3d(0.0, 0.0, -0.143), 0.045);
  hand.stamp_ns = 1'000'000'000;
  ObjectContacts contacts;
  // `dt_s` of estimates at 1 kHz (the last one's wrench).
  const auto step = [&](double dt_s) {
    WrenchRequest last = compute_wrench(m, data, hand, &box, 1, contacts);
    for (long k = 0; k < std::lround(dt_s * 1000.0); ++k) {
      hand.stamp_ns += 1'000'000;
      last = compute_wrench(m, data, hand, &box, 1, contacts);
    }
    return last;
  };
  WrenchRequest w = step(0.0);  // it sticks here
  EXPECT_NEAR(w.force_n.z(), -6.0, 1e-9);
  EXPECT_NEAR(w.force_n.x(), 0.0, 1e-12);
  hand.velocity_mps = Eigen::Vector3d(0.05, 0.0, 0.0);  // sliding along +x at 5 cm/s for 20 ms: 1 mm, 1 N, plus 1 N damping
  w = step(0.02);
  EXPECT_NEAR(w.force_n.x(), -2.0, 1e-9);
  EXPECT_NEAR(w.force_n.z(), -6.0, 1e-9);
  ASSERT_EQ(contacts.count, 1u);
  EXPECT_TRUE(contacts.contacts[0].force_n.isApprox(-w.force_n, 1e-12));
  box.linear_velocity_mps = hand.velocity_mps;  // the box moving with the hand: the stretch stays, no damping
  EXPECT_NEAR(step(0.02).force_n.x(), -1.0, 1e-9);
  box.linear_velocity_mps.setZero();  // 5 cm/s for 60 ms more: 4 mm would be 4 N: slips at mu N, 3 N
  EXPECT_NEAR(step(0.06).force_n.x(), -3.0, 1e-9);
  hand.velocity_mps.setZero();  // at rest: the stretch held at 3 mm, 3 N
  EXPECT_NEAR(step(0.01).force_n.x(), -3.0, 1e-9);
  hand.velocity_mps = Eigen::Vector3d(-0.1, 0.0, 0.0);  // back 3 mm in 30 ms: the spring relaxed, the damper 2 N
  EXPECT_NEAR(step(0.03).force_n.x(), 2.0, 1e-9);
  // Leaving along the normal: nothing tangential, no pull.
  hand.velocity_mps = Eigen::Vector3d(0.0, 0.0, -0.5);
  w = step(0.001);
  EXPECT_NEAR(std::hypot(w.force_n.x(), w.force_n.y()), 0.0, 1e-9);
  EXPECT_NEAR(w.force_n.z(), -6.0, 1e-9);
  // Let go (a stretch left), then touching again: it sticks anew, no force at once.
  hand.velocity_mps = Eigen::Vector3d(0.05, 0.0, 0.0);
  step(0.02);
  EffectorState away = hand;
  away.position_m.z() = -0.3;
  compute_wrench(m, data, away, &box, 1, contacts);
  EXPECT_EQ(contacts.count, 0u);
  hand.velocity_mps.setZero();
  EXPECT_NEAR(step(0.01).force_n.x(), 0.0, 1e-12);
  m.object_friction = 0.0;  // frictionless
  hand.velocity_mps = Eigen::Vector3d(0.05, 0.0, 0.0);
  EXPECT_NEAR(step(0.02).force_n.x(), 0.0, 1e-12);
}

TEST(DemoEnvironmentBoxes, ARotatedBoxsCornerAndAnInsideCentre) {
  const MovableBox box = box_at(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, 0.2, 0.2), M_PI / 4);
  // The corner at (0.1 sqrt 2, 0, z in [-0.1, 0.1]): a sphere beyond it along +x.
  double depth = 0.0;
  Eigen::Vector3d n, p;
  ASSERT_TRUE(sphere_box_contact(Eigen::Vector3d(0.1 * std::sqrt(2.0) + 0.04, 0, 0), 0.05, box, depth, n, p));
  EXPECT_NEAR(depth, 0.01, 1e-12);
  EXPECT_TRUE(n.isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0.1 * std::sqrt(2.0), 0, 0), 1e-12));
  // The centre 1 cm inside the +z face: out through it, depth r + 1 cm.
  ASSERT_TRUE(sphere_box_contact(Eigen::Vector3d(0.0, 0.0, 0.09), 0.05, box, depth, n, p));
  EXPECT_NEAR(depth, 0.06, 1e-12);
  EXPECT_TRUE(n.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(p.z(), 0.1, 1e-12);
}

TEST(DemoEnvironmentBoxes, TheForceLimitScalesTheHandAndEveryBoxAlike) {
  DemoEnvironmentModel m = open_room();
  m.force_limit_n = 10.0;
  auto data = make_demo_environment_data(m);
  const MovableBox boxes[2] = {box_at(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d::Constant(0.1)),
                               box_at(Eigen::Vector3d(0.0, 0.15, 0.0), Eigen::Vector3d::Constant(0.1))};
  ObjectContacts contacts;
  // A 35 mm sphere between them: 15 mm into the first (45 N along +y on the
  // hand), 5 mm into the second (15 N along -y); 30 N in all, limited to 10 N.
  const WrenchRequest w = compute_wrench(m, data, at(Eigen::Vector3d(0.0, 0.07, 0.0), 0.035), boxes, 2, contacts);
  ASSERT_EQ(contacts.count, 2u);
  EXPECT_TRUE(w.force_n.isApprox(Eigen::Vector3d(0.0, 10.0, 0.0), 1e-9));
  EXPECT_TRUE(contacts.contacts[0].force_n.isApprox(Eigen::Vector3d(0.0, -15.0, 0.0), 1e-9));
  EXPECT_TRUE(contacts.contacts[1].force_n.isApprox(Eigen::Vector3d(0.0, 5.0, 0.0), 1e-9));
}

// Held objects (docs/scene.md, "Grasp"): coupled to the hand where the
// grasp began, in position and orientation; held still under its weight
// the hand carries it; the net force on the object is the exact opposite of
// the hand's; a cylinder is never pushed by the hand's sphere.
MovableBox cylinder_at(const Eigen::Vector3d& centre) {
  MovableBox c = box_at(centre, Eigen::Vector3d(0.12, 0.12, 0.10));
  c.cylinder = true;
  c.object_index = 2;
  return c;
}

/// The net force and moment (about `about`) of the contacts on the object.
void net(const ObjectContacts& contacts, const Eigen::Vector3d& about, Eigen::Vector3d& force, Eigen::Vector3d& moment) {
  force.setZero();
  moment.setZero();
  for (std::size_t c = 0; c < contacts.count; ++c) {
    force += contacts.contacts[c].force_n;
    moment += (contacts.contacts[c].point_m - about).cross(contacts.contacts[c].force_n);
  }
}

TEST(DemoEnvironmentHeld, TheObjectIsCoupledWhereTheGraspBeganAndTheHandFeelsTheOpposite) {
  const DemoEnvironmentModel m = open_room();
  auto data = make_demo_environment_data(m);
  // The hand's sphere (85 mm) around a cylinder: not pushed, not held.
  MovableBox can = cylinder_at(Eigen::Vector3d(0.0, 0.0, -0.05));
  EffectorState hand = at(Eigen::Vector3d(0.0, 0.0, 0.0), 0.085);
  ObjectContacts contacts;
  WrenchRequest w = compute_wrench(m, data, hand, &can, 1, contacts);
  EXPECT_EQ(contacts.count, 0u);
  EXPECT_EQ(w.force_n.norm(), 0.0);
  // Held: at first nothing is stretched.
  w = compute_wrench(m, data, hand, &can, 1, contacts, 2);
  ASSERT_EQ(contacts.count, 3u);
  EXPECT_EQ(data.held_object, 2);
  EXPECT_LT(w.force_n.norm(), 1e-12);
  // The hand 10 mm up and yawed 0.1 rad: the object is pulled after it and
  // turned with it, the hand held back by as much.
  hand.position_m.z() = 0.010;
  hand.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  w = compute_wrench(m, data, hand, &can, 1, contacts, 2);
  ASSERT_EQ(contacts.count, 3u);
  Eigen::Vector3d force, moment_about_centre;
  net(contacts, can.world_from_box.translation(), force, moment_about_centre);
  EXPECT_TRUE(force.isApprox(Eigen::Vector3d(0.0, 0.0, 3000.0 * 0.010), 1e-9)) << force.transpose();
  EXPECT_NEAR(moment_about_centre.z(), 1.0 * 0.1, 1e-9);
  EXPECT_NEAR(moment_about_centre.head<2>().norm(), 0.0, 1e-9);
  EXPECT_TRUE(w.force_n.isApprox(-force, 1e-9));
  // The reaction's moment about the hand is not rendered (docs/scene.md, "Grasp").
  EXPECT_EQ(w.moment_nm.norm(), 0.0);
  // Held still where it hangs 0.654 mm low under its 0.2 kg: the hand feels m g down.
  MovableBox hanging = can;
  hanging.world_from_box = Eigen::Translation3d(0.0, 0.0, -0.04 - 0.2 * 9.81 / 3000.0) *
                           Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ());
  w = compute_wrench(m, data, hand, &hanging, 1, contacts, 2);
  EXPECT_NEAR(w.force_n.z(), -0.2 * 9.81, 1e-9);
  EXPECT_NEAR(w.force_n.head<2>().norm(), 0.0, 1e-9);
  // Let go: nothing, and a new grasp takes it where it is then.
  w = compute_wrench(m, data, hand, &hanging, 1, contacts, -1);
  EXPECT_EQ(contacts.count, 0u);
  EXPECT_EQ(data.held_object, -1);
  w = compute_wrench(m, data, hand, &hanging, 1, contacts, 2);
  EXPECT_LT(w.force_n.norm(), 1e-9);
}

TEST(DemoEnvironmentHeld, AHeldBoxIsNotPushedAndTheDamperActsOnTheTargetsVelocity) {
  const DemoEnvironmentModel m = open_room();
  auto data = make_demo_environment_data(m);
  // A box the hand's sphere is 2 mm into: held, it is coupled, not pushed.
  MovableBox box = box_at(Eigen::Vector3d(0.0, 0.0, -0.05), Eigen::Vector3d(0.12, 0.12, 0.10));
  EffectorState hand = at(Eigen::Vector3d(-0.103, 0.0, -0.05), 0.045);
  ObjectContacts contacts;
  WrenchRequest w = compute_wrench(m, data, hand, &box, 1, contacts, 3);
  ASSERT_EQ(contacts.count, 3u);
  EXPECT_LT(w.force_n.norm(), 1e-12);
  // The hand turning at 1 rad/s about z: the target 103 mm away moves at 0.103 m/s along y.
  hand.angular_velocity_radps = Eigen::Vector3d(0.0, 0.0, 1.0);
  w = compute_wrench(m, data, hand, &box, 1, contacts, 3);
  EXPECT_NEAR(contacts.contacts[0].force_n.y(), 20.0 * 0.103, 1e-9);
  EXPECT_NEAR(w.force_n.y(), -20.0 * 0.103, 1e-9);
}

}  // namespace
}  // namespace hx::demo_env
