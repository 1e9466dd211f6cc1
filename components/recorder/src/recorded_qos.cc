// The recorded writer's QoS, both ways: see recorded_qos.h.
#include "hx/recorder/recorded_qos.h"

namespace hx::recorder {

namespace dds = eprosima::fastdds::dds;

const char* liveliness_name(dds::LivelinessQosPolicyKind kind) {
  switch (kind) {
    case dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS: return "manual_by_participant";
    case dds::MANUAL_BY_TOPIC_LIVELINESS_QOS: return "manual_by_topic";
    default: return "automatic";
  }
}

dds::LivelinessQosPolicyKind liveliness_kind(const std::string& name) {
  if (name == "manual_by_participant") return dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
  if (name == "manual_by_topic") return dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  return dds::AUTOMATIC_LIVELINESS_QOS;
}

WriterDescription describe(const EndpointInfo& e) {
  WriterDescription w;
  w.topic = e.topic;
  w.type = e.type;
  w.guid = e.guid;
  w.reliable = e.reliable;
  w.transient_local = e.transient_local;
  w.deadline_ns = e.deadline_ns;
  w.liveliness = liveliness_name(e.liveliness);
  w.liveliness_lease_ns = e.liveliness_lease_ns;
  w.exclusive_ownership = e.exclusive_ownership;
  w.ownership_strength = e.ownership_strength;
  return w;
}

RawWriterQos offered_qos(const WriterDescription& w) {
  RawWriterQos q;
  q.reliable = w.reliable;
  q.transient_local = w.transient_local;
  q.history_depth = !w.reliable ? 1 : (w.transient_local ? 4 : 64);
  q.deadline_ns = w.deadline_ns;
  q.liveliness = liveliness_kind(w.liveliness);
  q.liveliness_lease_ns = w.liveliness_lease_ns;
  q.exclusive_ownership = w.exclusive_ownership;
  q.ownership_strength = w.ownership_strength;
  return q;
}

}  // namespace hx::recorder
