// The live view's content (issue 15, docs/live_view.md): what hx_view sends
// as Foxglove's own schemas (idl/hx/foxglove.idl), built here without DDS.
//
//   hx/view/scene       foxglove::SceneUpdate   the scene's meshes, decimated for
//                                               display (decimate_scene), frame "world"
//   hx/view/live        foxglove::SceneUpdate   every platform's frame, its 8 strings
//                                               coloured by tension and the effector
//                                               circle (frame "platform_{p}"); every
//                                               hand's lookup curves, their hits and god
//                                               objects (frame "world"); each device in
//                                               its own colour, with a text label
//   hx/view/transforms  foxglove::FrameTransforms  the frame tree: world -> platform_{p}
//                                               -> effector_{p} -> palm_{g}
//
// Frames are hx's (docs/frames.md): "world", "platform_{p}" (platform p's
// frame's centre), "effector_{p}" (its circle's centre), "palm_{g}" (glove
// g's wrist frame).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hx/core/frames.h"
#include "hx/core/topic_registry.h"
#include "hx/foxglove.h"
#include "hx/scene/scene_model.h"
#include "hx/tension/geometry.h"

namespace hx::view {

inline constexpr int kFingers = 5;

/// A collider simplified for display: vertex clustering on a grid of
/// `cell_m` (every vertex moves to the mean of its cell's vertices,
/// triangles that collapse are dropped, duplicates kept once).
struct DisplayMesh {
  std::string name;
  int material_id = 0;
  double cell_m = 0.0;  ///< the grid it was clustered on
  std::vector<Eigen::Vector3f> vertices;
  std::vector<uint32_t> indices;  ///< triples
};
struct DecimatedScene {
  std::vector<DisplayMesh> meshes;
  double relative_cell = 0.0;  ///< each collider's cell, as a fraction of its bounds' diagonal
  std::size_t triangles_in = 0;
  std::size_t triangles_out = 0;
};

/// One collider clustered on a grid of `cell_m` (> 0).
DisplayMesh cluster_vertices(const scene::Collider& collider, double cell_m);
/// The whole scene within `max_triangles` (the display budget: one latched
/// sample, a few MB): each collider clustered on a cell that is the same
/// fraction of its own size (its bounds' diagonal), never below
/// `min_cell_m`, so that a book keeps its shape beside a house; the finest
/// fraction, from 1/1024 doubling, that meets the budget.
DecimatedScene decimate_scene(const scene::SceneModel& model, std::size_t max_triangles, double min_cell_m = 0.001);

/// hx/view/scene: one TriangleListPrimitive entity per mesh, coloured by material.
foxglove::SceneUpdate scene_update(const DecimatedScene& scene, const std::vector<scene::Material>& materials,
                                   int64_t stamp_ns);

/// A string's colour: blue at Tmin through green to red at Tmax.
foxglove::base::Color tension_color(double tension_n, double tension_min_n, double tension_max_n);

/// What hx/view/live shows, for every device: absent parts are left out.
struct LiveInputs {
  /// One platform (hx/cable/{name}/...), drawn in its frame platform_{name}.
  struct Platform {
    std::string name{DeviceNames::kDefaultPlatform};
    const tension::Geometry* geometry = nullptr;                 ///< its frame (required)
    std::optional<tension::EffectorPose> effector;              ///< platform frame (hx/cable/{name}/effector)
    std::optional<std::array<double, tension::kStringCount>> tension_n;  ///< hx/cable/{name}/state
    std::optional<Eigen::Vector3d> wrench_force_n;  ///< platform frame (hx/cable/{name}/wrench_request)
  };
  /// A hand's finger (hx/lookup/{glove}/tables + hx/lookup/{glove}/frames +
  /// hx/scene/{glove}/curve_hits), world frame.
  struct Finger {
    Eigen::Vector3d base_world = Eigen::Vector3d::Zero();  ///< the curve frame's origin (the finger's root)
    std::vector<Eigen::Vector3d> curve_world;  ///< the lookup curve's samples
    Eigen::Vector3d fingertip_world = Eigen::Vector3d::Zero();
    std::optional<Eigen::Vector3d> hit_world;
    std::optional<Eigen::Vector3d> proxy_world;
  };
  /// One glove's hand.
  struct Hand {
    std::string name{DeviceNames::kDefaultGlove};
    std::array<Finger, kFingers> fingers;
  };
  /// A movable object of hx_world (hx/world/objects), world frame.
  struct Object {
    std::string name;
    Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< a box's edges; a cylinder's (2 r, 2 r, h)
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    bool cylinder = false;  ///< upright on its z: a CylinderPrimitive
  };
  std::vector<Platform> platforms;
  std::vector<Hand> hands;
  std::vector<Object> objects;
  bool objects_live = true;  ///< false: hx_world silent (the objects as last published, greyed)
};

/// Device k's colour among the devices of its kind (platforms and hands
/// each have their own palette of kDeviceColors; the first platform amber,
/// the first hand skin).
inline constexpr int kDeviceColors = 6;
foxglove::base::Color platform_color(std::size_t k);
foxglove::base::Color hand_color(std::size_t k);

/// hx/view/live: for platform p (the k-th), in frame platform_{p}:
/// "platform_{p}/frame" (its 12 edges, in its colour, and a text label "platform p"),
/// "platform_{p}/strings" (coloured by tension, 4 px wide; metadata: each
/// string's tension, tension_min_n, tension_max_n), "platform_{p}/effector" (the
/// circle, in its colour), "platform_{p}/wrench" when the wrench request is
/// known (the force as a pink arrow from the effector's centre, 1 cm per N,
/// none below 0.05 N); for glove g (the k-th), in frame world:
/// "hand_{g}/model" (a skeleton in its colour: the palm through the fingers'
/// roots, each finger from its root to its fingertip; a text label "hand g"
/// above the palm), "hand_{g}/curves" (in its colour), "hand_{g}/hits",
/// "hand_{g}/god_objects"; and when there are movable objects, in frame
/// world, "world/objects": each a cube at its pose (light blue, grey while
/// hx_world is silent) with a text label of its name above it (metadata:
/// "live" true or false).
foxglove::SceneUpdate live_update(const LiveInputs& inputs, int64_t stamp_ns);

/// hx/view/transforms: every link of the frame tree (`tree`, hx/frames/static:
/// world -> platform_a, effector_a -> palm_right, ...), world -> platform_{p}
/// (identity) for a platform of `platforms_from_effector` the tree does not
/// place yet, and platform_{p} -> effector_{p} for each platform whose effector
/// is known.
foxglove::FrameTransforms frame_transforms(
    const std::vector<FrameLink>& tree,
    const std::vector<std::pair<std::string, std::optional<Eigen::Isometry3d>>>& platforms_from_effector,
    int64_t stamp_ns);

/// Why `names`, given to `option` (--gloves, --platforms), is not a list of
/// devices ("" when it is): empty, a name that is not a device name
/// (hx::device_name_error), or a name given twice; names the option and the value.
std::string device_list_error(std::string_view option, const std::vector<std::string>& names);

/// CLOCK_REALTIME ns as foxglove::Time.
foxglove::Time to_time(int64_t stamp_ns);

}  // namespace hx::view
