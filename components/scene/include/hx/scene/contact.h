// Proxy and contact queries against the scene with FCL 0.7 (one BVHModel<OBBRSS>
// per collider in a dynamic AABB tree broadphase):
//   (a) god-object proxy for a glove fingertip: a sphere that follows a goal
//       point but stays outside the surfaces (update_god_object);
//   (b) effector contact for the platform: sphere or capsule against the
//       scene, contact point, normal, penetration depth, closest distance
//       (effector_contact);
//   (c) haptic rendering for the platform: god-object + spring-damper wrench
//       (render_haptic_wrench), called by the node at 1 kHz;
//   (d) the same effector against hx_world's movable boxes at their current
//       poses (add_box_contacts, effector_box_contact: hx/scene/box_contact.h's
//       geometry and coupling, no FCL).
//
// Allocation: the queries reuse the requests, results and query objects held
// in ContactWorkspace, but FCL itself allocates inside fcl::collide (the
// contact vector, when there are contacts) and its BVH-vs-shape traversal;
// contact_test counts the heap allocations per call (see docs/scene.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <vector>

#include "hx/scene/box_contact.h"
#include "hx/scene/scene_model.h"

namespace hx::scene {

/// FCL structures over a SceneModel (which must outlive it). Immutable after
/// construction; queries take a ContactWorkspace.
///
/// Only colliders whose bounds meet `reachable_bounds` (the space the
/// effector or fingertip can reach, including its radius) get an FCL model:
/// the others can never be touched, and building OBBRSS trees for all
/// 904k triangles of the paper-scale scene takes ~4 s of CPU.
class ContactScene {
 public:
  explicit ContactScene(const SceneModel& model,
                        const Eigen::AlignedBox3d& reachable_bounds = Eigen::AlignedBox3d(
                            Eigen::Vector3d::Constant(-1e300), Eigen::Vector3d::Constant(1e300)));
  std::size_t modelled_collider_count() const;
  std::size_t modelled_triangle_count() const;
  ~ContactScene();
  ContactScene(const ContactScene&) = delete;
  ContactScene& operator=(const ContactScene&) = delete;

  const SceneModel& model() const { return model_; }
  double build_seconds() const { return build_seconds_; }
  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  const SceneModel& model_;
  std::unique_ptr<Impl> impl_;
  double build_seconds_ = 0.0;
};

/// The shape carried by the platform's effector, in the effector frame.
struct EffectorShape {
  enum class Kind { kSphere, kCapsule };
  Kind kind = Kind::kSphere;
  double radius_m = 0.02;
  double length_m = 0.0;  ///< capsule: length of the core segment, along the effector z axis
  Eigen::Vector3d center_in_effector = Eigen::Vector3d::Zero();
};

/// Result of effector_contact.
struct EffectorContact {
  bool in_contact = false;           ///< the shape touches or penetrates a collider
  double closest_distance_m = 0.0;   ///< separation when not in contact, 0 in contact
  double penetration_depth_m = 0.0;  ///< deepest penetration when in contact
  Eigen::Vector3d world_point = Eigen::Vector3d::Zero();   ///< contact / closest point on the scene
  Eigen::Vector3d world_normal = Eigen::Vector3d::Zero();  ///< unit, from the scene toward the effector
  int collider_id = -1;
  int material_id = -1;
};

/// Query objects and FCL requests/results, allocated once per caller.
class ContactWorkspace {
 public:
  ContactWorkspace();
  ~ContactWorkspace();
  ContactWorkspace(const ContactWorkspace&) = delete;
  ContactWorkspace& operator=(const ContactWorkspace&) = delete;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Contact of the effector shape placed at `world_from_effector` with the
/// scene. `max_distance_m` bounds the closest-distance search: when nothing is
/// nearer, closest_distance_m = max_distance_m and collider_id = -1.
void effector_contact(const ContactScene& scene, const EffectorShape& shape,
                      const Eigen::Isometry3d& world_from_effector, double max_distance_m,
                      ContactWorkspace& workspace, EffectorContact& contact);

/// State of a god-object (Zilles & Salisbury) sphere proxy.
struct GodObject {
  bool initialized = false;
  Eigen::Vector3d proxy = Eigen::Vector3d::Zero();  ///< sphere centre, world
  bool in_contact = false;
  Eigen::Vector3d contact_normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< on the scene
  int collider_id = -1;
  int material_id = -1;
  /// Free-space cache: after an update that ended free, nothing of the
  /// scene is nearer than free_clearance_m to the sphere at free_center.
  Eigen::Vector3d free_center = Eigen::Vector3d::Zero();
  double free_clearance_m = 0.0;  // 0: no cache
};

struct GodObjectOptions {
  double radius_m = 0.008;
  /// The proxy stops this far from a surface (so that it is free).
  double skin_m = 1e-4;
  int max_constraints = 3;
  int max_advance_steps = 24;
  /// In free space, the clearance around the proxy is measured up to this
  /// far; while the goal stays within that clearance (less twice the skin)
  /// of where it was measured, the proxy is the goal and no query runs: the
  /// proxy's path and the sphere at the goal lie in a ball known to be free.
  /// 0 disables the cache (every update queries the scene).
  double free_space_cache_m = 0.05;
};

/// Moves the proxy from its last free position toward `goal` (world), sliding
/// along the surfaces it meets (up to three constraint planes), and returns
/// the new proxy centre. The first call places the proxy at the goal.
Eigen::Vector3d update_god_object(const ContactScene& scene, const GodObjectOptions& options,
                                  const Eigen::Vector3d& goal, ContactWorkspace& workspace, GodObject& state);

/// Spring-damper haptic rendering for the platform effector.
struct HapticParameters {
  GodObjectOptions proxy;  ///< the effector's sphere (radius) used as god-object
  Eigen::Vector3d sphere_center_in_effector = Eigen::Vector3d::Zero();
  /// Spring stiffness per unit of the material's glove_stiffness a: k = this * a.
  double stiffness_n_per_m_per_a = 1000.0;
  double damping_n_s_per_m = 5.0;  ///< on the normal velocity while in contact
  double force_limit_n = 40.0;
};

struct EffectorSample {
  Eigen::Isometry3d world_from_effector = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity_m_per_s = Eigen::Vector3d::Zero();  ///< of the effector origin
};

/// (force x y z [N], moment x y z [N m] about the effector origin, grasp force [N]).
using Wrench7 = Eigen::Matrix<double, 7, 1>;

/// One haptic frame: updates the god-object toward the effector's sphere and
/// returns the wrench request. The force is k (proxy - sphere centre) minus
/// normal damping, never pulling toward the surface, limited to
/// force_limit_n; the moment is that of the force at the sphere centre; the
/// grasp force is 0. Zero wrench when out of contact.
Wrench7 render_haptic_wrench(const ContactScene& scene, const HapticParameters& parameters,
                             const EffectorSample& sample, ContactWorkspace& workspace, GodObject& state);

/// One box's share of the effector's contact with the moving objects.
struct BoxReaction {
  int object_index = -1;                                    ///< MovingBox::object_index
  Eigen::Vector3d force_on_hand_n = Eigen::Vector3d::Zero();  ///< this contact's share of the request (limited)
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();          ///< on the box: exactly -force_on_hand_n
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();          ///< where it acts, on the box's surface (world)
};
inline constexpr std::size_t kMaxBoxReactions = 8;  // ObjectWrench.forces' bound
struct BoxReactions {
  std::array<BoxReaction, kMaxBoxReactions> contacts;
  std::size_t count = 0;
};

/// The effector's core (world): its sphere's centre (a == b), or its
/// capsule's core segment a-b along the effector z.
void effector_core(const EffectorShape& shape, const Eigen::Isometry3d& world_from_effector, Eigen::Vector3d& a_m,
                   Eigen::Vector3d& b_m);

/// The effector against the moving boxes, added to the static scene's
/// `static_wrench` (render_haptic_wrench's): for each box the shape
/// penetrates (a sphere, or the capsule's core point deepest in), the
/// coupling's force (box_contact.h) acting at that core point, the box's
/// reaction its opposite at the box's surface point. The sum of the static
/// force and every box's is limited to `force_limit_n`, each contact scaled
/// by the same factor, so that each box gets exactly the opposite of the
/// hand's share from it. The hand's velocity is the effector origin's (as
/// render_haptic_wrench's damping). The moment is about the effector origin.
/// `reactions` gets the first kMaxBoxReactions contacts in the boxes' order.
/// A cylinder is passed over (as the demo environment's hand passes over the
/// seed's cylinder: a box's geometry would push it as its bounding box).
/// Never allocates.
Wrench7 add_box_contacts(const Wrench7& static_wrench, const EffectorShape& shape, const BoxCoupling& coupling,
                         double force_limit_n, const EffectorSample& sample, const MovingBox* boxes,
                         std::size_t box_count, BoxReactions& reactions);

/// `contact` (effector_contact's against the static scene) replaced by the
/// nearest of the boxes when one is nearer: the least signed separation
/// (minus the penetration in contact, else the closest distance up to
/// `max_distance_m`). A box's contact has collider_id -1 and the box's
/// material_id; its normal is the box's outward one (from the box toward
/// the effector); cylinders are left out, as add_box_contacts leaves them.
/// Returns the index into `boxes` of the box reported, -1 when the static
/// contact stays.
int effector_box_contact(const EffectorShape& shape, const Eigen::Isometry3d& world_from_effector,
                         const MovingBox* boxes, std::size_t box_count, double max_distance_m,
                         EffectorContact& contact);

}  // namespace hx::scene
