// Tests of hx_mcap: McapWriter and McapReader (format: https://mcap.dev/spec).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/mcap_writer.h"

namespace hx::recorder {
namespace {

struct WrittenMessage {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::vector<std::uint8_t> data;
};

struct SampleFile {
  std::vector<std::uint8_t> bytes;
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<WrittenMessage> messages;  // in write order
  std::vector<Metadata> metadata;
};

// Writes 2 schemas, 3 channels (QoS-like metadata), `count` messages of random size on
// random channels with jittered log times (not monotonic), and 2 metadata records.
SampleFile writeSample(Compression compression, std::size_t chunk_size_bytes, int count,
                       std::uint32_t seed = 7, std::size_t max_size = 300) {
  SampleFile sample;
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = chunk_size_bytes;
  McapWriter writer(std::make_unique<MemorySink>(), options);
  const std::string idl_a = "module hx { struct A { double x; }; };";
  const std::string idl_b = "module hx { struct B { long y; }; };";
  sample.schemas.push_back({writer.addSchema("hx::A", "omgidl", idl_a), "hx::A", "omgidl",
                            std::vector<std::uint8_t>(idl_a.begin(), idl_a.end())});
  sample.schemas.push_back({writer.addSchema("hx::B", "omgidl", idl_b), "hx::B", "omgidl",
                            std::vector<std::uint8_t>(idl_b.begin(), idl_b.end())});
  const KeyValueMap qos = {{"reliability", "best_effort"}, {"durability", "volatile"}};
  const KeyValueMap latched = {{"reliability", "reliable"}, {"durability", "transient_local"}};
  sample.channels.push_back({writer.addChannel("hx/cable/state", "cdr", 1, qos), 1,
                             "hx/cable/state", "cdr", qos});
  sample.channels.push_back({writer.addChannel("hx/lookup/tables", "cdr", 2, latched), 2,
                             "hx/lookup/tables", "cdr", latched});
  sample.channels.push_back({writer.addChannel("hx/raw", "x-raw", 0), 0, "hx/raw", "x-raw", {}});
  sample.metadata.push_back({"deployment", {{"host", "lab-1"}, {"run", "42"}}});
  writer.addMetadata(sample.metadata[0].name, sample.metadata[0].metadata);

  std::mt19937 random(seed);
  std::uniform_int_distribution<int> channel(1, 3);
  std::uniform_int_distribution<std::size_t> size(0, max_size);
  std::uniform_int_distribution<int> jitter(-500, 500);
  std::vector<std::uint32_t> sequence(4, 0);
  for (int i = 0; i < count; ++i) {
    WrittenMessage message;
    message.channel_id = static_cast<std::uint16_t>(channel(random));
    message.sequence = sequence[message.channel_id]++;
    message.log_time_ns = 1'000'000'000ull + 1000ull * i + jitter(random);
    message.publish_time_ns = message.log_time_ns - 10;
    message.data.resize(size(random));
    for (auto& byte : message.data) byte = static_cast<std::uint8_t>(random() % 7);  // compressible
    writer.writeMessage(message.channel_id, message.sequence, message.log_time_ns,
                        message.publish_time_ns, message.data.data(), message.data.size());
    sample.messages.push_back(std::move(message));
  }
  sample.metadata.push_back({"end", {{"reason", "done"}}});
  writer.addMetadata(sample.metadata[1].name, sample.metadata[1].metadata);
  writer.close();
  sample.bytes = static_cast<const MemorySink&>(writer.sink()).bytes();
  return sample;
}

std::vector<WrittenMessage> readAll(McapReader& reader, ReadOrder order) {
  std::vector<WrittenMessage> messages;
  reader.readMessages(order, [&](const MessageView& view) {
    messages.push_back({view.channel->id, view.sequence, view.log_time_ns, view.publish_time_ns,
                        std::vector<std::uint8_t>(view.data, view.data + view.size)});
    return true;
  });
  return messages;
}

void expectSameMessages(const std::vector<WrittenMessage>& actual,
                        const std::vector<WrittenMessage>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(actual[i].channel_id, expected[i].channel_id) << "message " << i;
    EXPECT_EQ(actual[i].sequence, expected[i].sequence) << "message " << i;
    EXPECT_EQ(actual[i].log_time_ns, expected[i].log_time_ns) << "message " << i;
    EXPECT_EQ(actual[i].publish_time_ns, expected[i].publish_time_ns) << "message " << i;
    EXPECT_EQ(actual[i].data, expected[i].data) << "message " << i;
  }
}

std::string describe(const McapReader& reader) {
  std::string text;
  for (const McapDiagnostic& diagnostic : reader.diagnostics()) {
    text += diagnostic.toString() + "\n";
  }
  return text;
}

McapReadOptions scanOptions() {
  McapReadOptions options;
  options.force_scan = true;
  return options;
}

McapReader readBytes(std::vector<std::uint8_t> bytes, McapReadOptions options = {}) {
  return McapReader(std::make_unique<MemorySource>(std::move(bytes)), options);
}

// Independent walk over the top-level records (the test's own reference parser).
struct TopLevelRecord {
  std::uint8_t opcode;
  std::uint64_t offset;
  std::uint64_t end;
};
std::vector<TopLevelRecord> topLevelRecords(const std::vector<std::uint8_t>& bytes) {
  std::vector<TopLevelRecord> records;
  std::uint64_t offset = 8;
  while (offset + 9 <= bytes.size()) {
    std::uint64_t length = 0;
    std::memcpy(&length, bytes.data() + offset + 1, 8);  // little-endian host
    records.push_back({bytes[offset], offset, offset + 9 + length});
    if (bytes[offset] == 0x02) break;
    offset += 9 + length;
  }
  return records;
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

// Schemas, channels (with metadata), messages and metadata come back as written.
TEST_P(McapRoundTrip, WrittenRecordsReadBackIdentically) {
  const SampleFile sample = writeSample(GetParam(), 4096, 600);
  McapReader reader = readBytes(sample.bytes);
  ASSERT_TRUE(reader.ok()) << describe(reader);
  EXPECT_TRUE(reader.diagnostics().empty()) << describe(reader);
  EXPECT_TRUE(reader.isIndexed());
  EXPECT_EQ(reader.profile(), "hx");
  EXPECT_EQ(reader.library(), "hx");
  EXPECT_EQ(reader.schemas(), sample.schemas);
  EXPECT_EQ(reader.channels(), sample.channels);
  ASSERT_NE(reader.channel(2), nullptr);
  EXPECT_EQ(reader.schema(reader.channel(2)->schema_id)->name, "hx::B");
  EXPECT_EQ(reader.schema(0), nullptr);

  expectSameMessages(readAll(reader, ReadOrder::kFile), sample.messages);
  std::vector<WrittenMessage> by_time = sample.messages;
  std::stable_sort(by_time.begin(), by_time.end(), [](const auto& a, const auto& b) {
    return a.log_time_ns < b.log_time_ns;
  });
  expectSameMessages(readAll(reader, ReadOrder::kLogTime), by_time);
  EXPECT_EQ(reader.readMetadata(), sample.metadata);
  EXPECT_TRUE(reader.validate()) << describe(reader);

  const McapSummary summary = reader.summary();
  EXPECT_EQ(summary.message_count, sample.messages.size());
  EXPECT_GT(summary.chunk_count, 5u);
  ASSERT_EQ(summary.compressions.size(), 1u);
  EXPECT_EQ(summary.compressions[0], compressionName(GetParam()));
  EXPECT_EQ(summary.metadata_count, 2u);
}

// The recovery path (no summary) returns the same records as the indexed path.
TEST_P(McapRoundTrip, ScanFindsTheSameRecordsAsTheIndex) {
  const SampleFile sample = writeSample(GetParam(), 2000, 300);
  McapReader reader = readBytes(sample.bytes, scanOptions());
  EXPECT_TRUE(reader.diagnostics().empty()) << describe(reader);
  EXPECT_FALSE(reader.isIndexed());
  EXPECT_EQ(reader.schemas(), sample.schemas);
  EXPECT_EQ(reader.channels(), sample.channels);
  expectSameMessages(readAll(reader, ReadOrder::kFile), sample.messages);
  EXPECT_EQ(reader.readMetadata(), sample.metadata);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd),
                         [](const auto& info) {
                           const std::string_view name = compressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

// CRC32 matches the IEEE check value and a bitwise reference on random data.
TEST(McapCrc, MatchesCheckValueAndBitwiseReference) {
  const std::string check = "123456789";
  auto bitwise = [](const std::vector<std::uint8_t>& data) {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (std::uint8_t byte : data) {
      crc ^= byte;
      for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xFFFFFFFFu;
  };
  EXPECT_EQ(bitwise(std::vector<std::uint8_t>(check.begin(), check.end())), 0xCBF43926u);
  // Chunk CRC field of an uncompressed chunk == bitwise CRC of its records.
  McapWriterOptions options;
  options.compression = Compression::kNone;
  McapWriter writer(std::make_unique<MemorySink>(), options);
  const std::uint16_t channel = writer.addChannel("t", "x", 0);
  std::mt19937 random(3);
  std::vector<std::uint8_t> payload(1237);
  for (auto& byte : payload) byte = static_cast<std::uint8_t>(random());
  writer.writeMessage(channel, 0, 1, 1, payload.data(), payload.size());
  writer.close();
  const auto& bytes = static_cast<const MemorySink&>(writer.sink()).bytes();
  for (const TopLevelRecord& record : topLevelRecords(bytes)) {
    if (record.opcode != 0x06) continue;
    const std::uint8_t* content = bytes.data() + record.offset + 9;
    std::uint64_t uncompressed_size = 0;
    std::uint32_t crc = 0;
    std::memcpy(&uncompressed_size, content + 16, 8);
    std::memcpy(&crc, content + 24, 4);
    // compression "" (4 bytes) + records length (8 bytes)
    const std::uint8_t* records = content + 28 + 4 + 8;
    EXPECT_EQ(crc, bitwise(std::vector<std::uint8_t>(records, records + uncompressed_size)));
  }
}

// Chunks close at chunk_size_bytes, on flush(), and around messages larger than a chunk.
TEST(McapChunks, BoundariesFollowSizeAndFlush) {
  McapWriterOptions options;
  options.chunk_size_bytes = 1;  // every message closes its chunk
  McapWriter writer(std::make_unique<MemorySink>(), options);
  const std::uint16_t channel = writer.addChannel("t", "x", 0);
  const std::vector<std::uint8_t> data(10, 1);
  for (int i = 0; i < 5; ++i) writer.writeMessage(channel, i, i, i, data.data(), data.size());
  EXPECT_EQ(writer.statistics().chunk_count, 5u);
  writer.close();
  McapReader one_each = readBytes(static_cast<const MemorySink&>(writer.sink()).bytes());
  EXPECT_EQ(one_each.summary().chunk_count, 5u);
  EXPECT_EQ(readAll(one_each, ReadOrder::kFile).size(), 5u);

  options.chunk_size_bytes = 1000;
  McapWriter flushed(std::make_unique<MemorySink>(), options);
  const std::uint16_t c = flushed.addChannel("t", "x", 0);
  for (int i = 0; i < 3; ++i) flushed.writeMessage(c, i, i, i, data.data(), data.size());
  EXPECT_EQ(flushed.statistics().chunk_count, 0u);
  flushed.flush();
  EXPECT_EQ(flushed.statistics().chunk_count, 1u);
  EXPECT_EQ(flushed.openChunkBytes(), 0u);
  flushed.flush();  // nothing open: no empty chunk
  EXPECT_EQ(flushed.statistics().chunk_count, 1u);
  const std::vector<std::uint8_t> big(5000, 2);  // larger than a chunk
  flushed.writeMessage(c, 3, 3, 3, big.data(), big.size());
  EXPECT_EQ(flushed.statistics().chunk_count, 2u);
  flushed.writeMessage(c, 4, 4, 4, data.data(), data.size());
  flushed.close();
  EXPECT_EQ(flushed.statistics().chunk_count, 3u);
  McapReader reader = readBytes(static_cast<const MemorySink&>(flushed.sink()).bytes());
  ASSERT_TRUE(reader.validate()) << describe(reader);
  const auto messages = readAll(reader, ReadOrder::kFile);
  ASSERT_EQ(messages.size(), 5u);
  EXPECT_EQ(messages[3].data, big);
}

// A file without messages is valid and reads as empty.
TEST(McapChunks, EmptyFileIsValid) {
  McapWriter writer(std::make_unique<MemorySink>());
  writer.close();
  McapReader reader = readBytes(static_cast<const MemorySink&>(writer.sink()).bytes());
  EXPECT_TRUE(reader.isIndexed());
  EXPECT_TRUE(reader.validate()) << describe(reader);
  EXPECT_EQ(readAll(reader, ReadOrder::kLogTime).size(), 0u);
  EXPECT_EQ(reader.summary().message_count, 0u);
}

// The summary from the index (Statistics + Message Index) equals the full scan's.
TEST(McapSummary, IndexedSummaryMatchesFullScan) {
  const SampleFile sample = writeSample(Compression::kZstd, 3000, 800, 11);
  McapReader indexed = readBytes(sample.bytes);
  McapReader scanned = readBytes(sample.bytes, scanOptions());
  ASSERT_TRUE(indexed.isIndexed());
  ASSERT_FALSE(scanned.isIndexed());
  const McapSummary a = indexed.summary();
  const McapSummary b = scanned.summary();
  EXPECT_EQ(a.message_count, b.message_count);
  EXPECT_EQ(a.message_start_time_ns, b.message_start_time_ns);
  EXPECT_EQ(a.message_end_time_ns, b.message_end_time_ns);
  EXPECT_EQ(a.chunk_count, b.chunk_count);
  EXPECT_EQ(a.metadata_count, b.metadata_count);
  ASSERT_EQ(a.channels.size(), 3u);
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    EXPECT_EQ(a.channels[i].topic, b.channels[i].topic);
    EXPECT_EQ(a.channels[i].schema_name, b.channels[i].schema_name);
    EXPECT_EQ(a.channels[i].message_count, b.channels[i].message_count);
    EXPECT_EQ(a.channels[i].first_log_time_ns, b.channels[i].first_log_time_ns);
    EXPECT_EQ(a.channels[i].last_log_time_ns, b.channels[i].last_log_time_ns);
  }
  // And both equal what was written.
  std::vector<std::uint64_t> counts(4, 0), first(4, UINT64_MAX), last(4, 0);
  for (const WrittenMessage& m : sample.messages) {
    ++counts[m.channel_id];
    first[m.channel_id] = std::min(first[m.channel_id], m.log_time_ns);
    last[m.channel_id] = std::max(last[m.channel_id], m.log_time_ns);
  }
  for (const ChannelSummary& channel : a.channels) {
    EXPECT_EQ(channel.message_count, counts[channel.channel_id]);
    EXPECT_EQ(channel.first_log_time_ns, first[channel.channel_id]);
    EXPECT_EQ(channel.last_log_time_ns, last[channel.channel_id]);
  }
  EXPECT_EQ(a.channels[0].schema_name, "hx::A");
  EXPECT_EQ(a.channels[2].schema_name, "");
}

class McapTruncation : public ::testing::TestWithParam<Compression> {};

// Cut at every byte: no crash, exactly the messages of complete chunks, a diagnostic.
TEST_P(McapTruncation, EveryPrefixRecoversExactlyTheCompleteChunks) {
  const SampleFile sample = writeSample(GetParam(), 400, 60, 5, 60);
  const std::vector<TopLevelRecord> records = topLevelRecords(sample.bytes);
  // Messages in write order are grouped by chunk in write order.
  std::vector<std::uint64_t> chunk_ends;
  for (const TopLevelRecord& record : records) {
    if (record.opcode == 0x06) chunk_ends.push_back(record.end);
  }
  ASSERT_GE(chunk_ends.size(), 5u);
  McapReader full = readBytes(sample.bytes);
  std::vector<std::uint64_t> chunk_of_message;  // chunk offset of each message
  full.readMessages(ReadOrder::kFile, [&](const MessageView& view) {
    chunk_of_message.push_back(view.record_offset);
    return true;
  });
  ASSERT_EQ(chunk_of_message.size(), sample.messages.size());
  std::vector<std::uint64_t> chunk_starts;
  for (const TopLevelRecord& record : records) {
    if (record.opcode == 0x06) chunk_starts.push_back(record.offset);
  }

  for (std::size_t length = 0; length <= sample.bytes.size(); ++length) {
    std::vector<std::uint8_t> prefix(sample.bytes.begin(), sample.bytes.begin() + length);
    McapReader reader = readBytes(prefix);
    std::vector<WrittenMessage> expected;
    for (std::size_t i = 0; i < sample.messages.size(); ++i) {
      const auto chunk = std::find(chunk_starts.begin(), chunk_starts.end(), chunk_of_message[i]);
      const std::uint64_t end = chunk_ends[static_cast<std::size_t>(chunk - chunk_starts.begin())];
      if (end <= length) expected.push_back(sample.messages[i]);
    }
    const std::vector<WrittenMessage> actual = readAll(reader, ReadOrder::kFile);
    ASSERT_EQ(actual.size(), expected.size()) << "truncated at " << length << "\n"
                                              << describe(reader);
    expectSameMessages(actual, expected);
    EXPECT_EQ(readAll(reader, ReadOrder::kLogTime).size(), expected.size());
    EXPECT_EQ(reader.summary().message_count, expected.size()) << "truncated at " << length;
    if (length < sample.bytes.size()) {
      EXPECT_FALSE(reader.isIndexed()) << length;
      EXPECT_FALSE(reader.diagnostics().empty()) << "truncated at " << length;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapTruncation,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd),
                         [](const auto& info) {
                           const std::string_view name = compressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

// Random bit flips (fixed seed): never a crash, always a diagnostic; a flip inside a
// chunk's compressed records is reported at that chunk's offset.
TEST(McapCorruption, BitFlipsAreReportedWithOffset) {
  for (const Compression compression :
       {Compression::kNone, Compression::kLz4, Compression::kZstd}) {
    const SampleFile sample = writeSample(compression, 500, 50, 9, 80);
    const std::vector<TopLevelRecord> records = topLevelRecords(sample.bytes);
    std::mt19937 random(1234);
    std::uniform_int_distribution<std::size_t> position(0, sample.bytes.size() - 1);
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<std::uint8_t> bytes = sample.bytes;
      const std::size_t at = position(random);
      bytes[at] ^= static_cast<std::uint8_t>(1u << (random() % 8));
      McapReader reader = readBytes(bytes);
      readAll(reader, ReadOrder::kFile);
      readAll(reader, ReadOrder::kLogTime);
      reader.summary();
      reader.readMetadata();
      reader.validate();
      ASSERT_FALSE(reader.diagnostics().empty())
          << "flip at byte " << at << " (" << compressionName(compression) << ") not detected";
      // Inside a chunk's records field (after opcode, length and 5 fixed fields)?
      for (const TopLevelRecord& record : records) {
        const std::uint64_t records_start =
            record.offset + 9 + 8 + 8 + 8 + 4 + 4 + compressionName(compression).size() + 8;
        if (record.opcode == 0x06 && at >= records_start && at < record.end) {
          bool at_chunk = false;
          for (const McapDiagnostic& diagnostic : reader.diagnostics()) {
            at_chunk = at_chunk || diagnostic.offset == record.offset;
          }
          EXPECT_TRUE(at_chunk) << "flip at byte " << at << " in chunk at " << record.offset
                                << " (" << compressionName(compression) << "):\n"
                                << describe(reader);
        }
      }
    }
  }
}

// Bad magic, empty and garbage inputs give an error at byte 0 and no messages.
TEST(McapCorruption, BadMagicIsAnErrorAtByteZero) {
  for (const std::string& text : {std::string(), std::string("MCAP"),
                                  std::string("hello, this is not an mcap file at all")}) {
    McapReader reader = readBytes(std::vector<std::uint8_t>(text.begin(), text.end()));
    EXPECT_FALSE(reader.ok());
    ASSERT_EQ(reader.diagnostics().size(), 1u);
    EXPECT_EQ(reader.diagnostics()[0].offset, 0u);
    EXPECT_EQ(readAll(reader, ReadOrder::kFile).size(), 0u);
  }
}

// Unknown opcodes are skipped (spec); reserved ones (< 0x80) are reported as warnings.
TEST(McapCorruption, UnknownOpcodesAreSkipped) {
  const SampleFile sample = writeSample(Compression::kZstd, 1000, 40);
  const std::vector<TopLevelRecord> records = topLevelRecords(sample.bytes);
  const std::uint64_t insert_at = records[0].end;  // after the Header
  std::vector<std::uint8_t> bytes(sample.bytes.begin(), sample.bytes.begin() + insert_at);
  for (const std::uint8_t opcode : {std::uint8_t{0x50}, std::uint8_t{0x90}}) {
    bytes.push_back(opcode);
    const std::uint64_t length = 3;
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<std::uint8_t>(length >> (8 * i)));
    bytes.insert(bytes.end(), {1, 2, 3});
  }
  bytes.insert(bytes.end(), sample.bytes.begin() + insert_at, sample.bytes.end());
  McapReader reader = readBytes(bytes, scanOptions());
  EXPECT_TRUE(reader.ok()) << describe(reader);
  ASSERT_EQ(reader.diagnostics().size(), 1u) << describe(reader);
  EXPECT_EQ(reader.diagnostics()[0].offset, insert_at);
  expectSameMessages(readAll(reader, ReadOrder::kFile), sample.messages);
}

// A writer killed with SIGKILL leaves a file whose flushed chunks are all recovered.
TEST(McapRecovery, WriterKilledMidRecording) {
  const std::string path = ::testing::TempDir() + "/hx_mcap_killed_" +
                           std::to_string(::getpid()) + ".mcap";
  const std::vector<std::uint8_t> data(100, 7);
  const int flushed_messages = 500;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    McapWriterOptions options;
    options.chunk_size_bytes = 16 * 1024;
    auto writer = McapWriter::openFile(path, options);
    const std::uint16_t channel = writer->addChannel("hx/cable/state", "cdr", 0);
    for (int i = 0; i < flushed_messages; ++i) {
      writer->writeMessage(channel, i, 1000 + i, 1000 + i, data.data(), data.size());
    }
    writer->flush();
    for (int i = 0; i < 20; ++i) {  // stays in the open chunk (16 KiB)
      writer->writeMessage(channel, i, 5000 + i, 5000 + i, data.data(), data.size());
    }
    ::raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  McapReader reader = McapReader::openFile(path);
  EXPECT_FALSE(reader.isIndexed());
  EXPECT_TRUE(reader.ok()) << describe(reader);  // warnings only: not closed
  EXPECT_FALSE(reader.diagnostics().empty());
  const auto messages = readAll(reader, ReadOrder::kLogTime);
  ASSERT_EQ(messages.size(), static_cast<std::size_t>(flushed_messages));
  for (int i = 0; i < flushed_messages; ++i) EXPECT_EQ(messages[i].sequence, std::uint32_t(i));
  std::remove(path.c_str());
}

// Bad arguments are rejected at the boundary.
TEST(McapWriterApi, RejectsUnknownIds) {
  McapWriter writer(std::make_unique<MemorySink>());
  EXPECT_THROW(writer.addChannel("t", "cdr", 3), std::invalid_argument);
  EXPECT_THROW(writer.writeMessage(1, 0, 0, 0, nullptr, 0), std::invalid_argument);
  EXPECT_THROW(McapWriter::openFile("/nonexistent-dir/x.mcap"), std::runtime_error);
  EXPECT_THROW(McapReader::openFile("/nonexistent-dir/x.mcap"), std::runtime_error);
}

}  // namespace
}  // namespace hx::recorder
