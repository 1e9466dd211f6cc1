// RecordingSession: samples map to MCAP exactly as recording.h states (schema
// per type, channel per writer with its QoS, payloads byte for byte, log_time =
// reception, publish_time = source), header.seq is read as Fast CDR writes it,
// seq gaps are counted as an independent count says, and chunks are flushed on
// the timer.
#include <gtest/gtest.h>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <map>
#include <random>
#include <set>

#include "hx/cablePubSubTypes.h"
#include "hx/cdr_decoder.h"
#include "hx/core/topic_registry.h"
#include "hx/demoPubSubTypes.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "hx/glovePubSubTypes.h"
#include "hx/lookupPubSubTypes.h"
#include "hx/scenePubSubTypes.h"
#include "hx/worldPubSubTypes.h"
#include "hx/idl_text.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/recording.h"

namespace hx::recorder {
namespace {

template <class PubSubType>
std::vector<uint8_t> serialize(typename PubSubType::type& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

std::vector<uint8_t> signal_bytes(uint64_t seq, double value) {
  hx::Signal s;
  s.header().seq(seq);
  s.header().stamp_ns(static_cast<int64_t>(seq) * 1000);
  s.header().source("probe");
  s.value(value);
  for (int i = 0; i < 8; ++i) s.values()[i] = value * i;
  return serialize<hx::SignalPubSubType>(s);
}

WriterDescription signal_writer(const std::string& guid) {
  WriterDescription w;
  w.topic = "hx/demo/signal";
  w.type = "hx::Signal";
  w.guid = guid;
  w.deadline_ns = 2'000'000;
  w.liveliness_lease_ns = 50'000'000;
  return w;
}

const MemorySink& memory(RecordingSession& session) {
  return dynamic_cast<const MemorySink&>(session.mcap().sink());
}

// A sample of an answering type as Fast DDS writes it, with header.source of
// `source` and every unsigned 8-byte field after the header set: the echo
// field to `echo`, the others to neighbours of it (so a wrong offset reads
// a wrong value).
std::vector<uint8_t> answer_bytes(const std::string& type, const std::string& source, uint64_t echo) {
  auto fill = [&](auto& m) {
    m.header().seq(0x0101010101010101ull);
    m.header().stamp_ns(0x0202020202020202ll);
    m.header().source(source);
  };
  if (type == "hx::CableCommand") {
    hx::CableCommand m;
    fill(m);
    m.cable_state_seq(echo);
    m.cable_state_stamp_ns(static_cast<int64_t>(echo + 1));
    m.wrench_seq(echo + 2);
    return serialize<hx::CableCommandPubSubType>(m);
  }
  if (type == "hx::EffectorState") {
    hx::EffectorState m;
    fill(m);
    m.cable_state_seq(echo);
    return serialize<hx::EffectorStatePubSubType>(m);
  }
  if (type == "hx::WrenchRequest") {
    hx::WrenchRequest m;
    fill(m);
    m.effector_seq(echo);
    return serialize<hx::WrenchRequestPubSubType>(m);
  }
  if (type == "hx::GloveCommand") {
    hx::GloveCommand m;
    fill(m);
    m.frame_seq(echo + 1);
    m.frame_stamp_ns(static_cast<int64_t>(echo + 2));
    m.glove_state_seq(echo);
    return serialize<hx::GloveCommandPubSubType>(m);
  }
  if (type == "hx::CurveFrames") {
    hx::CurveFrames m;
    fill(m);
    m.model_version(echo + 1);
    m.glove_state_seq(echo);
    return serialize<hx::CurveFramesPubSubType>(m);
  }
  if (type == "hx::CurveHits") {
    hx::CurveHits m;
    fill(m);
    m.frame_seq(echo);
    m.frame_stamp_ns(static_cast<int64_t>(echo + 1));
    m.query_ns(static_cast<int64_t>(echo + 2));
    return serialize<hx::CurveHitsPubSubType>(m);
  }
  if (type == "hx::GloveGrasp") {
    hx::GloveGrasp m;
    fill(m);
    m.glove_state_seq(echo);
    m.held_object(-1);
    return serialize<hx::GloveGraspPubSubType>(m);
  }
  if (type == "hx::ObjectWrench") {
    hx::ObjectWrench m;
    fill(m);
    m.effector_seq(echo);
    m.objects_step(echo + 1);
    return serialize<hx::ObjectWrenchPubSubType>(m);
  }
  ADD_FAILURE() << "no sample for " << type << ": add it here";
  return {};
}

TEST(SeqEcho, EveryRegistryEntryNamesAFieldReadAndWrittenInPlaceAsFastDdsLaysItOut) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  std::size_t answering = 0;
  for (const TopicInfo& t : topic_registry()) {
    if (!t.answers.answers_an_input()) continue;
    ++answering;
    const std::string type(t.type_name), field(t.answers.field);
    EXPECT_NE(find_topic(t.answers.input_topic), nullptr) << t.name << " answers a topic outside the registry";
    EXPECT_EQ(find_answering_type("::" + type), &t);
    for (std::size_t length = 0; length <= 12; ++length) {  // every alignment of the fields after the header
      const uint64_t echo = 0x1122334455667700ull + length;
      std::vector<uint8_t> bytes = answer_bytes(type, std::string(length, 's'), echo);
      uint64_t read = 0;
      ASSERT_TRUE(read_echo_seq(bytes.data(), bytes.size(), t.answers.word_after_header, read)) << t.name;
      EXPECT_EQ(read, echo) << t.name << " with a source of " << length;
      ASSERT_TRUE(write_echo_seq(bytes.data(), bytes.size(), t.answers.word_after_header, 77));
      const Value v = types.decode(type, bytes.data(), bytes.size());
      ASSERT_NE(v.find(field), nullptr) << t.name << ": no field " << field;
      EXPECT_EQ(v.find(field)->unsigned_integer, 77u) << t.name;
      EXPECT_EQ(v.find("header.seq")->unsigned_integer, 0x0101010101010101ull);
    }
  }
  EXPECT_EQ(answering, 8u);  // commands, effector, frames, hits, wrench, object wrench, glove grasp
  EXPECT_EQ(find_answering_type("hx::CableState"), nullptr);
}

TEST(SeqEcho, TooShortOrNotPlainCdrIsRefused) {
  std::vector<uint8_t> bytes = answer_bytes("hx::WrenchRequest", "env", 5);
  uint64_t seq = 0;
  EXPECT_FALSE(read_echo_seq(bytes.data(), 30, 0, seq));
  EXPECT_FALSE(read_echo_seq(bytes.data(), bytes.size(), 1000, seq));
  bytes[1] = 0x02;  // not plain CDR
  EXPECT_FALSE(read_echo_seq(bytes.data(), bytes.size(), 0, seq));
  EXPECT_FALSE(write_echo_seq(bytes.data(), bytes.size(), 0, 1));
}


TEST(ChannelMetadata, RoundTripsRandomWriters) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int64_t> ns(-1, 5'000'000'000);
  const char* livelinesses[] = {"automatic", "manual_by_participant", "manual_by_topic"};
  for (int i = 0; i < 200; ++i) {
    WriterDescription w;
    w.topic = "hx/t" + std::to_string(i);
    w.type = "hx::T" + std::to_string(rng() % 7);
    w.guid = std::to_string(rng()) + "|" + std::to_string(rng());
    w.reliable = rng() % 2;
    w.transient_local = rng() % 2;
    w.deadline_ns = ns(rng);
    w.liveliness = livelinesses[rng() % 3];
    w.liveliness_lease_ns = ns(rng);
    w.exclusive_ownership = rng() % 2;
    w.ownership_strength = static_cast<int32_t>(rng() % 1000);
    EXPECT_EQ(writer_from_channel(w.topic, channel_metadata(w)), w) << i;
  }
}

TEST(ChannelMetadata, MalformedValuesNameTheKeyAndValue) {
  KeyValueMap m = channel_metadata(signal_writer("g"));
  m[metadata_key::kReliability] = "sometimes";
  try {
    writer_from_channel("hx/x", m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channel 'hx/x': metadata reliability = 'sometimes'"), std::string::npos)
        << e.what();
  }
  m = channel_metadata(signal_writer("g"));
  m[metadata_key::kDeadlineNs] = "2ms";
  EXPECT_THROW(writer_from_channel("hx/x", m), std::invalid_argument);
  m.erase(metadata_key::kDeadlineNs);
  try {
    writer_from_channel("hx/x", m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'deadline_ns' missing"), std::string::npos) << e.what();
  }
}

TEST(HeaderSeq, ReadsWhatFastCdrWrote) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 100; ++i) {
    const uint64_t seq = rng();
    const auto bytes = signal_bytes(seq, 0.25);
    uint64_t read = 0;
    ASSERT_TRUE(read_header_seq(bytes.data(), bytes.size(), read));
    EXPECT_EQ(read, seq);
  }
  // Big endian (encapsulation 00 00), hand-made.
  const uint8_t be[] = {0, 0, 0, 0, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08};
  uint64_t read = 0;
  ASSERT_TRUE(read_header_seq(be, sizeof(be), read));
  EXPECT_EQ(read, 0x0102030405060708ull);
  EXPECT_FALSE(read_header_seq(be, 11, read));  // short
  const uint8_t xcdr2[] = {0, 0x07, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(read_header_seq(xcdr2, sizeof(xcdr2), read));
}

TEST(SeqStatistics, HandComputedCase) {
  SeqStatistics s;
  for (uint64_t seq : {1, 2, 3, 5, 6, 9, 8, 10}) s.add(seq);
  EXPECT_EQ(s.received, 8u);
  EXPECT_EQ(s.first_seq, 1u);
  EXPECT_EQ(s.last_seq, 10u);
  EXPECT_EQ(s.gaps, 2u);          // 3->5, 6->9
  EXPECT_EQ(s.missing, 3u);       // 4, 7, 8 (8 came late)
  EXPECT_EQ(s.out_of_order, 1u);  // 8 after 9
}

TEST(SeqStatistics, RandomDropsMatchAnIndependentCount) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    SeqStatistics s;
    std::set<uint64_t> kept;
    const uint64_t start = 1 + rng() % 100;
    for (uint64_t seq = start; seq < start + 2000; ++seq)
      if (rng() % 10 != 0 || seq == start) kept.insert(seq);
    for (uint64_t seq : kept) s.add(seq);
    const uint64_t span = *kept.rbegin() - *kept.begin() + 1;
    uint64_t runs = 0;  // maximal runs of missing numbers
    for (auto it = std::next(kept.begin()); it != kept.end(); ++it) runs += (*it != *std::prev(it) + 1);
    EXPECT_EQ(s.missing, span - kept.size());
    EXPECT_EQ(s.gaps, runs);
    EXPECT_EQ(s.received, kept.size());
    EXPECT_EQ(s.out_of_order, 0u);
  }
}

TEST(SilenceStatistics, A5SecondCutIn1kHzAndA1HzWriterIsOneSilenceEach) {
  constexpr int64_t kMs = 1'000'000;
  // 1 kHz with jitter up to 30 ms (this host's stalls are not silences),
  // then a 5 s cut, then 1 kHz again.
  std::mt19937 rng(5);
  SilenceStatistics fast;
  int64_t t = 1000 * kMs;
  for (int i = 0; i < 3000; ++i) fast.add(t += (i % 500 == 0 ? 30 : 1) * kMs + static_cast<int64_t>(rng() % 100'000));
  EXPECT_EQ(fast.silences, 0u);
  fast.add(t += 5000 * kMs);
  for (int i = 0; i < 1000; ++i) fast.add(t += kMs);
  EXPECT_EQ(fast.silences, 1u);
  EXPECT_EQ(fast.longest_ns, 5000 * kMs);
  // 1 Hz: its usual second is no silence; six seconds is.
  SilenceStatistics slow;
  t = 0;
  for (int i = 0; i < 20; ++i) slow.add(t += 1000 * kMs);
  EXPECT_EQ(slow.silences, 0u);
  slow.add(t += 6000 * kMs);
  EXPECT_EQ(slow.silences, 1u);
  EXPECT_EQ(slow.longest_ns, 6000 * kMs);
}

TEST(SchemaName, DropsTheLeadingColons) {
  EXPECT_EQ(schema_name_of("::hx::Signal"), "hx::Signal");
  EXPECT_EQ(schema_name_of("hx::Signal"), "hx::Signal");
}

TEST(RecordingSession, SchemaPerTypeChannelPerWriterPayloadsAndTimesAsGiven) {
  RecordingOptions options;
  options.mcap.chunk_size_bytes = 4096;  // several chunks
  RecordingSession session(std::make_unique<McapWriter>(std::make_unique<MemorySink>(), options.mcap), options);
  const auto a = session.add_writer(signal_writer("aaaa|01"));
  const auto b = session.add_writer(signal_writer("bbbb|02"));
  EXPECT_EQ(session.add_writer(signal_writer("aaaa|01")), a);  // once per writer
  WriterDescription status_writer;
  status_writer.topic = "hx/diagnostics/status";
  status_writer.type = "hx::ComponentStatus";
  status_writer.guid = "cccc|03";
  status_writer.reliable = true;
  status_writer.transient_local = true;
  const auto c = session.add_writer(status_writer);
  WriterDescription foreign;
  foreign.topic = "other/thing";
  foreign.type = "acme::Thing";
  foreign.guid = "dddd|04";
  const auto d = session.add_writer(foreign);
  WriterDescription vector_writer;  // an hx type that does not start with SampleHeader
  vector_writer.topic = "hx/vector";
  vector_writer.type = "hx::Vector3";
  vector_writer.guid = "eeee|05";
  const auto e = session.add_writer(vector_writer);
  EXPECT_EQ(session.find_writer("bbbb|02", "hx/demo/signal"), static_cast<int64_t>(b));
  EXPECT_EQ(session.find_writer("bbbb|02", "hx/other"), -1);

  // Writer a: seq 1..300 without 50..52; writer b: 1000..1099.
  struct Expected {
    std::vector<uint8_t> bytes;
    int64_t reception_ns, source_ns;
  };
  std::map<uint32_t, std::vector<Expected>> expected;
  int64_t t = 1'700'000'000'000'000'000;
  auto put = [&](RecordingSession::WriterId id, std::vector<uint8_t> bytes) {
    t += 1'000'000;
    session.record(id, bytes.data(), bytes.size(), t, t - 12345);
    expected[session.writers()[id].channel_id].push_back({std::move(bytes), t, t - 12345});
  };
  for (uint64_t seq = 1; seq <= 300; ++seq) {
    if (seq <= 100) put(b, signal_bytes(999 + seq, -1.0 * seq));
    if (seq >= 50 && seq <= 52) continue;
    put(a, signal_bytes(seq, seq * 0.001));
  }
  hx::ComponentStatus st;
  st.header().seq(7);
  st.name("recorder");
  st.last_error("none");
  hx::NamedValue nv;
  nv.name("messages");
  nv.value(3.5);
  st.values().push_back(nv);
  put(c, serialize<hx::ComponentStatusPubSubType>(st));
  put(d, {0, 1, 0, 0, 9, 9, 9, 9, 9, 9, 9, 9, 9});
  put(e, {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0, 0});
  session.close();

  const SeqStatistics& sa = session.writers()[a].seq;
  EXPECT_EQ(sa.received, 297u);
  EXPECT_EQ(sa.gaps, 1u);
  EXPECT_EQ(sa.missing, 3u);
  EXPECT_EQ(session.writers()[b].seq.first_seq, 1000u);
  EXPECT_EQ(session.writers()[b].seq.last_seq, 1099u);
  EXPECT_EQ(session.writers()[b].seq.gaps, 0u);
  EXPECT_TRUE(session.writers()[c].has_header_seq);
  EXPECT_FALSE(session.writers()[d].has_header_seq);
  EXPECT_FALSE(session.writers()[e].has_header_seq);
  EXPECT_EQ(session.statistics().topics, 4u);
  EXPECT_EQ(session.statistics().channels, 5u);
  EXPECT_GT(session.statistics().chunks, 3u);

  McapReader reader(std::make_unique<MemorySource>(memory(session).bytes()));
  ASSERT_TRUE(reader.validate()) << (reader.diagnostics().empty() ? "" : reader.diagnostics()[0].toString());
  // Schemas: one per hx type (the foreign type has none).
  std::map<std::string, const Schema*> schemas;
  for (const Schema& s : reader.schemas()) schemas[s.name] = &s;
  ASSERT_EQ(schemas.size(), 3u);
  for (const char* name : {"hx::Signal", "hx::ComponentStatus", "hx::Vector3"}) {
    ASSERT_TRUE(schemas.count(name)) << name;
    EXPECT_EQ(schemas[name]->encoding, "omgidl");
    EXPECT_EQ(std::string(schemas[name]->data.begin(), schemas[name]->data.end()), self_contained_idl(name));
    // The schema text alone defines the type (what Foxglove decodes with).
    EXPECT_TRUE(IdlTypes::parse(self_contained_idl(name)).has(name));
  }
  ASSERT_EQ(reader.channels().size(), 5u);
  for (const Channel& ch : reader.channels()) {
    EXPECT_EQ(ch.message_encoding, "cdr");
    const WriterDescription w = writer_from_channel(ch.topic, ch.metadata);
    const int64_t id = session.find_writer(w.guid, ch.topic);
    ASSERT_GE(id, 0);
    EXPECT_EQ(w, session.writers()[id].description);
    if (w.type == "acme::Thing") EXPECT_EQ(ch.schema_id, 0);
    else EXPECT_EQ(reader.schema(ch.schema_id)->name, w.type);
  }
  std::map<uint16_t, std::size_t> next;
  const uint64_t visited = reader.readMessages(ReadOrder::kFile, [&](const MessageView& m) {
    const auto& list = expected[m.channel->id];
    const std::size_t i = next[m.channel->id]++;
    EXPECT_LT(i, list.size());
    if (i >= list.size()) return false;
    EXPECT_EQ(m.sequence, i + 1);
    EXPECT_EQ(m.log_time_ns, static_cast<uint64_t>(list[i].reception_ns));
    EXPECT_EQ(m.publish_time_ns, static_cast<uint64_t>(list[i].source_ns));
    EXPECT_EQ(std::vector<uint8_t>(m.data, m.data + m.size), list[i].bytes);
    return true;
  });
  EXPECT_EQ(visited, 297u + 100u + 3u);
  const auto metadata = reader.readMetadata();
  bool stats_found = false;
  for (const Metadata& m : metadata) {
    if (m.name != "hx.recorder.writers") continue;
    stats_found = true;
    const std::string text = m.metadata.at("channel " + std::to_string(session.writers()[a].channel_id));
    EXPECT_NE(text.find("gaps=1 missing=3"), std::string::npos) << text;
  }
  EXPECT_TRUE(stats_found);
}

TEST(RecordingSession, FlushesOnTheTimerAndCountsWhatIsInTheFile) {
  RecordingOptions options;
  options.flush_interval_ns = 1'000'000'000;
  RecordingSession session(std::make_unique<McapWriter>(std::make_unique<MemorySink>(), options.mcap), options);
  const auto a = session.add_writer(signal_writer("aaaa|01"));
  const int64_t t0 = 1'000'000'000'000;
  EXPECT_FALSE(session.flush_if_due(t0));  // starts the timer
  for (uint64_t seq = 1; seq <= 10; ++seq) {
    const auto bytes = signal_bytes(seq, 0.5);
    session.record(a, bytes.data(), bytes.size(), t0 + static_cast<int64_t>(seq) * 1'000'000, t0);
  }
  EXPECT_EQ(session.statistics().messages, 10u);
  EXPECT_EQ(session.statistics().messages_in_file, 0u);
  EXPECT_FALSE(session.flush_if_due(t0 + 999'000'000));
  EXPECT_EQ(session.statistics().chunks, 0u);
  EXPECT_TRUE(session.flush_if_due(t0 + 1'000'000'000));
  EXPECT_EQ(session.statistics().chunks, 1u);
  EXPECT_EQ(session.statistics().messages_in_file, 10u);
  const uint64_t bytes_after_flush = session.statistics().file_bytes;
  // The chunk is in the sink: a reader of what was written so far recovers it.
  McapReader partial(std::make_unique<MemorySource>(memory(session).bytes()));
  EXPECT_EQ(partial.readMessages(ReadOrder::kFile, [](const MessageView&) { return true; }), 10u);
  EXPECT_FALSE(session.flush_if_due(t0 + 1'500'000'000));
  EXPECT_EQ(session.statistics().file_bytes, bytes_after_flush);
}

TEST(RecordingSession, ChunksClosedBySizeCountAsInTheFile) {
  RecordingOptions options;
  options.mcap.chunk_size_bytes = 2048;
  options.flush_interval_ns = 3'600'000'000'000;
  RecordingSession session(std::make_unique<McapWriter>(std::make_unique<MemorySink>(), options.mcap), options);
  const auto a = session.add_writer(signal_writer("aaaa|01"));
  uint64_t last_in_file = 0;
  for (uint64_t seq = 1; seq <= 500; ++seq) {
    const auto bytes = signal_bytes(seq, 0.5);
    session.record(a, bytes.data(), bytes.size(), static_cast<int64_t>(seq) * 1000, 0);
    const RecordingStatistics& s = session.statistics();
    EXPECT_GE(s.messages_in_file, last_in_file);
    EXPECT_LE(s.messages_in_file, s.messages);
    last_in_file = s.messages_in_file;
    // The file holds exactly messages_in_file messages.
    if (seq % 97 == 0) {
      McapReader partial(std::make_unique<MemorySource>(memory(session).bytes()));
      EXPECT_EQ(partial.readMessages(ReadOrder::kFile, [](const MessageView&) { return true; }), s.messages_in_file);
    }
  }
  EXPECT_GT(last_in_file, 400u);
}

}  // namespace
}  // namespace hx::recorder
