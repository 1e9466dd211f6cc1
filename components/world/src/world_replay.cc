#include "hx/world/world_replay.h"

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "hx/recorder/mcap_reader.h"
#include "hx/worldPubSubTypes.h"

namespace hx::world {
namespace {

Eigen::Vector3d vec(const hx::Vector3& v) { return {v.x(), v.y(), v.z()}; }

ObjectState recorded_state(const hx::WorldObject& o) {
  ObjectState s;
  s.position_m = vec(o.world_from_object().position());
  const hx::Quaternion& q = o.world_from_object().orientation();
  s.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  s.linear_velocity_mps = vec(o.linear_velocity());
  s.angular_velocity_radps = vec(o.angular_velocity());
  return s;
}

/// Every hx/world/objects state of the file, by step (the first of a repeat).
std::map<int64_t, hx::WorldObjects> read_states(const std::string& file) {
  recorder::McapReader reader = recorder::McapReader::openFile(file);
  std::map<int64_t, hx::WorldObjects> out;
  hx::WorldObjectsPubSubType type;
  hx::WorldObjects sample;
  reader.readMessages(recorder::ReadOrder::kLogTime, [&](const recorder::MessageView& m) {
    if (m.channel->topic != "hx/world/objects") return true;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.size));
    std::copy(m.data, m.data + m.size, payload.data);
    payload.length = static_cast<uint32_t>(m.size);
    if (type.deserialize(&payload, &sample)) out.emplace(static_cast<int64_t>(sample.step()), sample);
    return true;
  });
  return out;
}

}  // namespace

ReplayFigures replay_recording(const std::string& file, const scene::SceneModel& scene, const WorldOptions& options) {
  const std::map<int64_t, hx::WorldObjects> states = read_states(file);
  if (states.empty()) throw std::runtime_error(file + ": no hx/world/objects in the recording (nothing to replay)");
  WorldDynamics world(scene, options);
  const std::size_t n = world.object_count();
  for (const auto& [step, s] : states) {
    if (s.objects().size() != n)
      throw std::runtime_error(file + ": step " + std::to_string(step) + " has " + std::to_string(s.objects().size()) +
                               " objects, the scene " + std::to_string(n) + " movable ones (another scene?)");
    for (std::size_t i = 0; i < n; ++i)
      if (s.objects()[i].name().to_string() != world.object(i).name)
        throw std::runtime_error(file + ": object " + std::to_string(i) + " is '" + s.objects()[i].name().to_string() +
                                 "', the scene's '" + world.object(i).name + "' (another scene?)");
  }
  ReplayFigures f;
  f.recorded = states.size();
  f.first_step = states.begin()->first;
  f.last_step = states.rbegin()->first;
  f.stepped_before = f.first_step - 1;
  while (world.step_count() < f.first_step - 1) world.step();  // before the recorder joined: no force
  for (const auto& [step, s] : states) {
    if (step != world.step_count() + 1) {  // a gap: that step's forces are not in the file
      ++f.resyncs;
      for (std::size_t i = 0; i < n; ++i) world.set_state(i, recorded_state(s.objects()[i]));
      world.restore_step_count(step);
      continue;
    }
    for (std::size_t i = 0; i < n; ++i)
      world.apply_wrench(i, vec(s.objects()[i].applied_force_n()), vec(s.objects()[i].applied_torque_nm()));
    world.step();
    for (std::size_t i = 0; i < n; ++i) {
      const ObjectState got = world.state(i), want = recorded_state(s.objects()[i]);
      const double position = (got.position_m - want.position_m).norm();
      if (position > f.max_position_error_m || f.worst_object.empty()) {
        if (position > f.max_position_error_m) f.max_position_error_m = position;
        f.worst_step = step;
        f.worst_object = world.object(i).name;
      }
      f.max_orientation_error_rad = std::max(f.max_orientation_error_rad, got.orientation.angularDistance(want.orientation));
      f.max_velocity_error_mps = std::max(f.max_velocity_error_mps, (got.linear_velocity_mps - want.linear_velocity_mps).norm());
    }
    ++f.compared;
  }
  return f;
}

}  // namespace hx::world
