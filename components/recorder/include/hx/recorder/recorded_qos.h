#pragma once
// The recorded writer's QoS, both ways: what discovery announced (hx_recorder
// writes it into the channel metadata, hx/recorder/recording.h) and what
// hx replay offers again from it. The one mapping of the liveliness kind to
// its name and of the recorded QoS to a RawWriter's.
//
//   recorder:  session.add_writer(describe(endpoint));
//   replay:    RawWriter writer(participant, w.topic, w.type, offered_qos(w));
#include "hx/core/raw.h"
#include "hx/recorder/recording.h"

namespace hx::recorder {

/// "automatic", "manual_by_participant", "manual_by_topic" (channel metadata).
const char* liveliness_name(eprosima::fastdds::dds::LivelinessQosPolicyKind kind);
/// The inverse of liveliness_name(); automatic for any other name.
eprosima::fastdds::dds::LivelinessQosPolicyKind liveliness_kind(const std::string& name);

/// A discovered writer as its channel records it.
WriterDescription describe(const EndpointInfo& writer);

/// What a replayed writer offers: the recorded QoS. Discovery does not
/// announce the history depth: keep last 1 for best effort (as the control
/// profiles), 4 for transient local (late joiners get a few, as the
/// diagnostics profile), 64 for reliable volatile, so that a fast replay
/// never overwrites a sample before it is acknowledged.
RawWriterQos offered_qos(const WriterDescription& writer);

}  // namespace hx::recorder
