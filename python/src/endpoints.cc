#include "endpoints.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cstring>
#include <functional>
#include <map>

#include "hx/core/safe_type.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"

namespace hx::python {

namespace dds = eprosima::fastdds::dds;

namespace {

int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) { return int64_t{t.seconds()} * 1'000'000'000 + t.nanosec(); }

class RawSampleReader final : public SampleReader {
 public:
  RawSampleReader(Participant& p, const std::string& topic, const std::string& type, const dds::DataReaderQos& qos,
                  int depth, Wakeup* wakeup)
      : reader_(p, topic, type, qos.reliability().kind == dds::RELIABLE_RELIABILITY_QOS,
                qos.durability().kind != dds::VOLATILE_DURABILITY_QOS, wakeup, depth) {}
  bool take(RawSample& out, int64_t& receive_ns) override {
    if (!reader_.take_next(out, info_)) return false;
    receive_ns = to_ns(info_.reception_timestamp);
    return true;
  }
  uint64_t lost() const override { return reader_.samples_lost(); }

 private:
  RawReader reader_;
  dds::SampleInfo info_;
};

class RawSampleWriter final : public SampleWriter {
 public:
  RawSampleWriter(Participant& p, const std::string& topic, const std::string& type, const dds::DataWriterQos& qos)
      : writer_(p, topic, type, qos) {}
  bool write(const std::vector<uint8_t>& cdr) override {
    sample_.bytes = cdr;
    return writer_.write(sample_);
  }
  int matched() const override { return writer_.matched_readers(); }

 private:
  RawWriter writer_;
  RawSample sample_;
};

template <class PubSubType>
class TypedSampleReader final : public SampleReader {
 public:
  TypedSampleReader(Participant& p, const std::string& topic, dds::DataReaderQos qos, int depth, Wakeup* wakeup)
      : reader_(p, topic, with_depth(qos, depth), wakeup), payload_(type_.m_typeSize) {}
  bool take(RawSample& out, int64_t& receive_ns) override {
    while (reader_.dds().take_next_sample(&data_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      payload_.length = 0;
      payload_.pos = 0;
      if (!type_.serialize(&data_, &payload_)) continue;
      out.bytes.assign(payload_.data, payload_.data + payload_.length);
      receive_ns = to_ns(info_.reception_timestamp);
      return true;
    }
    return false;
  }
  uint64_t lost() const override { return reader_.events().samples_lost.load(); }

 private:
  // The newest `depth` samples kept in this reader until taken. No data
  // sharing on the reader side: with it a reader reads the writer's pool,
  // which the writer reuses after its own history depth, so a script that
  // takes later than that loses samples its queue promised to keep
  // (python_wall_test read no commands after 8 s).
  static dds::DataReaderQos with_depth(dds::DataReaderQos qos, int depth) {
    qos.data_sharing().off();
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = depth;
    qos.resource_limits().max_samples = depth;
    qos.resource_limits().max_samples_per_instance = depth;
    qos.resource_limits().allocated_samples = std::min(depth, 64);
    return qos;
  }
  PubSubType type_;
  Reader<PubSubType> reader_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
  typename PubSubType::type data_;
  dds::SampleInfo info_;
};

template <class PubSubType>
class TypedSampleWriter final : public SampleWriter {
 public:
  TypedSampleWriter(Participant& p, const std::string& topic, const dds::DataWriterQos& qos)
      : participant_(p), payload_(type_.m_typeSize) {
    dds::Topic& t = p.topic(topic, dds::TypeSupport(new SafeType<PubSubType>()));
    writer_ = p.publisher().create_datawriter(&t, qos);
    if (!writer_) throw DdsError("cannot create a writer on '" + topic + "'");
  }
  ~TypedSampleWriter() override { participant_.publisher().delete_datawriter(writer_); }
  bool write(const std::vector<uint8_t>& cdr) override {
    if (cdr.size() > payload_.max_size) return false;
    std::memcpy(payload_.data, cdr.data(), cdr.size());
    payload_.length = static_cast<uint32_t>(cdr.size());
    payload_.pos = 0;
    if (!type_.deserialize(&payload_, &data_)) return false;
    return writer_->write(&data_);
  }
  int matched() const override {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  Participant& participant_;
  PubSubType type_;
  dds::DataWriter* writer_ = nullptr;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
  typename PubSubType::type data_;
};

struct Factories {
  std::function<std::unique_ptr<SampleReader>(Participant&, const std::string&, const dds::DataReaderQos&, int,
                                              Wakeup*)>
      reader;
  std::function<std::unique_ptr<SampleWriter>(Participant&, const std::string&, const dds::DataWriterQos&)> writer;
};

template <class Spec>
void add(std::map<std::string, Factories>& table, const Spec&) {
  using PST = typename Spec::PubSubType;
  table[PST().getName()] = Factories{
      [](Participant& p, const std::string& t, const dds::DataReaderQos& q, int d, Wakeup* w) {
        return std::unique_ptr<SampleReader>(new TypedSampleReader<PST>(p, t, q, d, w));
      },
      [](Participant& p, const std::string& t, const dds::DataWriterQos& q) {
        return std::unique_ptr<SampleWriter>(new TypedSampleWriter<PST>(p, t, q));
      }};
}

// Every type of the registry's typed specs (hx/core/topics.h); test_live
// checks that each registry entry has one.
const std::map<std::string, Factories>& factories() {
  static const std::map<std::string, Factories> table = [] {
    std::map<std::string, Factories> t;
    using namespace topics;
    add(t, kGloveState);
    add(t, kGloveCommand);
    add(t, kLookupTables);
    add(t, kCurveFrames);
    add(t, kCurveHits);
    add(t, kSceneInfo);
    add(t, kCableState);
    add(t, kCableEffector);
    add(t, kWrenchRequest);
    add(t, kCableCommand);
    add(t, kEffectorContact);
    add(t, kCableSimTruth);
    add(t, kFramesStatic);
    add(t, kViewScene);  // kViewLive: the same type
    add(t, kViewTransforms);
    add(t, kStatus);
    add(t, kReplayControl);
    add(t, kReplayState);
    add(t, kWorldObjects);  // kWorldLastState: the same type
    add(t, kObjectWrench);
    add(t, kGloveGrasp);
    return t;
  }();
  return table;
}

}  // namespace

std::unique_ptr<SampleReader> make_reader(Participant& participant, const std::string& topic,
                                          const std::string& type_name, dds::DataReaderQos qos, int depth,
                                          Wakeup* wakeup) {
  const auto it = factories().find(type_name);
  if (it != factories().end()) return it->second.reader(participant, topic, qos, depth, wakeup);
  return std::make_unique<RawSampleReader>(participant, topic, type_name, qos, depth, wakeup);
}

std::unique_ptr<SampleWriter> make_writer(Participant& participant, const std::string& topic,
                                          const std::string& type_name, const dds::DataWriterQos& qos) {
  const auto it = factories().find(type_name);
  if (it != factories().end()) return it->second.writer(participant, topic, qos);
  return std::make_unique<RawSampleWriter>(participant, topic, type_name, qos);
}

std::vector<std::string> typed_type_names() {
  std::vector<std::string> out;
  for (const auto& [name, f] : factories()) out.push_back(name);
  return out;
}

}  // namespace hx::python
