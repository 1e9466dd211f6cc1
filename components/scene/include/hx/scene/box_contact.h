// A hand against one of hx_world's movable boxes at its current pose: the
// geometry (a sphere, or a capsule's core segment, against an oriented box:
// depth, outward normal, closest point) and the virtual coupling's force
// (docs/scene.md, "Coupling"). One place for the two environments that
// render the boxes for a platform's hand, the demo environment
// (hx_demo_environment --world) and the scene service: Eigen only, so that
// linking it brings neither FCL nor Embree nor Bullet.
//
// The coupling is a spring-damper on the hand's penetration d into the box
// along the box's outward normal n at the closest point p, pushing only:
//   F_hand = (k_o d + b_o max(0, -(v_hand - v_box(p)) . n)) n,
//   v_box(p) = v + omega x (p - c),   F_box = -F_hand at p.
// The damper acts on the relative velocity, so it never drags a box moving
// with the hand; b_o > k_o (T/2 + delay) keeps it passive through the loop
// (docs/scene.md: 20 > 3000 (0.0005 + 0.005) = 16.5 N s/m).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>

namespace hx::scene {

/// A movable object (hx_world's, hx/world/objects) at its current pose, a box
/// or an upright cylinder (its axis the object's z), for the curve query and
/// the effector: per-object transforms, no BVH to refit (the movable objects
/// are few; docs/scene.md, "Curves against the moving objects").
struct MovingBox {
  Eigen::Isometry3d world_from_box = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d box_from_world = Eigen::Isometry3d::Identity();  ///< its inverse (place() sets both)
  /// A box's half edges; a cylinder's (r, r, height / 2).
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();
  double bounding_radius_m = 0.0;  ///< |half_size_m|: a segment farther from the centre misses
  bool cylinder = false;
  Eigen::Vector3d linear_velocity_mps = Eigen::Vector3d::Zero();     ///< of its centre, world
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  ///< world
  int material_id = 0;
  int object_index = -1;
  /// Puts the object at `world_from_box` with bounding edges `size_m` (a
  /// cylinder's: 2 r, 2 r, height).
  void place(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size_m, bool is_cylinder = false) {
    world_from_box = pose;
    box_from_world = pose.inverse();
    half_size_m = 0.5 * size_m;
    bounding_radius_m = half_size_m.norm();
    cylinder = is_cylinder;
  }
};

/// A point against a box: its signed distance to the surface (< 0 inside),
/// the box's outward unit normal there and the nearest surface point (world).
/// Inside, the nearest face (the first of equals in x, y, z order) and the
/// point's projection onto it.
struct BoxPoint {
  double signed_distance_m = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
};
BoxPoint closest_on_box(const Eigen::Vector3d& point_m, const Eigen::Isometry3d& world_from_box,
                        const Eigen::Vector3d& half_size_m);

/// A hand's sphere penetrating a box.
struct BoxContact {
  double depth_m = 0.0;                                 ///< > 0: radius less the signed distance
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();     ///< the box's outward normal at point_m (world)
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();    ///< on the box's surface (world)
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();   ///< the sphere's centre the force on the hand acts at
};

/// The sphere (centre, radius) against the box; false when they do not touch
/// (the centre at least `radius_m` outside).
bool sphere_box_contact(const Eigen::Vector3d& centre_m, double radius_m, const Eigen::Isometry3d& world_from_box,
                        const Eigen::Vector3d& half_size_m, BoxContact& contact);

/// The point of segment a-b deepest in the box (least signed distance;
/// outside, the nearest; the middle of the deepest stretch when a stretch
/// of the segment is equally deep, as a capsule lying on a face). The signed
/// distance along a segment is convex, so a golden-section search finds it
/// (no allocation: 70 point-box evaluations, 170 on a stretch).
Eigen::Vector3d segment_point_deepest_in_box(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m,
                                             const Eigen::Isometry3d& world_from_box,
                                             const Eigen::Vector3d& half_size_m);

/// The capsule of core segment a-b and `radius_m` against the box: the
/// sphere at segment_point_deepest_in_box. False when they do not touch.
bool capsule_box_contact(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, double radius_m,
                         const Eigen::Isometry3d& world_from_box, const Eigen::Vector3d& half_size_m,
                         BoxContact& contact);

/// The box's velocity at `point_m`: v + omega x (point - centre).
inline Eigen::Vector3d box_velocity_at(const Eigen::Vector3d& linear_mps, const Eigen::Vector3d& angular_radps,
                                       const Eigen::Vector3d& box_centre_m, const Eigen::Vector3d& point_m) {
  return linear_mps + angular_radps.cross(point_m - box_centre_m);
}

/// The hand-box coupling's parameters (k_o, b_o).
struct BoxCoupling {
  double stiffness_n_per_m = 3000.0;
  double damping_n_s_per_m = 20.0;
};

/// The coupling's normal force on the hand, k_o d + b_o max(0, closing
/// speed), never negative; `relative_velocity_mps` is v_hand - v_box(p).
/// The force on the hand is this times contact.normal, the box's its opposite.
inline double coupling_normal_force_n(const BoxContact& contact, const BoxCoupling& coupling,
                                      const Eigen::Vector3d& relative_velocity_mps) {
  const double closing_mps = -relative_velocity_mps.dot(contact.normal);  // > 0: the hand goes further in
  return std::max(0.0, coupling.stiffness_n_per_m * contact.depth_m +
                           coupling.damping_n_s_per_m * std::max(0.0, closing_mps));
}

}  // namespace hx::scene
