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

}  // namespace

void DiscoveryMonitor::on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  EndpointInfo e;
  e.is_writer = true;
  e.alive = info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
            info.status == rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER;
  e.topic = info.info.topicName().to_string();
  e.type = info.info.typeName().to_string();
  e.guid = guid_to_string(info.info.guid());
  e.participant_guid_prefix = prefix_to_string(info.info.guid().guidPrefix);
  e.reliable = info.info.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = info.info.m_qos.m_durability.kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  e.deadline_ns = duration_ns(info.info.m_qos.m_deadline.period);
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(std::move(e));
}

void DiscoveryMonitor::on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  EndpointInfo e;
  e.is_writer = false;
  e.alive = info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
            info.status == rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER;
  e.topic = info.info.topicName().to_string();
  e.type = info.info.typeName().to_string();
  e.guid = guid_to_string(info.info.guid());
  e.participant_guid_prefix = prefix_to_string(info.info.guid().guidPrefix);
  e.reliable = info.info.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = info.info.m_qos.m_durability.kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  e.deadline_ns = duration_ns(info.info.m_qos.m_deadline.period);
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
                     bool reliable, bool transient_local, Wakeup* wakeup)
    : participant_(participant), topic_(topic), events_(wakeup, nullptr) {
  dds::Topic& t = participant.topic(topic, dds::TypeSupport(new RawPubSubType(type_name)));
  dds::DataReaderQos qos = participant.subscriber().get_default_datareader_qos();
  qos.reliability().kind = reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples = 100000;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = 100000;
  qos.resource_limits().allocated_samples = 64;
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

RawWriter::RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
                     bool reliable, bool transient_local, int history_depth)
    : participant_(participant) {
  dds::Topic& t = participant.topic(topic, dds::TypeSupport(new RawPubSubType(type_name)));
  dds::DataWriterQos qos = participant.publisher().get_default_datawriter_qos();
  qos.reliability().kind = reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = history_depth;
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
