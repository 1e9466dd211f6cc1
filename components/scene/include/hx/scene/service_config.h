// The scene service's file (config/scenes/service.yaml) as hx_scene_service
// reads it at start: the scene it loads (relative to the file), the world
// box where contact is modelled, the fingertip proxies, the platform's
// haptics (with the coupling to hx_world's movable boxes) and the effector
// contact report's rate. The node and
// tests/fuzz/fuzz_scene_service_yaml.cc both call load_service_config, so
// that the fuzzer tests the loader that runs.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

#include "hx/scene/contact.h"

namespace hx::scene {

struct ServiceConfig {
  std::string scene_file;
  Eigen::AlignedBox3d contact_region;  // world: FCL models only for colliders meeting it
  GodObjectOptions fingertip_proxy;
  HapticParameters haptics;
  BoxCoupling box_coupling;  // the effector against hx_world's boxes (haptics.object_*)
  EffectorShape effector_shape;
  int64_t effector_contact_period_ns = 10'000'000;  // hx/scene/{platform}/effector_contact: a report, not a loop
};

/// Reads a scene service file; `scene_override` (the node's --scene), when
/// not empty, replaces the scene it names. Throws hx::ConfigError naming
/// file:line, the key and the offending value (also for the keys that moved
/// elsewhere: world_from_platform_translation_m, reachable_half_extent_m).
ServiceConfig load_service_config(const std::string& file, const std::string& scene_override = "");

}  // namespace hx::scene
