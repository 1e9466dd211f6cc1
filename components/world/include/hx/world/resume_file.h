// The world's last state on disk, for a restart (docs/scene.md, "Movable
// objects"). DDS transient-local durability is kept by the writer: once
// hx_world is killed, nobody holds hx/world/last_state, so a restarted
// hx_world would hear nothing. hx_world therefore also writes the state it
// publishes on hx/world/last_state to `resume_file` (every 10 ms, off its
// loop, written to a temporary file and renamed, so a reader never sees half
// a file), and a restart that hears no live hx/world/last_state resumes from
// it. Doubles are written with 17 significant digits: the state read back is
// the state written.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hx/world/world_dynamics.h"

namespace hx::world {

struct WorldSnapshot {
  int64_t step = 0;
  std::vector<std::string> names;
  std::vector<ObjectState> states;
};

/// Writes `snapshot` to `path` (via path.tmp and a rename); false on an I/O error.
bool write_resume_file(const std::string& path, const WorldSnapshot& snapshot);
/// Reads a file write_resume_file wrote; empty when it is absent, else why it
/// cannot be used ("line 3: ...") when it is malformed.
std::string read_resume_file(const std::string& path, WorldSnapshot& snapshot, bool& found);

}  // namespace hx::world
