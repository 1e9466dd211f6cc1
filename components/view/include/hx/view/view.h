// The live view's content (issue 15, docs/live_view.md): what hx_view sends
// as Foxglove's own schemas (idl/hx/foxglove.idl), built here without DDS.
//
//   hx/view/scene       foxglove::SceneUpdate   the scene's meshes, decimated for
//                                               display (decimate_scene), frame "world"
//   hx/view/live        foxglove::SceneUpdate   the platform's frame, its 8 strings
//                                               coloured by tension and the effector
//                                               circle (frame "platform"); the hand's
//                                               lookup curves, their hits and god
//                                               objects (frame "world")
//   hx/view/transforms  foxglove::FrameTransforms  world -> platform -> effector -> palm
//
// Frames are hx's (docs/frames.md): "world", "platform" (the frame's centre),
// "effector" (the circle's centre), "palm" (the glove's wrist frame).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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

/// What hx/view/live shows; absent parts are left out.
struct LiveInputs {
  const tension::Geometry* geometry = nullptr;                 ///< the platform's frame (required)
  std::optional<tension::EffectorPose> effector;              ///< platform frame (hx/cable/{platform}/effector)
  std::optional<std::array<double, tension::kStringCount>> tension_n;  ///< hx/cable/{platform}/state
  /// The hand (hx/lookup/{glove}/tables + hx/lookup/{glove}/frames + hx/scene/{glove}/curve_hits), world frame.
  struct Finger {
    Eigen::Vector3d base_world = Eigen::Vector3d::Zero();  ///< the curve frame's origin (the finger's root)
    std::vector<Eigen::Vector3d> curve_world;  ///< the lookup curve's samples
    Eigen::Vector3d fingertip_world = Eigen::Vector3d::Zero();
    std::optional<Eigen::Vector3d> hit_world;
    std::optional<Eigen::Vector3d> proxy_world;
  };
  std::optional<std::array<Finger, kFingers>> hand;
};

/// hx/view/live: entities "platform/frame", "platform/strings",
/// "platform/effector", "hand/model" (a skeleton: the palm through the
/// fingers' roots, each finger from its root to its fingertip),
/// "hand/curves", "hand/hits", "hand/god_objects".
foxglove::SceneUpdate live_update(const LiveInputs& inputs, int64_t stamp_ns);

/// hx/view/transforms: world -> platform, platform -> effector (when known),
/// effector -> palm.
foxglove::FrameTransforms frame_transforms(const Eigen::Isometry3d& world_from_platform,
                                           const std::optional<Eigen::Isometry3d>& platform_from_effector,
                                           const Eigen::Isometry3d& effector_from_palm, int64_t stamp_ns);

/// CLOCK_REALTIME ns as foxglove::Time.
foxglove::Time to_time(int64_t stamp_ns);

}  // namespace hx::view
