#include "hx/recorder/recording.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>

#include "hx/cdr_decoder.h"
#include "hx/idl_text.h"

namespace hx::recorder {

namespace {

const std::string& required(const KeyValueMap& metadata, const std::string& topic, const char* key) {
  auto it = metadata.find(key);
  if (it == metadata.end())
    throw std::invalid_argument("channel '" + topic + "': metadata key '" + key + "' missing");
  return it->second;
}

int64_t parse_int(const KeyValueMap& metadata, const std::string& topic, const char* key) {
  const std::string& text = required(metadata, topic, key);
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0)
    throw std::invalid_argument("channel '" + topic + "': metadata " + key + " = '" + text +
                                "' is not an integer");
  return value;
}

template <std::size_t N>
std::string parse_choice(const KeyValueMap& metadata, const std::string& topic, const char* key,
                         const char* const (&choices)[N]) {
  const std::string& text = required(metadata, topic, key);
  std::string known;
  for (const char* c : choices) {
    if (text == c) return text;
    known += std::string(known.empty() ? "" : ", ") + c;
  }
  throw std::invalid_argument("channel '" + topic + "': metadata " + key + " = '" + text + "' (expected " +
                              known + ")");
}

}  // namespace

bool WriterDescription::operator==(const WriterDescription& o) const {
  return topic == o.topic && type == o.type && guid == o.guid && reliable == o.reliable &&
         transient_local == o.transient_local && deadline_ns == o.deadline_ns && liveliness == o.liveliness &&
         liveliness_lease_ns == o.liveliness_lease_ns && exclusive_ownership == o.exclusive_ownership &&
         ownership_strength == o.ownership_strength;
}

KeyValueMap channel_metadata(const WriterDescription& w) {
  using namespace metadata_key;
  return {
      {kType, w.type},
      {kWriterGuid, w.guid},
      {kReliability, w.reliable ? "reliable" : "best_effort"},
      {kDurability, w.transient_local ? "transient_local" : "volatile"},
      {kDeadlineNs, std::to_string(w.deadline_ns)},
      {kLiveliness, w.liveliness},
      {kLivelinessLeaseNs, std::to_string(w.liveliness_lease_ns)},
      {kOwnership, w.exclusive_ownership ? "exclusive" : "shared"},
      {kOwnershipStrength, std::to_string(w.ownership_strength)},
  };
}

WriterDescription writer_from_channel(const std::string& topic, const KeyValueMap& m) {
  using namespace metadata_key;
  static const char* const kReliabilities[] = {"reliable", "best_effort"};
  static const char* const kDurabilities[] = {"volatile", "transient_local"};
  static const char* const kLivelinesses[] = {"automatic", "manual_by_participant", "manual_by_topic"};
  static const char* const kOwnerships[] = {"shared", "exclusive"};
  WriterDescription w;
  w.topic = topic;
  w.type = required(m, topic, kType);
  if (w.type.empty()) throw std::invalid_argument("channel '" + topic + "': metadata " + kType + " is empty");
  w.guid = required(m, topic, kWriterGuid);
  w.reliable = parse_choice(m, topic, kReliability, kReliabilities) == "reliable";
  w.transient_local = parse_choice(m, topic, kDurability, kDurabilities) == "transient_local";
  w.deadline_ns = parse_int(m, topic, kDeadlineNs);
  w.liveliness = parse_choice(m, topic, kLiveliness, kLivelinesses);
  w.liveliness_lease_ns = parse_int(m, topic, kLivelinessLeaseNs);
  w.exclusive_ownership = parse_choice(m, topic, kOwnership, kOwnerships) == "exclusive";
  w.ownership_strength = static_cast<int32_t>(parse_int(m, topic, kOwnershipStrength));
  return w;
}

std::string schema_name_of(const std::string& dds_type) {
  return dds_type.rfind("::", 0) == 0 ? dds_type.substr(2) : dds_type;
}

bool read_header_seq(const uint8_t* data, std::size_t size, uint64_t& seq) {
  if (size < 12 || data[0] != 0x00 || data[1] > 0x01) return false;
  const bool little = data[1] == 0x01;
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    const uint64_t byte = data[4 + (little ? i : 7 - i)];
    v |= byte << (8 * i);
  }
  seq = v;
  return true;
}

namespace {

// Where the echo field is in plain CDR (body offsets after the 4-byte
// encapsulation): header.seq 0, header.stamp_ns 8, header.source's length
// 16 and its characters (NUL included) from 20; then the 8-byte fields, the
// first aligned to 8. 0 when the sample is too short or not plain CDR.
std::size_t echo_offset(const uint8_t* data, std::size_t size, std::size_t word_after_header, bool& little) {
  if (size < 24 || data[0] != 0x00 || data[1] > 0x01) return 0;
  little = data[1] == 0x01;
  uint32_t length = 0;
  for (int i = 0; i < 4; ++i) length |= uint32_t{data[4 + 16 + (little ? i : 3 - i)]} << (8 * i);
  const std::size_t first = (std::size_t{20} + length + 7) / 8 * 8;
  const std::size_t offset = 4 + first + 8 * word_after_header;
  return length <= size && offset + 8 <= size ? offset : 0;
}

}  // namespace

bool read_echo_seq(const uint8_t* data, std::size_t size, std::size_t word_after_header, uint64_t& seq) {
  bool little = true;
  const std::size_t offset = echo_offset(data, size, word_after_header, little);
  if (offset == 0) return false;
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t{data[offset + (little ? i : 7 - i)]} << (8 * i);
  seq = v;
  return true;
}

bool write_echo_seq(uint8_t* data, std::size_t size, std::size_t word_after_header, uint64_t seq) {
  bool little = true;
  const std::size_t offset = echo_offset(data, size, word_after_header, little);
  if (offset == 0) return false;
  for (int i = 0; i < 8; ++i) data[offset + (little ? i : 7 - i)] = static_cast<uint8_t>(seq >> (8 * i));
  return true;
}

void SeqStatistics::add(uint64_t seq) {
  if (received++ == 0) {
    first_seq = last_seq = seq;
    return;
  }
  if (seq <= last_seq) {
    ++out_of_order;
    return;
  }
  if (seq != last_seq + 1) {
    ++gaps;
    missing += seq - last_seq - 1;
  }
  last_seq = seq;
}

std::string writer_statistics_text(const std::string& topic, const SeqStatistics& seq, bool has_header_seq,
                                   const SilenceStatistics& silence) {
  std::string text = "topic=" + topic + " received=" + std::to_string(seq.received);
  if (has_header_seq)
    text += " first_seq=" + std::to_string(seq.first_seq) + " last_seq=" + std::to_string(seq.last_seq) +
            " gaps=" + std::to_string(seq.gaps) + " missing=" + std::to_string(seq.missing) +
            " out_of_order=" + std::to_string(seq.out_of_order);
  return text + " silences=" + std::to_string(silence.silences) +
         " longest_silence_ms=" + std::to_string(silence.longest_ns / 1'000'000);
}

void SilenceStatistics::add(int64_t reception_ns) {
  if (last_ns == 0) {
    last_ns = reception_ns;
    return;
  }
  const int64_t interval = reception_ns - last_ns;
  last_ns = reception_ns;
  const double threshold = std::max(static_cast<double>(kMinSilenceNs), 5.0 * mean_interval_ns);
  if (intervals >= 10 && static_cast<double>(interval) > threshold) {
    ++silences;
    longest_ns = std::max(longest_ns, interval);
    return;
  }
  ++intervals;
  mean_interval_ns += (static_cast<double>(interval) - mean_interval_ns) / static_cast<double>(std::min<uint64_t>(intervals, 16));
}

RecordingSession::RecordingSession(std::unique_ptr<McapWriter> writer, RecordingOptions options,
                                   std::shared_ptr<const IdlTypes> idl_types)
    : writer_(std::move(writer)), options_(std::move(options)), idl_types_(std::move(idl_types)) {
  if (!writer_) throw std::invalid_argument("RecordingSession: no MCAP writer");
  if (!idl_types_) idl_types_ = std::make_shared<const IdlTypes>(IdlTypes::parse(all_idl()));
  writers_.reserve(64);
}

RecordingSession::~RecordingSession() = default;

int64_t RecordingSession::find_writer(const std::string& guid, const std::string& topic) const {
  for (std::size_t i = 0; i < writers_.size(); ++i)
    if (writers_[i].description.guid == guid && writers_[i].description.topic == topic) return static_cast<int64_t>(i);
  return -1;
}

RecordingSession::WriterId RecordingSession::add_writer(const WriterDescription& writer) {
  for (std::size_t i = 0; i < writers_.size(); ++i) {
    const WriterDescription& d = writers_[i].description;
    if (d.guid == writer.guid && d.topic == writer.topic && d.type == writer.type) return static_cast<WriterId>(i);
  }
  WriterState state;
  state.description = writer;
  state.channel_id = writer_->addChannel(writer.topic, "cdr", schema_for(writer.type), channel_metadata(writer));
  writers_.push_back(std::move(state));
  bool new_topic = true;
  for (const std::string& t : topics_) new_topic = new_topic && t != writer.topic;
  if (new_topic) topics_.push_back(writer.topic);
  statistics_.channels = static_cast<uint32_t>(writers_.size());
  statistics_.topics = static_cast<uint32_t>(topics_.size());
  return static_cast<WriterId>(writers_.size() - 1);
}

uint16_t RecordingSession::schema_for(const std::string& type) {
  for (const auto& [known, id] : schemas_)
    if (known == type) return id;
  uint16_t schema_id = 0;
  const std::string name = schema_name_of(type);
  const std::string idl = self_contained_idl(name);
  if (!idl.empty()) schema_id = writer_->addSchema(name, "omgidl", idl);
  schemas_.emplace_back(type, schema_id);
  return schema_id;
}

void RecordingSession::rotate(std::unique_ptr<McapWriter> next) {
  if (!next) throw std::invalid_argument("RecordingSession::rotate: no MCAP writer");
  close();
  writer_ = std::move(next);
  schemas_.clear();
  for (WriterState& w : writers_) {
    w.channel_id = writer_->addChannel(w.description.topic, "cdr", schema_for(w.description.type),
                                       channel_metadata(w.description));
    w.mcap_sequence = 0;
    w.seq = SeqStatistics{};
    w.silence = SilenceStatistics{};
  }
  ++files_;
  last_chunk_count_ = 0;
  statistics_.messages_in_file = statistics_.messages;  // close() wrote them all
  statistics_.chunks = 0;
  statistics_.file_bytes = writer_->statistics().bytes_written;
}

bool RecordingSession::type_has_header(const std::string& type, const uint8_t* data, std::size_t size) {
  const std::string name = schema_name_of(type);
  uint64_t raw_seq = 0;
  if (!idl_types_->has(name) || !read_header_seq(data, size, raw_seq)) return false;
  try {
    const Value v = idl_types_->decode(name, data, size);
    if (v.fields.empty() || v.fields.front().first != "header") return false;
    const Value* seq = v.find("header.seq");
    return seq && seq->kind == Value::Kind::kUnsigned && seq->unsigned_integer == raw_seq;
  } catch (const IdlError&) {
    return false;
  }
}

void RecordingSession::record(WriterId id, const uint8_t* data, std::size_t size, int64_t reception_ns,
                              int64_t source_ns) {
  WriterState& w = writers_.at(id);
  if (!w.checked_header) {
    w.has_header_seq = type_has_header(w.description.type, data, size);
    w.checked_header = true;
  }
  uint64_t seq = 0;
  if (w.has_header_seq && read_header_seq(data, size, seq)) w.seq.add(seq);
  else ++w.seq.received;
  w.silence.add(reception_ns);
  writer_->writeMessage(w.channel_id, ++w.mcap_sequence, static_cast<uint64_t>(reception_ns < 0 ? 0 : reception_ns),
                        static_cast<uint64_t>(source_ns < 0 ? 0 : source_ns), data, size);
  ++statistics_.messages;
  statistics_.payload_bytes += size;
  const McapWriterStatistics& s = writer_->statistics();
  if (s.chunk_count != last_chunk_count_) {
    // The chunk that closed holds this message too.
    last_chunk_count_ = s.chunk_count;
    statistics_.messages_in_file = statistics_.messages;
    last_flush_ns_ = reception_ns;
  }
  statistics_.chunks = s.chunk_count;
  statistics_.file_bytes = s.bytes_written;
}

bool RecordingSession::flush_if_due(int64_t now_ns) {
  if (last_flush_ns_ == 0) {
    last_flush_ns_ = now_ns;
    return false;
  }
  if (now_ns - last_flush_ns_ < options_.flush_interval_ns) return false;
  flush(now_ns);
  return true;
}

void RecordingSession::flush(int64_t now_ns) {
  writer_->flush();
  last_flush_ns_ = now_ns;
  const McapWriterStatistics& s = writer_->statistics();
  last_chunk_count_ = s.chunk_count;
  statistics_.messages_in_file = statistics_.messages;
  statistics_.chunks = s.chunk_count;
  statistics_.file_bytes = s.bytes_written;
}

void RecordingSession::close() {
  if (writer_->isClosed()) return;
  KeyValueMap stats;
  for (const WriterState& w : writers_) {
    stats["channel " + std::to_string(w.channel_id)] =
        writer_statistics_text(w.description.topic, w.seq, w.has_header_seq, w.silence);
  }
  writer_->addMetadata(kWriterStatisticsMetadata, stats);
  writer_->close();
  const McapWriterStatistics& s = writer_->statistics();
  statistics_.messages_in_file = statistics_.messages;
  statistics_.chunks = s.chunk_count;
  statistics_.file_bytes = s.bytes_written;
}

}  // namespace hx::recorder
