// Type-agnostic DDS endpoints: the serialized CDR payload as received, under
// any type name, with no compile-time knowledge of the type. Used by the hx
// CLI (topics, echo) and the recorder/replay.
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "hx/core/participant.h"
#include "hx/core/topic_io.h"

namespace hx {

/// One serialized sample, encapsulation header included (as on the wire and
/// as MCAP "cdr" messages hold it).
struct RawSample {
  std::vector<uint8_t> bytes;
};

/// A TopicDataType that copies payload bytes in and out unchanged.
class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = RawSample;
  static constexpr uint32_t kMaxSampleBytes = 4u << 20;

  explicit RawPubSubType(const std::string& type_name);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

/// What a writer or reader announced in discovery.
struct EndpointInfo {
  bool is_writer = true;
  bool alive = true;           // false: the endpoint was removed
  std::string topic;
  std::string type;
  std::string guid;            // "prefix|entity" in hex
  bool reliable = false;
  bool transient_local = false;
  int64_t deadline_ns = -1;    // -1: infinite
  eprosima::fastdds::dds::LivelinessQosPolicyKind liveliness = eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS;
  int64_t liveliness_lease_ns = -1;  // -1: infinite
  bool exclusive_ownership = false;
  int32_t ownership_strength = 0;
  std::string participant_guid_prefix;
};

/// A participant listener that queues discovery events for the owner's
/// thread (the middleware thread only appends to a queue).
class DiscoveryMonitor : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  /// Moves the queued events out.
  std::vector<EndpointInfo> drain();

 private:
  std::mutex mutex_;
  std::vector<EndpointInfo> pending_;
};

/// A reader of raw payloads on any topic/type, with QoS chosen by the caller.
/// keep_last_depth 0 keeps every sample until taken (the recorder); N > 0
/// keeps the newest N, so that a reader that falls behind never holds a
/// reliable writer back (hx bridge).
class RawReader {
 public:
  RawReader(Participant& participant, const std::string& topic, const std::string& type_name,
            bool reliable, bool transient_local, Wakeup* wakeup = nullptr, int keep_last_depth = 0);
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  /// Takes one sample; false when none is available.
  bool take_next(RawSample& out, eprosima::fastdds::dds::SampleInfo& info);
  const std::string& topic() const { return topic_; }
  uint64_t samples_lost() const { return events_.samples_lost.load(); }

 private:
  Participant& participant_;
  std::string topic_;
  ReaderEvents events_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

/// The offered QoS of a RawWriter (replay: what the recorded writer offered).
struct RawWriterQos {
  bool reliable = false;
  bool transient_local = false;
  int history_depth = 1;             // keep last
  int64_t deadline_ns = -1;          // -1: infinite
  eprosima::fastdds::dds::LivelinessQosPolicyKind liveliness = eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS;
  int64_t liveliness_lease_ns = -1;  // -1: infinite
  bool exclusive_ownership = false;
  int32_t ownership_strength = 0;
};

/// A writer of raw payloads under the original type name and QoS.
class RawWriter {
 public:
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name, bool reliable,
            bool transient_local, int history_depth = 1);
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
            const RawWriterQos& qos);
  /// With the QoS of a profile (Participant::writer_qos): what a typed writer of the topic offers.
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
            const eprosima::fastdds::dds::DataWriterQos& qos);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;
  bool write(RawSample& sample);
  int matched_readers() const;
  eprosima::fastdds::dds::DataWriter& dds() { return *writer_; }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// "0102...|000001c1" for a GUID.
std::string guid_to_string(const eprosima::fastrtps::rtps::GUID_t& guid);

}  // namespace hx
