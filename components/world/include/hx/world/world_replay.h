// A recording's world re-stepped by the engine (hx_world --replay): the
// deterministic replay of issue 27's "Recorded and replayed".
//
// hx_world steps on its own clock, and which step a platform's force lands
// in depends on when it arrives, so replaying the recorded object_wrench
// over DDS into a running world cannot repeat it. What can: every
// hx/world/objects state carries the net force and torque the devices
// applied in the step that led to it (WorldObject.applied_*). From the
// scene file's poses (where a world that did not resume starts), each
// recorded step is stepped again with its recorded forces, and the result
// compared with the recorded state. Steps before the recording began are
// stepped with no force (the recorder joined late; a device force then
// shows as a mismatch at the first recorded step). A gap in the recording
// loses that step's forces: the engine is put at the next recorded state
// (set_state, which drops Bullet's contact caches) and the comparison goes
// on from there, counted as a re-sync.
#pragma once

#include <cstdint>
#include <string>

#include "hx/scene/scene_model.h"
#include "hx/world/world_dynamics.h"

namespace hx::world {

struct ReplayFigures {
  std::size_t recorded = 0;          ///< distinct steps of hx/world/objects in the file
  int64_t first_step = 0, last_step = 0;
  int64_t stepped_before = 0;        ///< steps before the recording's first, stepped with no force
  std::size_t compared = 0, resyncs = 0;
  double max_position_error_m = 0.0, max_orientation_error_rad = 0.0, max_velocity_error_mps = 0.0;
  int64_t worst_step = 0;            ///< where the position error is largest
  std::string worst_object;
};

/// Re-steps `file`'s hx/world/objects with `scene` and `options`. Throws
/// std::runtime_error naming the file when it has no hx/world/objects, or
/// its objects are not the scene's movable objects (count, names).
ReplayFigures replay_recording(const std::string& file, const scene::SceneModel& scene, const WorldOptions& options);

}  // namespace hx::world
