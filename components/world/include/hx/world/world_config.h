// hx_world's file (config/world/world.yaml): the scene whose movable objects
// it owns (relative to the file), the step, where static colliders are
// built, how long a device's force is held, and how long a start waits for
// the last published state. The node calls load_world_config before DDS
// starts: a bad value exits 2 naming file:line.
#pragma once

#include <string>

#include "hx/world/world_dynamics.h"

namespace hx::world {

struct WorldConfig {
  std::string scene_file;
  WorldOptions dynamics;
  /// A platform's newest ObjectWrench acts on every step until a newer one
  /// comes, for at most this long (an environment that stops pushes no more).
  double force_hold_s = 0.005;
  /// At start, how long the world waits for hx/world/objects of a previous
  /// run (transient local) before it starts from the scene file's poses.
  double resume_wait_s = 0.5;
  /// Where the last state is also kept on disk for a restart (hx/world/resume_file.h);
  /// relative to the file; empty: nowhere.
  std::string resume_file;
};

/// Reads a world file; `scene_override` (the node's --scene), when not
/// empty, replaces the scene it names. Throws hx::ConfigError naming
/// file:line and the offending value.
WorldConfig load_world_config(const std::string& file, const std::string& scene_override = "");

}  // namespace hx::world
