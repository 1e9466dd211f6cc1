#include "hx/core/topics.h"

namespace hx {

const std::vector<TopicInfo>& topic_registry() {
  static const std::vector<TopicInfo> registry = {
      {topics::kGloveState.name, "hx::GloveState", topics::kGloveState.qos_profile, "dexmo_gateway",
       "glove sensors (bend, abduction), what the device applies, safety counters"},
      {topics::kGloveCommand.name, "hx::GloveCommand", topics::kGloveCommand.qos_profile, "lookup_service",
       "per finger target and stiffness, answering a CurveFrames / GloveState"},
      {topics::kLookupTables.name, "hx::LookupTables", topics::kLookupTables.qos_profile, "lookup_service",
       "the sampled fingertip curves (latched)"},
      {topics::kCurveFrames.name, "hx::CurveFrames", topics::kCurveFrames.qos_profile, "lookup_service",
       "where each finger's curve lies in the world, per glove state"},
      {topics::kCurveHits.name, "hx::CurveHits", topics::kCurveHits.qos_profile, "scene_service",
       "first hit along each curve and the fingertip god objects, answering a CurveFrames"},
      {topics::kSceneInfo.name, "hx::SceneInfo", topics::kSceneInfo.qos_profile, "scene_service",
       "the loaded scene: meshes, bounds, materials (latched)"},
      {topics::kCableState.name, "hx::CableState", topics::kCableState.qos_profile, "cable_gateway",
       "string lengths and tensions, what the inner loop applies, safety counters (1 kHz)"},
      {topics::kCableEffector.name, "hx::EffectorState", topics::kCableEffector.qos_profile, "tension_solver",
       "effector pose, grasp radius and rates from the string lengths, answering a CableState"},
      {topics::kHandPose.name, "hx::HandPose", topics::kHandPose.qos_profile, "tension_solver",
       "world pose of the palm (the effector)"},
      {topics::kWrenchRequest.name, "hx::WrenchRequest", topics::kWrenchRequest.qos_profile,
       "scene_service / demo_environment", "the wrench and grasp stop to render, answering an EffectorState"},
      {topics::kCableCommand.name, "hx::CableCommand", topics::kCableCommand.qos_profile, "tension_solver",
       "string tensions and the grasp model, answering a CableState"},
      {topics::kEffectorContact.name, "hx::EffectorContact", topics::kEffectorContact.qos_profile, "scene_service",
       "the effector's contact with the scene"},
      {topics::kCableSimTruth.name, "hx::CableSimTruth", topics::kCableSimTruth.qos_profile, "cable_gateway (sim)",
       "what only the simulation knows: the hand's pose, felt force, true tensions"},
      {topics::kStatus.name, "hx::ComponentStatus", topics::kStatus.qos_profile, "every component",
       "state, rate, jitter, deadline misses and figures, 1 Hz"},
  };
  return registry;
}

const TopicInfo* find_topic(std::string_view name) {
  for (const TopicInfo& t : topic_registry())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace hx
