#include "hx/core/topics.h"

#include <algorithm>

#include "hx/core/security.h"

namespace hx {

const std::vector<TopicInfo>& topic_registry() {
  static const std::vector<TopicInfo> registry = {
      {topics::kGloveState.name, "hx::GloveState", topics::kGloveState.qos_profile, "dexmo_gateway",
       "glove sensors (bend, abduction), what the device applies, safety counters"},
      {topics::kGloveCommand.name, "hx::GloveCommand", topics::kGloveCommand.qos_profile, "lookup_service",
       "per finger target and stiffness, answering a CurveFrames / GloveState",
       {topics::kGloveState.name, "glove_state_seq", 2}},
      {topics::kLookupTables.name, "hx::LookupTables", topics::kLookupTables.qos_profile, "lookup_service",
       "the sampled fingertip curves (latched)"},
      {topics::kCurveFrames.name, "hx::CurveFrames", topics::kCurveFrames.qos_profile, "lookup_service",
       "where each finger's curve lies in the world, per glove state",
       {topics::kGloveState.name, "glove_state_seq", 1}},
      {topics::kCurveHits.name, "hx::CurveHits", topics::kCurveHits.qos_profile, "scene_service",
       "first hit along each curve and the fingertip god objects, answering a CurveFrames",
       {topics::kCurveFrames.name, "frame_seq", 0}},
      {topics::kGloveGrasp.name, "hx::GloveGrasp", topics::kGloveGrasp.qos_profile, "lookup_service",
       "the moving objects the fingers are stopped on and the one the hand holds, per glove state",
       {topics::kGloveState.name, "glove_state_seq", 0}},
      {topics::kSceneInfo.name, "hx::SceneInfo", topics::kSceneInfo.qos_profile, "scene_service",
       "the loaded scene: meshes, bounds, materials (latched)"},
      {topics::kCableState.name, "hx::CableState", topics::kCableState.qos_profile, "cable_gateway",
       "string lengths and tensions, what the inner loop applies, safety counters (1 kHz)"},
      {topics::kCableEffector.name, "hx::EffectorState", topics::kCableEffector.qos_profile, "tension_solver",
       "effector pose, grasp radius and rates from the string lengths, answering a CableState",
       {topics::kCableState.name, "cable_state_seq", 0}},
      {topics::kWrenchRequest.name, "hx::WrenchRequest", topics::kWrenchRequest.qos_profile,
       "scene_service / demo_environment", "the wrench and grasp stop to render, answering an EffectorState",
       {topics::kCableEffector.name, "effector_seq", 0}},
      {topics::kCableCommand.name, "hx::CableCommand", topics::kCableCommand.qos_profile, "tension_solver",
       "string tensions and the grasp model, answering a CableState",
       {topics::kCableState.name, "cable_state_seq", 0}},
      {topics::kEffectorContact.name, "hx::EffectorContact", topics::kEffectorContact.qos_profile, "scene_service",
       "the effector's contact with the scene"},
      {topics::kCableSimTruth.name, "hx::CableSimTruth", topics::kCableSimTruth.qos_profile, "cable_gateway (sim)",
       "what only the simulation knows: the hand's pose, felt force, true tensions"},
      {topics::kWorldObjects.name, "hx::WorldObjects", topics::kWorldObjects.qos_profile, "world",
       "every movable object's pose, velocities and applied force after each 1 kHz step"},
      {topics::kWorldLastState.name, "hx::WorldObjects", topics::kWorldLastState.qos_profile, "world",
       "the objects' state every 10 ms, latched: late joiners and a restarted hx_world resume from it"},
      {topics::kObjectWrench.name, "hx::ObjectWrench", topics::kObjectWrench.qos_profile,
       "scene_service / demo_environment",
       "the forces a platform's contact puts on the movable objects, answering an EffectorState",
       {topics::kCableEffector.name, "effector_seq", 0}},
      {topics::kFramesStatic.name, "hx::FrameTransforms", topics::kFramesStatic.qos_profile, "frames",
       "the lab's static transforms (world_from_platform, effector_from_palm), latched"},
      {topics::kViewScene.name, "foxglove::SceneUpdate", topics::kViewScene.qos_profile, "view",
       "the scene's meshes decimated for display (Foxglove's 3D panel, the built-in page), latched"},
      {topics::kViewLive.name, "foxglove::SceneUpdate", topics::kViewLive.qos_profile, "view",
       "the platform's strings coloured by tension, the effector, the hand's curves, hits and god objects, 30 Hz"},
      {topics::kViewTransforms.name, "foxglove::FrameTransforms", topics::kViewTransforms.qos_profile, "view",
       "world -> platform -> effector -> palm for the 3D view, 30 Hz"},
      {topics::kStatus.name, "hx::ComponentStatus", topics::kStatus.qos_profile, "every component",
       "state, rate, jitter, deadline misses and figures, 1 Hz"},
      {topics::kReplayControl.name, "hx::ReplayControl", topics::kReplayControl.qos_profile,
       "hx replay-control / a viewer", "pause, resume, step, seek, rate of a running hx replay"},
      {topics::kReplayState.name, "hx::ReplayState", topics::kReplayState.qos_profile, "hx replay",
       "where a replay is: position, rate, paused, messages sent"},
  };
  return registry;
}

}  // namespace hx

namespace hx::security {

// The grants of DDS Security (docs/security.md, "Roles"), beside the
// registry above: what each component publishes and reads. Every component
// publishes hx/diagnostics/status; a tool reads as an observer.
namespace {
// The grant of every instance of a registry topic: hx/glove/*/state.
std::string every_instance(std::string_view name) { return topic_for(name, DeviceNames{"*", "*"}); }
// What hx replay reads: every topic (--compare) and the controls, but not its own state.
std::vector<std::string> replay_reads() {
  std::vector<std::string> out;
  for (const TopicInfo& t : topic_registry())
    if (t.name != topics::kReplayState.name) out.push_back(every_instance(t.name));
  return out;
}
std::vector<std::string> replayable() {
  std::vector<std::string> out;
  for (const TopicInfo& t : topic_registry())
    if (t.name != topics::kCableCommand.name && t.name != topics::kGloveCommand.name)
      out.push_back(every_instance(t.name));
  return out;
}
}  // namespace

const std::vector<Role>& roles() {
  // A device's topics are granted for every instance here (hx/glove/*/state);
  // an identity of one instance gets that instance's (hx security add --glove).
  const auto n = every_instance;
  const std::string status = n(topics::kStatus.name);
  static const std::vector<Role> all = {
      {"cable_gateway", "the string platform's gateway",
       {n(topics::kCableState.name), n(topics::kCableSimTruth.name), status}, {n(topics::kCableCommand.name)}},
      {"dexmo_gateway", "the glove's gateway", {n(topics::kGloveState.name), status},
       {n(topics::kGloveCommand.name), n(topics::kCableSimTruth.name)}},  // sim truth: --hand-from-platform
      {"tension_solver", "the only writer of string tensions",
       {n(topics::kCableCommand.name), n(topics::kCableEffector.name), status},
       {n(topics::kCableState.name), n(topics::kWrenchRequest.name)}},
      {"lookup_service", "the only writer of glove commands",
       {n(topics::kGloveCommand.name), n(topics::kLookupTables.name), n(topics::kCurveFrames.name),
        n(topics::kGloveGrasp.name), status},
       {n(topics::kGloveState.name), n(topics::kCurveHits.name), n(topics::kCableEffector.name),
        n(topics::kFramesStatic.name)}},
      {"frames", "hx_frames, the one owner of the lab's static transforms", {n(topics::kFramesStatic.name), status}, {}},
      {"scene_service", "the scene collision service",
       {n(topics::kCurveHits.name), n(topics::kSceneInfo.name), n(topics::kWrenchRequest.name), n(topics::kEffectorContact.name),
        n(topics::kObjectWrench.name), status},
       {n(topics::kCurveFrames.name), n(topics::kLookupTables.name), n(topics::kCableEffector.name),
        n(topics::kFramesStatic.name), n(topics::kWorldObjects.name)}},
      {"view", "hx_view, the live view's scene: reads the loops, writes hx/view/*",
       {n(topics::kViewScene.name), n(topics::kViewLive.name), n(topics::kViewTransforms.name), status},
       {n(topics::kFramesStatic.name), n(topics::kCableEffector.name), n(topics::kCableState.name),
        n(topics::kLookupTables.name), n(topics::kCurveFrames.name), n(topics::kCurveHits.name),
        n(topics::kWrenchRequest.name), n(topics::kWorldObjects.name)}},
      {"demo_environment", "the platform's demo scene",
       {n(topics::kWrenchRequest.name), n(topics::kObjectWrench.name), status},
       {n(topics::kCableEffector.name), n(topics::kWorldObjects.name), n(topics::kFramesStatic.name),
        n(topics::kGloveGrasp.name)}},
      // It reads its own topic: a restart resumes from the last state published.
      {"world", "hx_world, the one owner of the movable objects' dynamics",
       {n(topics::kWorldObjects.name), n(topics::kWorldLastState.name), status},
       {n(topics::kObjectWrench.name), n(topics::kWorldLastState.name)}},
      {"recorder", "reads every topic, publishes only its status", {status}, {"hx/*"}},
      // hx bridge (docs/bridge.md): Foxglove clients see every topic; its
      // --allow-publish topics need an identity whose role grants them.
      {"bridge", "hx bridge: reads every topic for Foxglove clients, publishes only its status", {status}, {"hx/*"}},
      // hx replay into a secure lab: every topic of the registry but the
      // devices' commands, which stay the solver's and the lookup's (replay
      // those with their identity, deliberately: --identity tension_solver).
      // It reads every topic for --compare (the component under test's outputs).
      {"replay", "hx replay: publishes every recorded topic but the device commands, reads every topic",
       replayable(), replay_reads()},
      // Its status too: a node run as operator (hx bridge --identity operator
      // --allow-publish hx/replay/control) publishes one like every node; and
      // the view topics an observer reads, which the live view's page shows.
      {"operator", "a person or a script at a tool: what an observer reads, and drives hx replay",
       {n(topics::kReplayControl.name), status},
       {n(topics::kCableState.name), n(topics::kGloveState.name), n(topics::kCableEffector.name),
        n(topics::kSceneInfo.name), n(topics::kLookupTables.name), n(topics::kEffectorContact.name),
        n(topics::kFramesStatic.name), n(topics::kWorldObjects.name), n(topics::kWorldLastState.name), status,
        n(topics::kViewScene.name), n(topics::kViewLive.name), n(topics::kViewTransforms.name),
        n(topics::kReplayState.name)}},
      {"probe", "hx_probe, the DDS benchmarks and checks: hx/bench/* and hx/demo/* only",
       {"hx/bench/*", "hx/demo/*", status}, {"hx/bench/*", "hx/demo/*"}},
      {"observer", "third-party clients and the hx tools: reads states, poses, the scene and statuses, writes nothing",
       {},
       {n(topics::kCableState.name), n(topics::kGloveState.name), n(topics::kCableEffector.name),
        n(topics::kSceneInfo.name), n(topics::kLookupTables.name), n(topics::kEffectorContact.name),
        n(topics::kFramesStatic.name), n(topics::kWorldObjects.name), n(topics::kWorldLastState.name), status,
        n(topics::kViewScene.name),
        n(topics::kViewLive.name),
        n(topics::kViewTransforms.name)}},
  };
  return all;
}

const Role* find_role(std::string_view name) {
  for (const Role& r : roles())
    if (r.name == name) return &r;
  return nullptr;
}

bool is_tool_role(std::string_view name) {
  for (const char* tool : {"recorder", "bridge", "replay", "operator", "probe", "observer"})
    if (name == tool) return true;
  return false;
}

}  // namespace hx::security

namespace hx {

namespace {
constexpr std::string_view kGlovePlaceholder = "{glove}";
constexpr std::string_view kPlatformPlaceholder = "{platform}";
}  // namespace

std::string device_name_error(std::string_view name) {
  if (name.empty()) return "a device name cannot be empty";
  // Its frames (platform_<name>, effector_<name>) have at most 31 characters.
  if (name.size() > 20) return "a device name has at most 20 characters";
  if (name[0] < 'a' || name[0] > 'z') return "a device name starts with a lower-case letter";
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
      return std::string("a device name has only a-z, 0-9 and _ (not '") + c + "')";
  return "";
}

bool is_topic_pattern(std::string_view name) {
  return name.find(kGlovePlaceholder) != std::string_view::npos ||
         name.find(kPlatformPlaceholder) != std::string_view::npos;
}

std::string topic_for(std::string_view pattern, const DeviceNames& devices) {
  std::string out;
  out.reserve(pattern.size() + 16);
  for (std::size_t i = 0; i < pattern.size();) {
    if (pattern.compare(i, kGlovePlaceholder.size(), kGlovePlaceholder) == 0) {
      out += devices.glove;
      i += kGlovePlaceholder.size();
    } else if (pattern.compare(i, kPlatformPlaceholder.size(), kPlatformPlaceholder) == 0) {
      out += devices.platform;
      i += kPlatformPlaceholder.size();
    } else {
      out += pattern[i++];
    }
  }
  return out;
}

bool topic_matches(std::string_view pattern, std::string_view name, DeviceNames* devices) {
  DeviceNames found;
  std::size_t i = 0;  // in pattern
  std::size_t j = 0;  // in name
  while (i < pattern.size()) {
    const bool glove = pattern.compare(i, kGlovePlaceholder.size(), kGlovePlaceholder) == 0;
    const bool platform = !glove && pattern.compare(i, kPlatformPlaceholder.size(), kPlatformPlaceholder) == 0;
    if (!glove && !platform) {
      if (j >= name.size() || name[j] != pattern[i]) return false;
      ++i;
      ++j;
      continue;
    }
    const std::size_t end = std::min(name.find('/', j), name.size());
    const std::string_view segment = name.substr(j, end - j);
    if (!device_name_error(segment).empty()) return false;
    (glove ? found.glove : found.platform) = std::string(segment);
    i += (glove ? kGlovePlaceholder : kPlatformPlaceholder).size();
    j = end;
  }
  if (j != name.size()) return false;
  if (devices) *devices = std::move(found);
  return true;
}

const TopicInfo* find_topic(std::string_view name) {
  for (const TopicInfo& t : topic_registry())
    if (t.name == name) return &t;
  for (const TopicInfo& t : topic_registry())
    if (is_topic_pattern(t.name) && topic_matches(t.name, name)) return &t;
  return nullptr;
}

std::string answered_topic(const TopicInfo& info, std::string_view name) {
  if (!info.answers.answers_an_input()) return "";
  DeviceNames devices;
  if (!topic_matches(info.name, name, &devices)) return std::string(info.answers.input_topic);
  return topic_for(info.answers.input_topic, devices);
}

const TopicInfo* find_answering_type(std::string_view type_name) {
  if (type_name.substr(0, 2) == "::") type_name.remove_prefix(2);
  for (const TopicInfo& t : topic_registry())
    if (t.type_name == type_name && t.answers.answers_an_input()) return &t;
  return nullptr;
}

}  // namespace hx
