// world_dynamics: Bullet's bodies against references computed here -- free
// fall (the step's semi-implicit Euler sum and 1/2 g t^2), a box sliding on
// the table decelerating at mu g, a push above friction accelerating at
// (F - mu m g) / m, force and torque impulses against F dt / m and tau dt / I,
// rest on a static triangle mesh, a restored state, bit-identical repeats.
#include "hx/world/world_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hx::world {
namespace {

constexpr double kG = 9.81;
constexpr double kStep = 0.001;

// A scene of one material (friction mu_table) with a table top whose upper
// face is z = 0, and one movable box of `size` and `mass` resting on it.
scene::SceneModel table_and_box(double mu_table, double mu_box, const Eigen::Vector3d& size, double mass,
                                bool table_as_mesh = false) {
  scene::SceneModel model;
  model.materials.push_back({"wood", 1.0, mu_table});
  Eigen::Isometry3d world_from_table = Eigen::Isometry3d::Identity();
  world_from_table.translation() = Eigen::Vector3d(0.0, 0.0, -0.02);
  model.colliders.push_back(scene::make_box_collider("table", Eigen::Vector3d(1.2, 0.8, 0.04), world_from_table, 0));
  if (table_as_mesh) model.colliders.back().box_size_m.setZero();  // its 12 triangles, as a mesh
  scene::MovableObject box;
  box.name = "box";
  box.box_size_m = size;
  box.world_from_object.translation() = Eigen::Vector3d(0.0, 0.0, 0.5 * size.z());
  box.mass_kg = mass;
  const Eigen::Vector3d s2 = size.cwiseProduct(size);
  box.inertia_kg_m2 = mass / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
  box.friction = mu_box;
  model.movable_objects.push_back(box);
  return model;
}

void run(WorldDynamics& world, int steps) {
  for (int k = 0; k < steps; ++k) world.step();
}

TEST(WorldDynamics, AFallingBoxFollowsTheStepsEulerSumAndHalfGTSquared) {
  scene::SceneModel model = table_and_box(0.5, 0.5, Eigen::Vector3d::Constant(0.1), 0.5);
  model.colliders.clear();  // nothing to land on
  model.movable_objects[0].world_from_object.translation().z() = 1.0;
  WorldDynamics world(model, {});
  for (int n = 1; n <= 400; ++n) {
    world.step();
    const double t = n * kStep;
    // Semi-implicit Euler: v_n = -g n dt, z_n = z_0 - g dt^2 n (n + 1) / 2.
    const double euler = 1.0 - kG * kStep * kStep * n * (n + 1) / 2.0;
    const ObjectState s = world.state(0);
    ASSERT_NEAR(s.position_m.z(), euler, 2e-6) << "step " << n;  // float Bullet
    ASSERT_NEAR(s.linear_velocity_mps.z(), -kG * t, 1e-5);
    // The analytic fall differs from it by g dt t / 2 (the step's own error).
    ASSERT_NEAR(s.position_m.z(), 1.0 - 0.5 * kG * t * t, 0.5 * kG * kStep * t + 2e-6);
  }
}

// The seed 001 cylinder (r 60 mm, h 100 mm, 0.2 kg) dropped 50 mm onto the
// table lands upright on its flat end (Bullet's btCylinderShapeZ: its axis the
// object's z), its centre h/2 above the table; lifted through its centre
// by 1.05 m g it rises, still upright.
TEST(WorldDynamics, ACylinderRestsUprightOnItsEndAndRisesWhenLifted) {
  scene::SceneModel model = table_and_box(0.4, 0.4, Eigen::Vector3d(0.12, 0.12, 0.1), 0.2);
  scene::MovableObject& can = model.movable_objects[0];
  can.shape = scene::MovableShape::cylinder;
  can.inertia_kg_m2 = Eigen::Vector3d(0.2 * (3 * 0.0036 + 0.01) / 12.0, 0.2 * (3 * 0.0036 + 0.01) / 12.0, 0.1 * 0.0036);
  can.world_from_object.translation().z() = 0.1;
  WorldDynamics world(model, {});
  run(world, 600);
  ObjectState s = world.state(0);
  EXPECT_NEAR(s.position_m.z(), 0.05, 1e-3);
  EXPECT_LT(s.linear_velocity_mps.norm(), 1e-3);
  EXPECT_NEAR((s.orientation * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-6) << "upright";
  // Lifted off by slightly more than its weight, through its centre: it rises.
  for (int k = 0; k < 200; ++k) {
    world.apply_force(0, Eigen::Vector3d(0, 0, 0.2 * kG * 1.05), world.state(0).position_m);
    world.step();
  }
  EXPECT_GT(world.state(0).position_m.z(), 0.05 + 0.5 * 0.05 * kG * 0.04 - 1e-3);
  EXPECT_NEAR((world.state(0).orientation * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-6);
}

TEST(WorldDynamics, ABoxSlidingOnTheTableDeceleratesAtMuG) {
  const double mu = 0.4;  // both surfaces: the contact's geometric mean is 0.4
  WorldDynamics world(table_and_box(mu, mu, Eigen::Vector3d(0.1, 0.1, 0.05), 0.5), {});
  run(world, 200);  // settle on the table
  ObjectState s = world.state(0);
  EXPECT_NEAR(s.position_m.z(), 0.025, 1e-3);
  const double v0 = 1.0;
  s.linear_velocity_mps = Eigen::Vector3d(v0, 0.0, 0.0);
  ASSERT_TRUE(world.set_state(0, s));
  const double x0 = s.position_m.x();
  run(world, 50);
  const double v_a = world.state(0).linear_velocity_mps.x();
  run(world, 100);
  const double v_b = world.state(0).linear_velocity_mps.x();
  EXPECT_NEAR((v_a - v_b) / (100 * kStep), mu * kG, 0.02 * mu * kG);
  run(world, 400);  // it stops after v0 / (mu g) = 0.255 s
  const ObjectState end = world.state(0);
  EXPECT_NEAR(end.linear_velocity_mps.norm(), 0.0, 1e-3);
  EXPECT_NEAR(end.position_m.x() - x0, v0 * v0 / (2 * mu * kG), 0.03 * v0 * v0 / (2 * mu * kG));
  EXPECT_NEAR(end.position_m.y(), 0.0, 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(end.orientation).angle(), 0.01);
}

TEST(WorldDynamics, TheContactsFrictionIsTheGeometricMeanOfBothSurfaces) {
  const double mu_table = 0.64, mu_box = 0.25;  // sqrt(0.16) = 0.4
  WorldDynamics world(table_and_box(mu_table, mu_box, Eigen::Vector3d(0.1, 0.1, 0.05), 0.5), {});
  run(world, 200);
  ObjectState s = world.state(0);
  s.linear_velocity_mps = Eigen::Vector3d(0.0, 1.0, 0.0);
  world.set_state(0, s);
  run(world, 50);
  const double v_a = world.state(0).linear_velocity_mps.y();
  run(world, 100);
  const double v_b = world.state(0).linear_velocity_mps.y();
  EXPECT_NEAR((v_a - v_b) / (100 * kStep), 0.4 * kG, 0.02 * 0.4 * kG);
}

TEST(WorldDynamics, AForceAboveFrictionAcceleratesAtTheRemainder) {
  const double mu = 0.3, mass = 0.8, push = 5.0;  // mu m g = 2.35 N
  WorldDynamics world(table_and_box(mu, mu, Eigen::Vector3d(0.1, 0.1, 0.05), mass), {});
  run(world, 200);
  // Pushed at the height of its centre (no tipping moment), 0.3 s.
  for (int k = 0; k < 300; ++k) {
    const ObjectState s = world.state(0);
    ASSERT_TRUE(world.apply_force(0, Eigen::Vector3d(push, 0, 0), s.position_m - Eigen::Vector3d(0.05, 0, 0)));
    world.step();
  }
  const double expected_a = (push - mu * mass * kG) / mass;
  EXPECT_NEAR(world.state(0).linear_velocity_mps.x(), expected_a * 0.3, 0.02 * expected_a * 0.3);
  // Below friction it stays put.
  WorldDynamics held(table_and_box(mu, mu, Eigen::Vector3d(0.1, 0.1, 0.05), mass), {});
  run(held, 200);
  const double x0 = held.state(0).position_m.x();
  for (int k = 0; k < 300; ++k) {
    held.apply_force(0, Eigen::Vector3d(0.9 * mu * mass * kG, 0, 0), held.state(0).position_m);
    held.step();
  }
  EXPECT_NEAR(held.state(0).position_m.x(), x0, 1e-4);
}

TEST(WorldDynamics, OneStepsImpulseGivesFDtOverMAndTauDtOverI) {
  scene::SceneModel model = table_and_box(0.5, 0.5, Eigen::Vector3d(0.1, 0.2, 0.3), 2.0);
  model.colliders.clear();
  WorldOptions options;
  options.gravity_mps2.setZero();
  WorldDynamics world(model, options);
  const ObjectState before = world.state(0);
  const Eigen::Vector3d force(0.0, 0.0, 10.0), lever(0.05, 0.0, 0.0);  // on the +x face
  ASSERT_TRUE(world.apply_force(0, force, before.position_m + lever));
  world.step();
  const ObjectState after = world.state(0);
  EXPECT_NEAR(after.linear_velocity_mps.z(), 10.0 * kStep / 2.0, 1e-6);
  const Eigen::Vector3d torque = lever.cross(force);  // (0, -0.5, 0)
  const double iyy = model.movable_objects[0].inertia_kg_m2.y();  // 2 (0.01 + 0.09) / 12
  EXPECT_NEAR(after.angular_velocity_radps.y(), torque.y() * kStep / iyy, 1e-5);
  EXPECT_NEAR(after.angular_velocity_radps.x(), 0.0, 1e-9);
  // Forces last one step.
  world.step();
  EXPECT_NEAR(world.state(0).linear_velocity_mps.z(), 10.0 * kStep / 2.0, 1e-6);
  EXPECT_FALSE(world.apply_force(0, Eigen::Vector3d(NAN, 0, 0), before.position_m));
  EXPECT_FALSE(world.apply_force(1, force, before.position_m));
}

TEST(WorldDynamics, ABoxRestsOnAStaticTriangleMesh) {
  WorldDynamics world(table_and_box(0.5, 0.5, Eigen::Vector3d(0.1, 0.1, 0.1), 0.5, /*table_as_mesh=*/true), {});
  ObjectState s = world.state(0);
  s.position_m.z() = 0.2;
  world.set_state(0, s);
  run(world, 1000);
  const ObjectState end = world.state(0);
  EXPECT_NEAR(end.position_m.z(), 0.05, 2e-3);
  EXPECT_NEAR(end.linear_velocity_mps.norm(), 0.0, 1e-3);
}

TEST(WorldDynamics, StaticCollidersOutsideTheRegionAreLeftOut) {
  WorldOptions options;
  options.static_region_m = Eigen::AlignedBox3d(Eigen::Vector3d(2, 2, 2), Eigen::Vector3d(3, 3, 3));
  WorldDynamics world(table_and_box(0.5, 0.5, Eigen::Vector3d::Constant(0.1), 0.5), options);
  EXPECT_EQ(world.static_collider_count(), 0u);
  run(world, 200);  // 0.2 s: a fall of g t^2 / 2 = 0.196 m from 0.05 m
  EXPECT_LT(world.state(0).position_m.z(), -0.1);  // nothing holds it
}

TEST(WorldDynamics, TheSameInputsGiveBitIdenticalStates) {
  const scene::SceneModel model = table_and_box(0.4, 0.4, Eigen::Vector3d(0.1, 0.1, 0.05), 0.5);
  WorldDynamics a(model, {}), b(model, {});
  for (int k = 0; k < 600; ++k) {
    const Eigen::Vector3d f(3.0 * std::sin(k * 0.01), 1.0, 0.0);
    a.apply_force(0, f, a.state(0).position_m + Eigen::Vector3d(-0.05, 0.01, 0.0));
    b.apply_force(0, f, b.state(0).position_m + Eigen::Vector3d(-0.05, 0.01, 0.0));
    a.step();
    b.step();
  }
  EXPECT_EQ(a.state(0).position_m, b.state(0).position_m);
  EXPECT_EQ(a.state(0).orientation.coeffs(), b.state(0).orientation.coeffs());
  EXPECT_EQ(a.state(0).linear_velocity_mps, b.state(0).linear_velocity_mps);
}

TEST(WorldDynamics, TheAppliedWrenchesReplayedRepeatTheRunBitForBit) {
  const scene::SceneModel model = table_and_box(0.4, 0.4, Eigen::Vector3d(0.1, 0.1, 0.05), 0.5);
  WorldDynamics pushed(model, {}), replayed(model, {});
  for (int k = 0; k < 500; ++k) {
    pushed.apply_force(0, Eigen::Vector3d(3.0, 0.5 * std::cos(k * 0.02), 0.0),
                       pushed.state(0).position_m + Eigen::Vector3d(-0.05, 0.02, 0.01));
    Eigen::Vector3d force, torque;
    pushed.applied(0, force, torque);
    ASSERT_TRUE(replayed.apply_wrench(0, force, torque));
    pushed.step();
    replayed.step();
    ASSERT_EQ(replayed.state(0).position_m, pushed.state(0).position_m) << "step " << k;
  }
  EXPECT_GT(pushed.state(0).position_m.x(), 0.05);  // it moved
}

TEST(WorldDynamics, ARestoredStateContinuesTheFlight) {
  scene::SceneModel model = table_and_box(0.5, 0.5, Eigen::Vector3d(0.1, 0.2, 0.3), 1.0);
  model.colliders.clear();
  WorldDynamics original(model, {});
  ObjectState s = original.state(0);
  s.linear_velocity_mps = Eigen::Vector3d(0.5, 0.0, 2.0);
  s.angular_velocity_radps = Eigen::Vector3d(0.0, 0.0, 3.0);  // about a principal axis: steady
  original.set_state(0, s);
  run(original, 100);
  WorldDynamics restarted(model, {});
  ASSERT_TRUE(restarted.set_state(0, original.state(0)));
  run(original, 100);
  run(restarted, 100);
  EXPECT_EQ(restarted.state(0).position_m, original.state(0).position_m);
  EXPECT_EQ(restarted.state(0).linear_velocity_mps, original.state(0).linear_velocity_mps);
  EXPECT_TRUE(restarted.state(0).orientation.isApprox(original.state(0).orientation, 1e-6));
  ObjectState bad = s;
  bad.orientation.coeffs().setZero();
  EXPECT_FALSE(restarted.set_state(0, bad));
}

}  // namespace
}  // namespace hx::world
