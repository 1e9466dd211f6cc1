// The dynamics of a world's movable objects (docs/scene.md, "Movable
// objects"): Bullet rigid bodies for the scene file's `movable:` boxes and
// cylinders, colliding with the static scene, stepped at a fixed period. Pure: no DDS.
//
//   hx::world::WorldDynamics world(scene_model, options);
//   world.apply_force(0, force_n, point_world_m);  // accumulates until the step
//   world.step();                                  // one step of options.step_s
//   hx::world::ObjectState s = world.state(0);
//
// Static colliders. A scene `box:` becomes a Bullet box (exact), a mesh a
// Bullet BVH triangle mesh of the same world triangles; only those whose
// bounds meet `static_region_m` are built (the platform's reach: the
// paper-scale scene's 904k triangles are not all worth a tree).
//
// Contacts. Bullet multiplies the two bodies' coefficients; each body is
// given the square root of its coefficient, so that a contact's friction is
// the geometric mean sqrt(mu_a mu_b) of its two surfaces (two surfaces of one
// material give that material's mu). Restitution: the product of the two
// bodies' (a static collider counts 1, so against the scene it is the
// object's). Bodies never sleep: a hand may push any of them at any step.
//
// Determinism: Bullet is single-threaded here and its solver visits bodies
// and contacts in insertion order, so the same scene, the same forces and the
// same states give bit-identical steps (world_dynamics_test checks it). A
// world restored with set_state() starts with no contact caches (Bullet's
// warm-start impulses), so it follows the original within the solver's
// tolerance, not bit for bit, while in contact.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>

#include "hx/scene/scene_model.h"

namespace hx::world {

struct WorldOptions {
  double step_s = 0.001;  // the platform's 1 kHz
  Eigen::Vector3d gravity_mps2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  /// Static colliders whose bounds meet this box are built; empty: all.
  Eigen::AlignedBox3d static_region_m;
  int solver_iterations = 10;  // Bullet's default
};

/// A rigid body's state: the pose of its centre of mass (principal axes) and
/// its velocities, all in the world frame.
struct ObjectState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
};

class WorldDynamics {
 public:
  /// Builds the bodies at the scene file's poses, at rest. Allocates; the
  /// step does not.
  WorldDynamics(const scene::SceneModel& scene, const WorldOptions& options);
  ~WorldDynamics();
  WorldDynamics(const WorldDynamics&) = delete;
  WorldDynamics& operator=(const WorldDynamics&) = delete;

  std::size_t object_count() const;
  const scene::MovableObject& object(std::size_t i) const;
  std::size_t static_collider_count() const;
  const WorldOptions& options() const;

  /// Adds `force_n` (world) acting at `point_m` (world) on object i for the
  /// next step. False (and nothing applied) for a bad index or a non-finite value.
  bool apply_force(std::size_t i, const Eigen::Vector3d& force_n, const Eigen::Vector3d& point_m);
  /// Adds a force through the centre of mass and a torque (world) for the next step.
  bool apply_wrench(std::size_t i, const Eigen::Vector3d& force_n, const Eigen::Vector3d& torque_nm);
  /// The net force and torque (about the centre of mass, world) applied so
  /// far for the next step, as the engine holds them: a run that applies
  /// these with apply_wrench repeats this one bit for bit.
  void applied(std::size_t i, Eigen::Vector3d& force_n, Eigen::Vector3d& torque_nm) const;
  /// One step of options().step_s; the forces applied are then cleared.
  void step();
  /// Steps taken since construction or the last restore_step_count().
  int64_t step_count() const;
  void restore_step_count(int64_t steps);

  ObjectState state(std::size_t i) const;
  /// Puts object i at `s` (a restart resuming from the last published state).
  /// False for a bad index, a non-finite value or a zero quaternion.
  bool set_state(std::size_t i, const ObjectState& s);

 private:
  struct Bullet;
  std::unique_ptr<Bullet> bullet_;
};

}  // namespace hx::world
