// The topic registry: the name, type and QoS profile of every topic of the
// hx contract, in one place. Components declare their ports from it
// (hx/core/component.h), the CLI and the recorder look topics up in it, and
// a test checks README.md's topic table against it. The type-erased entries
// (TopicInfo, with what each topic answers) are in hx/core/topic_registry.h.
//
//   hx::Output<hx::topics::CableCommand> out = output(hx::topics::kCableCommand);
#pragma once

#include <string_view>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "hx/foxglovePubSubTypes.h"
#include "hx/framesPubSubTypes.h"
#include "hx/glovePubSubTypes.h"
#include "hx/lookupPubSubTypes.h"
#include "hx/replayPubSubTypes.h"
#include "hx/scenePubSubTypes.h"
#include "hx/worldPubSubTypes.h"
#include "hx/core/topic_registry.h"

namespace hx {

/// A topic of the contract: its name (a pattern for a device's topic:
/// hx/core/topic_registry.h) and QoS profile, typed by its PubSubType.
template <class PubSubTypeT>
struct TopicSpec {
  using PubSubType = PubSubTypeT;
  using Data = typename PubSubTypeT::type;
  std::string_view name;
  std::string_view qos_profile;  // config/dds/hx_profiles.xml
  /// The topic of these devices ("hx/glove/left/state"); a world-wide topic's own name.
  std::string of(const DeviceNames& devices) const { return topic_for(name, devices); }
  /// Whether it serves one device (its name is a pattern).
  bool per_device() const { return is_topic_pattern(name); }
};

namespace topics {
// Glove loop (seed 000).
inline constexpr TopicSpec<GloveStatePubSubType> kGloveState{"hx/glove/{glove}/state", "control_slow"};
inline constexpr TopicSpec<GloveCommandPubSubType> kGloveCommand{"hx/glove/{glove}/command", "control_slow"};
inline constexpr TopicSpec<LookupTablesPubSubType> kLookupTables{"hx/lookup/{glove}/tables", "latched"};
inline constexpr TopicSpec<CurveFramesPubSubType> kCurveFrames{"hx/lookup/{glove}/frames", "control_slow"};
inline constexpr TopicSpec<CurveHitsPubSubType> kCurveHits{"hx/scene/{glove}/curve_hits", "control_slow"};
inline constexpr TopicSpec<GloveGraspPubSubType> kGloveGrasp{"hx/lookup/{glove}/grasp", "control_slow"};
inline constexpr TopicSpec<SceneInfoPubSubType> kSceneInfo{"hx/scene/info", "latched"};
// Platform loop (seed 001).
inline constexpr TopicSpec<CableStatePubSubType> kCableState{"hx/cable/{platform}/state", "control_fast"};
inline constexpr TopicSpec<EffectorStatePubSubType> kCableEffector{"hx/cable/{platform}/effector", "control_fast"};
inline constexpr TopicSpec<WrenchRequestPubSubType> kWrenchRequest{"hx/cable/{platform}/wrench_request", "control_fast"};
inline constexpr TopicSpec<CableCommandPubSubType> kCableCommand{"hx/cable/{platform}/command", "control_fast"};
inline constexpr TopicSpec<EffectorContactPubSubType> kEffectorContact{"hx/scene/{platform}/effector_contact", "control_fast"};
inline constexpr TopicSpec<CableSimTruthPubSubType> kCableSimTruth{"hx/cable/{platform}/sim_truth", "control_fast"};
// The world's movable objects (hx_world, docs/scene.md "Movable objects").
// Every step on control_fast, as every 1 kHz loop topic (best effort: a
// late sample is not worth waiting for); every 10 ms latched, for late
// joiners and a restarted hx_world (docs/scene.md, "Movable objects").
inline constexpr TopicSpec<WorldObjectsPubSubType> kWorldObjects{"hx/world/objects", "control_fast"};
inline constexpr TopicSpec<WorldObjectsPubSubType> kWorldLastState{"hx/world/last_state", "latched"};
inline constexpr TopicSpec<ObjectWrenchPubSubType> kObjectWrench{"hx/cable/{platform}/object_wrench", "control_fast"};
// The lab's static frame tree (docs/frames.md), from hx_frames.
inline constexpr TopicSpec<FrameTransformsPubSubType> kFramesStatic{"hx/frames/static", "latched"};
// The live view (hx_view, docs/live_view.md): Foxglove's own schemas.
inline constexpr TopicSpec<foxglove::SceneUpdatePubSubType> kViewScene{"hx/view/scene", "latched"};
inline constexpr TopicSpec<foxglove::SceneUpdatePubSubType> kViewLive{"hx/view/live", "control_slow"};
inline constexpr TopicSpec<foxglove::FrameTransformsPubSubType> kViewTransforms{"hx/view/transforms", "control_slow"};
// Every component.
inline constexpr TopicSpec<ComponentStatusPubSubType> kStatus{"hx/diagnostics/status", "diagnostics"};
// hx replay's controls and position (a control stamped before a replay
// started is ignored by it: the profile is transient local).
inline constexpr TopicSpec<ReplayControlPubSubType> kReplayControl{"hx/replay/control", "diagnostics"};
inline constexpr TopicSpec<ReplayStatePubSubType> kReplayState{"hx/replay/state", "diagnostics"};
}  // namespace topics

}  // namespace hx
