// The paper's section-6 demonstration scene (Fesharakifard et al. 2008,
// Fig. 11): the hand is a sphere whose radius is the effector's grasp
// radius, inside a cubic frame it cannot leave, with a graspable cylinder.
// Pure: given the effector state, computes the requested wrench (force,
// moment, grasp force: the 7 values of hx/cable/{platform}/wrench_request).
//
// Walls. The frame is the box |x - c_x| <= h_x (and y, z), walls 300 mm
// apart (paper: "the distance between these sides is 300 mm"; the frame is
// cubic, so all three axes by default). The sphere touches a wall when its
// surface reaches it, so its centre is confined to the box shrunk by r.
// God object: the proxy is the point the centre would be at if the walls
// were rigid; each call it moves from its previous position towards the
// effector centre as far as the constraints allow (for the convex box that
// is the projection of the centre onto the shrunk box). The contact force
// is a spring-damper between proxy and centre,
//   F = k (proxy - p) - d (v . n) n   (damping only along penetrating normals)
// limited to force_limit_n, perpendicular to the touched surface(s); it
// acts through the centre, so the moment is zero.
//
// Cylinder. Vertical (world z) axis, radius 60 mm (paper). It is latched
// ("grasped") when the effector circle encloses it -- horizontal distance
// from the effector centre to the axis + cylinder radius <= r + enclose
// tolerance, with the centre within the cylinder's height -- and the radius
// has closed to the cylinder's (r <= R + latch_tolerance_m). While latched
// the fingers cannot close further: a grasp stop at R (spring k_g, damper
// d_g, integral k_i on the penetration), sent in the request for the cable
// gateway to render locally (grasp_rendering "local", the default: stiff,
// see hx/tension/grasp_stop.h), or computed here as the grasp force
// g = k_g (R - r) - d_g r' when r < R (grasp_rendering "remote", over the
// DDS loop: stable only up to ~2 kN/m; g > 0 opens the hand), and the object
// follows the hand rigidly (its pose relative to the effector is frozen at
// the latch) and its weight pulls the hand down. It is released when the
// radius opens beyond R + release_hysteresis_m; it then stays where it is.
// When not latched the sphere may pass over the cylinder (paper: "the user
// can pass above this object").
//
// Movable boxes (hx_world's objects, docs/scene.md "Coupling"; the geometry and
// the force are hx/scene/box_contact.h's, shared with the scene service). With the
// world's newest published states, the sphere also touches each movable box
// at its current pose: a spring-damper on the sphere's penetration into the
// box, F = k_o d n + b_o max(0, -(v_hand - v_box(point)) . n) n along the
// box's outward normal n at the closest point (pushing only), and the
// reaction -F acts on the box at that point (an ObjectContact, which the
// node sends to hx_world for its next step). The box's velocity at the point
// includes its rotation, so the damper dissipates only relative motion. The
// walls', the boxes' and the weight's sum is limited to force_limit_n, each
// contact scaled by the same factor, so the box feels exactly the opposite
// of what the hand is given. The demo environment's world is the platform's
// frame (it reads platform_from_effector as the world pose, as it always
// did); hx_world's scene is placed in that frame.
//
// Held objects (docs/scene.md, "Grasp"). While the glove on this hand holds
// a movable object (hx/lookup/{glove}/grasp: the thumb and another finger
// at their stops on it), the object is coupled to the hand where it was
// when the grasp began: a spring-damper between that place (the effector
// pose times the object's pose in it, frozen at the grasp) and the object,
// F = k_h e + b_h (v_target - v_object) on the object's centre, and an
// angular one, tau = k_hr theta + b_hr (omega_hand - omega_object) (theta
// the rotation vector from the object's orientation to the target's), as
// a couple. The hand is given the opposite force -F, so that held still it
// carries the object's weight; not its moment about the hand nor -tau (with
// them the hand's rotation and the coupling fed each other through the
// loop's delay: docs/scene.md, "Grasp"). The hand's
// sphere does not push a cylinder (the seed's cylinder may be passed
// over) nor the held object.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>

#include "hx/tension/grasp_stop.h"

#include "hx/core/config.h"

namespace hx::demo_env {

struct DemoEnvironmentModel {
  Eigen::Vector3d frame_centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d frame_half_width_m = Eigen::Vector3d::Constant(0.150);
  double wall_stiffness_n_per_m = 3000.0;
  double wall_damping_n_s_per_m = 20.0;
  double force_limit_n = 30.0;  // the platform's motors give 30 N (paper sec. 5)

  Eigen::Vector3d cylinder_centre_m = Eigen::Vector3d(0.0, 0.0, -0.05);  // initial
  double cylinder_radius_m = 0.060;       // paper sec. 6
  double cylinder_half_height_m = 0.050;
  double cylinder_mass_kg = 0.2;
  double enclose_tolerance_m = 0.002;
  double latch_tolerance_m = 0.001;
  double release_hysteresis_m = 0.005;
  bool grasp_local = true;                   // grasp_rendering: local (true) | remote
  double grasp_stiffness_n_per_m = 10000.0;
  double grasp_damping_n_s_per_m = 30.0;
  double grasp_integral_n_per_m_s = 2.0e5;   // local rendering
  /// Remote rendering's integral on the penetration (0: a spring-damper only,
  /// as before); timed by the effector estimates' stamps.
  double grasp_remote_integral_n_per_m_s = 0.0;
  double grasp_force_limit_n = 30.0;
  double gravity_mps2 = 9.81;
  /// The hand-box coupling (docs/scene.md, "Coupling": b_o > k_o (T/2 + delay)).
  double object_stiffness_n_per_m = 3000.0;
  double object_damping_n_s_per_m = 20.0;
  /// Friction of the hand on an object (stick-slip, a bristle): while it
  /// sticks, a spring stretched by the hand's sliding over the object's
  /// surface (the tangential relative velocity at the contact point,
  /// integrated over the estimates' stamps: rolling does not stretch it)
  /// and a damper on that velocity; past object_friction times the normal
  /// force it slips, the stretch held at mu N (Coulomb). 0: frictionless (a
  /// bar carried on two open hands slides and rolls off them).
  double object_friction = 0.0;
  double object_friction_stiffness_n_per_m = 1000.0;
  double object_friction_damping_n_s_per_m = 20.0;
  /// The held object's coupling to the hand (docs/scene.md, "Grasp"):
  /// passive through the loop's delay as the contact, b_h > k_h (T/2 + tau).
  double held_stiffness_n_per_m = 3000.0;
  double held_damping_n_s_per_m = 20.0;
  double held_angular_stiffness_nm_per_rad = 1.0;
  double held_angular_damping_nm_s_per_rad = 0.01;
};

/// Reads a demo_env section (all keys optional); throws hx::ConfigError
/// naming file:line.
DemoEnvironmentModel load_demo_environment(const hx::ConfigNode& node);

/// Mutable state: the god object and the grasped object.
struct DemoEnvironmentData {
  bool proxy_valid = false;
  Eigen::Vector3d proxy_m = Eigen::Vector3d::Zero();
  bool grasped = false;
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d effector_from_object = Eigen::Isometry3d::Identity();  // frozen at the latch
  double grasp_integral_m_s = 0.0;   // remote rendering's integral of the penetration
  int64_t previous_stamp_ns = 0;
  /// Per movable object (its index), while the hand touches it: the
  /// friction spring's stretch (world), and the stamp it was last updated at.
  std::array<bool, 128> stuck{};
  std::array<Eigen::Vector3d, 128> stretch_m;
  std::array<int64_t, 128> stretch_stamp_ns{};
  /// The movable object held (its index; -1: none) and its pose in the
  /// effector's frame when the grasp began.
  int held_object = -1;
  Eigen::Isometry3d effector_from_held = Eigen::Isometry3d::Identity();
};
/// The scene at rest: cylinder at its initial place, no proxy yet.
DemoEnvironmentData make_demo_environment_data(const DemoEnvironmentModel& model);

/// hx/cable/{platform}/effector: world_from_effector, grasp radius and their rates.
struct EffectorState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double grasp_radius_m = 0.085;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
  double grasp_rate_mps = 0.0;
  int64_t stamp_ns = 0;  // acquisition time of the state it was estimated from
};

/// hx/cable/{platform}/wrench_request: what the platform should apply to the hand.
struct WrenchRequest {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_nm = Eigen::Vector3d::Zero();
  double grasp_force_n = 0.0;  // > 0 opens the hand (remote rendering)
  /// Local rendering: the stop the gateway closes (active while grasped).
  tension::GraspStopParams grasp_stop;
  bool wall_contact = false;
  bool grasped = false;
};

/// One haptic cycle. Never allocates, never throws.
WrenchRequest compute_wrench(const DemoEnvironmentModel& model, DemoEnvironmentData& data, const EffectorState& effector);

/// A movable box of hx/world/objects at its newest published state.
struct MovableBox {
  uint32_t object_index = 0;  // its index in WorldObjects.objects
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< a cylinder's bounding box (2 r, 2 r, h)
  bool cylinder = false;                               ///< upright on its z (WORLD_SHAPE_CYLINDER)
  Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
};

/// The force the hand's contact puts on one box (the reaction of what the hand is given).
struct ObjectContact {
  uint32_t object_index = 0;
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();  // on the box, world
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // on its surface, world
};
inline constexpr std::size_t kMaxObjectContacts = 8;  // ObjectWrench.forces' bound
struct ObjectContacts {
  std::array<ObjectContact, kMaxObjectContacts> contacts;
  std::size_t count = 0;
};

/// The sphere's penetration into a box: depth, outward normal and closest
/// surface point (world); false when they do not touch
/// (hx::scene::sphere_box_contact, hx/scene/box_contact.h, the scene service's too).
bool sphere_box_contact(const Eigen::Vector3d& centre_m, double radius_m, const MovableBox& box, double& depth_m,
                        Eigen::Vector3d& normal, Eigen::Vector3d& point_m);

/// One haptic cycle with the world's movable objects: the walls, the
/// cylinder, every box the sphere touches and the object the glove holds
/// (`held_object`, an object_index; -1: none); `contacts` gets the objects'
/// reactions (the first kMaxObjectContacts in the boxes' order, the held
/// object's three last: its force and its couple). Never allocates.
WrenchRequest compute_wrench(const DemoEnvironmentModel& model, DemoEnvironmentData& data, const EffectorState& effector,
                             const MovableBox* boxes, std::size_t box_count, ObjectContacts& contacts,
                             int held_object = -1);

}  // namespace hx::demo_env
