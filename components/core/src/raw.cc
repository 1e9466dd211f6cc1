#include "hx/core/raw.h"

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <cstring>
#include <iomanip>
#include <sstream>

namespace hx {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

RawPubSubType::RawPubSubType(const std::string& type_name) {
  setName(type_name.c_str());
  m_typeSize = kMaxSampleBytes;
  m_isGetKeyDefined = false;
}

bool RawPubSubType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto* sample = static_cast<RawSample*>(data);
  if (sample->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, sample->bytes.data(), sample->bytes.size());
  payload->length = static_cast<uint32_t>(sample->bytes.size());
  // The encapsulation header's second byte: 0x01 little endian, 0x00 big.
  payload->encapsulation = (sample->bytes.size() > 1 && sample->bytes[1] == 0x00) ? CDR_BE : CDR_LE;
  return true;
}

bool RawPubSubType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<RawSample*>(data);
  sample->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  return [data]() { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawPubSubType::createData() { return new RawSample(); }
void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }
bool RawPubSubType::getKey(void*, rtps::InstanceHandle_t*, bool) { return false; }

std::string guid_to_string(const rtps::GUID_t& guid) {
  std::ostringstream out;
  out << std::hex << std::setfill('0');
  for (auto b : guid.guidPrefix.value) out << std::setw(2) << static_cast<int>(b);
  out << '|';
  for (auto b : guid.entityId.value) out << std::setw(2) << static_cast<int>(b);
  return out.str();
}

namespace {

std::string prefix_to_string(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << std::hex << std::setfill('0');
  for (auto b : prefix.value) out << std::setw(2) << static_cast<int>(b);
  return out.str();
}

int64_t duration_ns(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return -1;
  return int64_t{d.seconds} * 1'000'000'000 + d.nanosec;
}

eprosima::fastrtps::Duration_t to_duration(int64_t ns) {
  if (ns < 0) return eprosima::fastrtps::c_TimeInfinite;
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1'000'000'000),
                                        static_cast<uint32_t>(ns % 1'000'000'000));
}

}  // namespace

namespace {

// WriterDiscoveryInfo and ReaderDiscoveryInfo carry the same fields.
template <class ProxyData>
EndpointInfo endpoint_info(bool is_writer, bool alive, const ProxyData& data) {
  EndpointInfo e;
  e.is_writer = is_writer;
  e.alive = alive;
  e.topic = data.topicName().to_string();
  e.type = data.typeName().to_string();
  e.guid = guid_to_string(data.guid());
  e.participant_guid_prefix = prefix_to_string(data.guid().guidPrefix);
  e.reliable = data.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = data.m_qos.m_durability.kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  e.deadline_ns = duration_ns(data.m_qos.m_deadline.period);
  e.liveliness = data.m_qos.m_liveliness.kind;
  e.liveliness_lease_ns = duration_ns(data.m_qos.m_liveliness.lease_duration);
  e.exclusive_ownership = data.m_qos.m_ownership.kind == eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS;
  return e;
}

}  // namespace

void DiscoveryMonitor::on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  const bool alive = info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
                     info.status == rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER;
  EndpointInfo e = endpoint_info(true, alive, info.info);
  e.ownership_strength = static_cast<int32_t>(info.info.m_qos.m_ownershipStrength.value);
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(std::move(e));
}

void DiscoveryMonitor::on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  const bool alive = info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
                     info.status == rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER;
  EndpointInfo e = endpoint_info(false, alive, info.info);
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(std::move(e));
}

std::vector<EndpointInfo> DiscoveryMonitor::drain() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<EndpointInfo> out;
  out.swap(pending_);
  return out;
}

RawReader::RawReader(Participant& participant, const std::string& topic, const std::string& type_name,
                     bool reliable, bool transient_local, Wakeup* wakeup, int keep_last_depth)
    : participant_(participant), topic_(topic), events_(wakeup, nullptr) {
  dds::Topic& t = participant.topic(topic, dds::TypeSupport(new RawPubSubType(type_name)));
  dds::DataReaderQos qos = participant.subscriber().get_default_datareader_qos();
  qos.reliability().kind = reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  if (keep_last_depth > 0) {
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = keep_last_depth;
    qos.resource_limits().max_samples = keep_last_depth;
    qos.resource_limits().max_samples_per_instance = keep_last_depth;
    qos.resource_limits().allocated_samples = keep_last_depth;
  } else {
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = 100000;
    qos.resource_limits().max_samples_per_instance = 100000;
    qos.resource_limits().allocated_samples = 64;
  }
  qos.resource_limits().max_instances = 1;
  qos.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
  reader_ = participant.subscriber().create_datareader(&t, qos, &events_, dds::StatusMask::all());
  if (!reader_) throw DdsError("cannot create a raw reader on '" + topic + "' (" + type_name + ")");
}

RawReader::~RawReader() {
  if (reader_) {
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
  }
}

bool RawReader::take_next(RawSample& out, dds::SampleInfo& info) {
  while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) return true;
  }
  return false;
}

namespace {
RawWriterQos simple_writer_qos(bool reliable, bool transient_local, int history_depth) {
  RawWriterQos q;
  q.reliable = reliable;
  q.transient_local = transient_local;
  q.history_depth = history_depth;
  return q;
}
}  // namespace

RawWriter::RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
                     bool reliable, bool transient_local, int history_depth)
    : RawWriter(participant, topic, type_name, simple_writer_qos(reliable, transient_local, history_depth)) {}

RawWriter::RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
                     const RawWriterQos& offered)
    : participant_(participant) {
  dds::Topic& t = participant.topic(topic, dds::TypeSupport(new RawPubSubType(type_name)));
  dds::DataWriterQos qos = participant.publisher().get_default_datawriter_qos();
  qos.reliability().kind = offered.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      offered.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = offered.history_depth;
  qos.deadline().period = to_duration(offered.deadline_ns);
  qos.liveliness().kind = offered.liveliness;
  qos.liveliness().lease_duration = to_duration(offered.liveliness_lease_ns);
  // Announce well within the lease (recordings made before issue 24 offer a 50 ms lease; hx announced every 20 ms).
  if (offered.liveliness_lease_ns > 0) qos.liveliness().announcement_period = to_duration(offered.liveliness_lease_ns * 2 / 5);
  qos.ownership().kind = offered.exclusive_ownership ? dds::EXCLUSIVE_OWNERSHIP_QOS : dds::SHARED_OWNERSHIP_QOS;
  qos.ownership_strength().value = static_cast<uint32_t>(offered.ownership_strength);
  qos.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
  writer_ = participant.publisher().create_datawriter(&t, qos);
  if (!writer_) throw DdsError("cannot create a raw writer on '" + topic + "' (" + type_name + ")");
}

RawWriter::RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
                     const dds::DataWriterQos& profile_qos)
    : participant_(participant) {
  dds::Topic& t = participant.topic(topic, dds::TypeSupport(new RawPubSubType(type_name)));
  dds::DataWriterQos qos = profile_qos;
  // Raw payloads have no fixed size: no data sharing, buffers sized per sample.
  qos.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
  writer_ = participant.publisher().create_datawriter(&t, qos);
  if (!writer_) throw DdsError("cannot create a raw writer on '" + topic + "' (" + type_name + ")");
}

RawWriter::~RawWriter() {
  if (writer_) participant_.publisher().delete_datawriter(writer_);
}

bool RawWriter::write(RawSample& sample) { return writer_->write(&sample); }

int RawWriter::matched_readers() const {
  dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace hx
