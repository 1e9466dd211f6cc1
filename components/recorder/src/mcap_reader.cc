#include "hx/recorder/mcap_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <queue>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "mcap_codec.h"

namespace hx::recorder {

using namespace detail;  // NOLINT(google-build-using-namespace): internal helpers, .cc only

// ---- sources -----------------------------------------------------------------------
FileSource::FileSource(const std::string& path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(fd_, &info) != 0) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error("cannot stat '" + path + "': " + std::strerror(error));
  }
  size_ = static_cast<std::uint64_t>(info.st_size);
}

FileSource::~FileSource() {
  if (fd_ >= 0) ::close(fd_);
}

bool FileSource::read(std::uint64_t offset, std::size_t size, std::uint8_t* out) const {
  if (offset > size_ || size > size_ - offset) return false;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t got = ::pread(fd_, out + done, size - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    done += static_cast<std::size_t>(got);
  }
  return true;
}

bool MemorySource::read(std::uint64_t offset, std::size_t size, std::uint8_t* out) const {
  if (offset > bytes_.size() || size > bytes_.size() - offset) return false;
  if (size > 0) std::memcpy(out, bytes_.data() + offset, size);
  return true;
}

std::string McapDiagnostic::toString() const {
  return std::string(severity == Severity::kError ? "error" : "warning") + " at byte " +
         std::to_string(offset) + ": " + message;
}

// ---- reader internals ----------------------------------------------------------------
namespace {

std::string hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%08X", value);
  return text;
}

/// A unit of message storage: a Chunk record or a Message record outside chunks.
struct Block {
  bool is_chunk = true;
  std::uint64_t offset = 0;  ///< record start (opcode byte)
  std::uint64_t length = 0;  ///< whole record, prefix included
  std::uint64_t start_ns = 0;
  std::uint64_t end_ns = 0;
  std::string compression;
  std::uint64_t message_index_length = 0;  ///< bytes of Message Index records after the chunk
};

struct DecodedMessage {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::size_t data_offset;  ///< into the block's buffer
  std::size_t size;
};

struct ChannelStats {
  std::uint64_t count = 0;
  std::uint64_t first_ns = 0;
  std::uint64_t last_ns = 0;
  void add(std::uint64_t time_ns) {
    if (count == 0) {
      first_ns = last_ns = time_ns;
    } else {
      first_ns = std::min(first_ns, time_ns);
      last_ns = std::max(last_ns, time_ns);
    }
    ++count;
  }
};

/// Everything a scan of the data section finds.
struct ScanResult {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Block> blocks;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_records;  // offset, length
  std::unordered_map<std::uint16_t, ChannelStats> channel_stats;
  std::uint32_t chunk_count = 0;
  bool found_data_end = false;
  std::uint64_t data_end_offset = 0;
  std::uint32_t data_section_crc = 0;
};

bool parseSchema(Cursor& cursor, Schema& schema) {
  schema.id = cursor.u16();
  schema.name = cursor.string();
  schema.encoding = cursor.string();
  schema.data = cursor.bytes32();
  return cursor.ok();
}

bool parseChannel(Cursor& cursor, Channel& channel) {
  channel.id = cursor.u16();
  channel.schema_id = cursor.u16();
  channel.topic = cursor.string();
  channel.message_encoding = cursor.string();
  channel.metadata = cursor.stringMap();
  return cursor.ok();
}

struct ChunkHeader {
  std::uint64_t start_ns = 0;
  std::uint64_t end_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t crc = 0;
  std::string compression;
  const std::uint8_t* records = nullptr;
  std::uint64_t records_size = 0;
};

bool parseChunkHeader(const std::uint8_t* content, std::size_t size, ChunkHeader& chunk) {
  Cursor cursor(content, size);
  chunk.start_ns = cursor.u64();
  chunk.end_ns = cursor.u64();
  chunk.uncompressed_size = cursor.u64();
  chunk.crc = cursor.u32();
  chunk.compression = cursor.string();
  chunk.records_size = cursor.u64();
  chunk.records = cursor.skip(chunk.records_size);
  return cursor.ok();
}

}  // namespace

struct McapReader::Impl {
  std::unique_ptr<ByteSource> source;
  McapReadOptions options;
  std::vector<McapDiagnostic> diagnostics;
  bool has_error = false;
  bool indexed = false;
  std::string profile;
  std::string library;
  std::uint64_t header_end = 0;
  bool header_ok = false;

  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Block> blocks;  // file order
  std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_records;

  // Indexed path.
  bool has_statistics = false;
  std::uint64_t statistics_message_count = 0;
  std::uint32_t statistics_chunk_count = 0;
  std::uint32_t statistics_metadata_count = 0;
  std::uint64_t statistics_start_ns = 0;
  std::uint64_t statistics_end_ns = 0;
  std::unordered_map<std::uint16_t, std::uint64_t> statistics_channel_counts;
  std::uint64_t data_end_offset = 0;

  // Scan path (or computed lazily for indexed files).
  bool stats_ready = false;
  std::unordered_map<std::uint16_t, ChannelStats> channel_stats;
  std::uint32_t scanned_chunk_count = 0;

  void report(McapDiagnostic::Severity severity, std::uint64_t offset, std::string message) {
    if (severity == McapDiagnostic::Severity::kError) has_error = true;
    diagnostics.push_back({severity, offset, std::move(message)});
  }
  void error(std::uint64_t offset, std::string message) {
    report(McapDiagnostic::Severity::kError, offset, std::move(message));
  }
  void warning(std::uint64_t offset, std::string message) {
    report(McapDiagnostic::Severity::kWarning, offset, std::move(message));
  }

  bool readBytes(std::uint64_t offset, std::uint64_t size, std::vector<std::uint8_t>& out) {
    if (size > source->size()) return false;
    out.resize(size);
    return source->read(offset, size, out.data());
  }

  // schemas and channels are sorted by id.
  template <typename Record>
  static const Record* findById(const std::vector<Record>& records, std::uint16_t id) {
    const auto found = std::lower_bound(
        records.begin(), records.end(), id,
        [](const Record& record, std::uint16_t wanted) { return record.id < wanted; });
    return found != records.end() && found->id == id ? &*found : nullptr;
  }
  const Schema* findSchema(std::uint16_t id) const { return findById(schemas, id); }
  const Channel* findChannel(std::uint16_t id) const { return findById(channels, id); }

  void adoptSchemasAndChannels(std::vector<Schema> new_schemas, std::vector<Channel> new_channels) {
    schemas = std::move(new_schemas);
    channels = std::move(new_channels);
    std::sort(schemas.begin(), schemas.end(),
              [](const Schema& a, const Schema& b) { return a.id < b.id; });
    std::sort(channels.begin(), channels.end(),
              [](const Channel& a, const Channel& b) { return a.id < b.id; });
  }

  // Adds to a list unless an identical record with the same id exists; warns on conflicts.
  template <typename Record>
  void addUnique(std::vector<Record>& records, Record record, std::uint64_t offset,
                 const char* kind) {
    for (const Record& existing : records) {
      if (existing.id == record.id) {
        if (!(existing == record)) {
          warning(offset, std::string(kind) + " id " + std::to_string(record.id) +
                              " redefined differently; keeping the first definition");
        }
        return;
      }
    }
    records.push_back(std::move(record));
  }

  void open() {
    const std::uint64_t size = source->size();
    std::uint8_t magic[8];
    if (size < sizeof(magic)) {
      error(0, "file is " + std::to_string(size) + " bytes, shorter than the 8-byte MCAP magic");
      return;
    }
    if (!source->read(0, sizeof(magic), magic) || std::memcmp(magic, kMagic, sizeof(magic)) != 0) {
      error(0, "bad magic: expected 89 4D 43 41 50 30 0D 0A (\"\\x89MCAP0\\r\\n\")");
      return;
    }
    if (size - 8 < kRecordPrefixBytes) {
      error(8, "file ends before the Header record (" + std::to_string(size) + " bytes)");
      return;
    }
    std::uint8_t prefix[kRecordPrefixBytes];
    source->read(8, sizeof(prefix), prefix);
    Cursor prefix_cursor(prefix, sizeof(prefix));
    const std::uint8_t opcode = prefix_cursor.u8();
    const std::uint64_t length = prefix_cursor.u64();
    if (opcode != kOpHeader) {
      error(8, std::string("expected a Header record after the magic, found opcode ") +
                   std::to_string(opcode) + " (" + opcodeName(opcode) + ")");
      return;
    }
    if (length > size - 8 - kRecordPrefixBytes) {
      error(8, "Header record length " + std::to_string(length) + " runs past end of file (" +
                   std::to_string(size) + " bytes)");
      return;
    }
    std::vector<std::uint8_t> content;
    readBytes(8 + kRecordPrefixBytes, length, content);
    Cursor cursor(content.data(), content.size());
    profile = cursor.string();
    library = cursor.string();
    if (!cursor.ok()) {
      error(8, "malformed Header record");
      return;
    }
    header_end = 8 + kRecordPrefixBytes + length;
    header_ok = true;

    if (!options.force_scan && readSummary()) {
      indexed = true;
      return;
    }
    ScanResult scan;
    scanDataSection(scan);
    adoptSchemasAndChannels(std::move(scan.schemas), std::move(scan.channels));
    blocks = std::move(scan.blocks);
    metadata_records = std::move(scan.metadata_records);
    channel_stats = std::move(scan.channel_stats);
    scanned_chunk_count = scan.chunk_count;
    data_end_offset = scan.data_end_offset;
    stats_ready = true;
  }

  /// The Footer and the summary section's bytes (CRC checked); false (after a
  /// warning or error) when there is no usable summary.
  bool readFooterAndSummary(std::uint64_t& summary_start, std::vector<std::uint8_t>& summary) {
    const std::uint64_t size = source->size();
    if (size < header_end + kFooterRecordBytes + 8) {
      warning(size, "file too short for a Footer (not closed?); recovering by scanning records");
      return false;
    }
    std::uint8_t tail[kFooterRecordBytes + 8];
    const std::uint64_t footer_offset = size - sizeof(tail);
    source->read(footer_offset, sizeof(tail), tail);
    if (std::memcmp(tail + kFooterRecordBytes, kMagic, 8) != 0) {
      warning(size - 8,
              "no trailing magic (file not closed or truncated); recovering by scanning records");
      return false;
    }
    Cursor footer(tail, kFooterRecordBytes);
    const std::uint8_t opcode = footer.u8();
    const std::uint64_t length = footer.u64();
    summary_start = footer.u64();
    footer.u64();  // summary_offset_start: the groups are re-derived from the records
    const std::uint32_t summary_crc = footer.u32();
    if (opcode != kOpFooter || length != kFooterContentBytes) {
      error(footer_offset, "expected a Footer record before the trailing magic; scanning records");
      return false;
    }
    if (summary_start == 0) {
      warning(footer_offset, "file has no summary section; scanning records");
      return false;
    }
    if (summary_start < header_end + 13 || summary_start > footer_offset) {
      error(footer_offset, "Footer summary_start " + std::to_string(summary_start) +
                               " is outside the file; scanning records");
      return false;
    }
    readBytes(summary_start, footer_offset - summary_start, summary);
    if (summary_crc != 0 && options.validate_crcs) {
      std::uint32_t crc = crc32Update(kCrcInit, summary.data(), summary.size());
      crc = crc32Final(crc32Update(crc, tail, 1 + 8 + 8 + 8));
      if (crc != summary_crc) {
        error(footer_offset, "summary CRC mismatch: computed " + hex(crc) + ", Footer says " +
                                 hex(summary_crc) + "; scanning records");
        return false;
      }
    }
    return true;
  }

  /// A Statistics record's counts; false when malformed.
  bool parseStatistics(Cursor& fields) {
    statistics_message_count = fields.u64();
    fields.u16();  // schema_count
    fields.u32();  // channel_count
    fields.u32();  // attachment_count
    statistics_metadata_count = fields.u32();
    statistics_chunk_count = fields.u32();
    statistics_start_ns = fields.u64();
    statistics_end_ns = fields.u64();
    const std::uint32_t map_length = fields.u32();
    const std::uint8_t* map = fields.skip(map_length);
    if (!fields.ok()) return false;
    Cursor entries(map, map_length);
    while (entries.ok() && entries.remaining() > 0) {
      const std::uint16_t channel_id = entries.u16();
      const std::uint64_t count = entries.u64();
      if (entries.ok()) statistics_channel_counts[channel_id] = count;
    }
    return entries.ok();
  }

  /// Fast path. Returns false (after a warning or error) if the summary is unusable.
  bool readSummary() {
    std::uint64_t summary_start = 0;
    std::vector<std::uint8_t> summary;
    if (!readFooterAndSummary(summary_start, summary)) return false;
    std::vector<Schema> new_schemas;
    std::vector<Channel> new_channels;
    std::vector<Block> new_blocks;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> new_metadata;
    std::size_t position = 0;
    while (position < summary.size()) {
      const std::uint64_t record_offset = summary_start + position;
      Cursor cursor(summary.data() + position, summary.size() - position);
      const std::uint8_t record_opcode = cursor.u8();
      const std::uint64_t record_length = cursor.u64();
      const std::uint8_t* content = cursor.skip(record_length);
      if (!content) {
        error(record_offset, "summary record runs past the Footer; scanning records");
        return false;
      }
      Cursor fields(content, record_length);
      bool parsed = true;
      switch (record_opcode) {
        case kOpSchema: {
          Schema schema;
          parsed = parseSchema(fields, schema);
          if (parsed && schema.id != 0) {
            addUnique(new_schemas, std::move(schema), record_offset, "Schema");
          }
          break;
        }
        case kOpChannel: {
          Channel channel;
          parsed = parseChannel(fields, channel);
          if (parsed) addUnique(new_channels, std::move(channel), record_offset, "Channel");
          break;
        }
        case kOpChunkIndex: {
          Block block;
          block.start_ns = fields.u64();
          block.end_ns = fields.u64();
          block.offset = fields.u64();
          block.length = fields.u64();
          fields.skip(fields.u32());  // message_index_offsets: the index region is read whole
          block.message_index_length = fields.u64();
          block.compression = fields.string();
          fields.u64();  // compressed_size
          fields.u64();  // uncompressed_size
          parsed = fields.ok();
          if (parsed && (block.offset < header_end || block.offset > summary_start ||
                         block.length > summary_start - block.offset ||
                         block.message_index_length >
                             summary_start - block.offset - block.length)) {
            error(record_offset, "ChunkIndex points outside the data section (chunk at " +
                                     std::to_string(block.offset) + ", " +
                                     std::to_string(block.length) + " bytes); scanning records");
            return false;
          }
          new_blocks.push_back(std::move(block));
          break;
        }
        case kOpStatistics: {
          parsed = parseStatistics(fields);
          has_statistics = parsed;
          break;
        }
        case kOpMetadataIndex: {
          const std::uint64_t offset = fields.u64();
          const std::uint64_t record_bytes = fields.u64();
          parsed = fields.ok();
          if (parsed) new_metadata.emplace_back(offset, record_bytes);
          break;
        }
        case kOpSummaryOffset:
        case kOpAttachmentIndex:
          break;
        default:
          if (record_opcode < 0x80 && record_opcode >= kOpHeader && record_opcode <= kOpDataEnd) {
            warning(record_offset, std::string(opcodeName(record_opcode)) +
                                       " record is not allowed in the summary section; skipped");
          } else if (record_opcode < 0x80) {
            warning(record_offset, "unknown opcode " + std::to_string(record_opcode) + " skipped");
          }
          break;
      }
      if (!parsed) {
        error(record_offset, std::string("malformed ") + opcodeName(record_opcode) +
                                 " record in the summary; scanning records");
        return false;
      }
      position += kRecordPrefixBytes + record_length;
    }
    if (new_blocks.empty() && has_statistics && statistics_message_count > 0) {
      warning(summary_start, "summary indexes no chunks but Statistics counts " +
                                 std::to_string(statistics_message_count) +
                                 " messages; scanning records");
      return false;
    }
    std::sort(new_blocks.begin(), new_blocks.end(),
              [](const Block& a, const Block& b) { return a.offset < b.offset; });
    adoptSchemasAndChannels(std::move(new_schemas), std::move(new_channels));
    blocks = std::move(new_blocks);
    metadata_records = std::move(new_metadata);
    data_end_offset = summary_start - 13;
    return true;
  }

  /// Decodes a chunk's records (decompress, CRC, inner records). Schemas and channels
  /// go to `found_schemas`/`found_channels` when non-null. False (after an error) if
  /// the chunk is unusable; then no message of it is used.
  bool decodeChunk(std::uint64_t offset, const std::uint8_t* content, std::size_t size,
                   std::vector<std::uint8_t>& records, std::vector<DecodedMessage>& messages,
                   std::vector<Schema>* found_schemas, std::vector<Channel>* found_channels) {
    messages.clear();
    ChunkHeader chunk;
    if (!parseChunkHeader(content, size, chunk)) {
      error(offset, "malformed Chunk record (fields run past its length " + std::to_string(size) +
                        ")");
      return false;
    }
    const std::string problem = decompressChunk(chunk.compression, chunk.records,
                                                chunk.records_size, chunk.uncompressed_size,
                                                records);
    if (!problem.empty()) {
      error(offset, "Chunk: " + problem);
      return false;
    }
    if (chunk.crc != 0 && options.validate_crcs) {
      const std::uint32_t crc = crc32(records.data(), records.size());
      if (crc != chunk.crc) {
        error(offset, "Chunk CRC mismatch: records CRC32 is " + hex(crc) + ", chunk says " +
                          hex(chunk.crc));
        return false;
      }
    }
    std::size_t position = 0;
    while (position < records.size()) {
      Cursor cursor(records.data() + position, records.size() - position);
      const std::uint8_t opcode = cursor.u8();
      const std::uint64_t length = cursor.u64();
      const std::uint8_t* inner = cursor.skip(length);
      if (!inner) {
        error(offset, "Chunk: record at uncompressed offset " + std::to_string(position) +
                          " runs past the end of the chunk's records");
        return false;
      }
      Cursor fields(inner, length);
      bool parsed = true;
      if (opcode == kOpMessage) {
        DecodedMessage message{};
        message.channel_id = fields.u16();
        message.sequence = fields.u32();
        message.log_time_ns = fields.u64();
        message.publish_time_ns = fields.u64();
        parsed = fields.ok();
        message.data_offset = position + kRecordPrefixBytes + 22;
        message.size = length >= 22 ? length - 22 : 0;
        if (parsed) messages.push_back(message);
      } else if (opcode == kOpSchema) {
        Schema schema;
        parsed = parseSchema(fields, schema);
        if (parsed && found_schemas && schema.id != 0) {
          addUnique(*found_schemas, std::move(schema), offset, "Schema");
        }
      } else if (opcode == kOpChannel) {
        Channel channel;
        parsed = parseChannel(fields, channel);
        if (parsed && found_channels) {
          addUnique(*found_channels, std::move(channel), offset, "Channel");
        }
      } else if (opcode < 0x80) {
        warning(offset, std::string("Chunk: ") + opcodeName(opcode) + " record (opcode " +
                            std::to_string(opcode) + ") at uncompressed offset " +
                            std::to_string(position) + " is not allowed in a chunk; skipped");
      }
      if (!parsed) {
        error(offset, std::string("Chunk: malformed ") + opcodeName(opcode) +
                          " record at uncompressed offset " + std::to_string(position));
        return false;
      }
      position += kRecordPrefixBytes + length;
    }
    return true;
  }

  void scanDataSection(ScanResult& scan) {
    const std::uint64_t size = source->size();
    std::uint64_t offset = header_end;
    std::vector<std::uint8_t> content;
    std::vector<std::uint8_t> records;
    std::vector<DecodedMessage> messages;
    bool stopped_by_error = false;
    while (offset < size) {
      if (size - offset < kRecordPrefixBytes) {
        error(offset, "truncated record: " + std::to_string(size - offset) +
                          " bytes left, a record prefix needs 9");
        stopped_by_error = true;
        break;
      }
      std::uint8_t prefix[kRecordPrefixBytes];
      source->read(offset, sizeof(prefix), prefix);
      Cursor prefix_cursor(prefix, sizeof(prefix));
      const std::uint8_t opcode = prefix_cursor.u8();
      const std::uint64_t length = prefix_cursor.u64();
      if (length > size - offset - kRecordPrefixBytes) {
        error(offset, std::string(opcodeName(opcode)) + " record (opcode " +
                          std::to_string(opcode) + ") length " + std::to_string(length) +
                          " runs past end of file (" + std::to_string(size) + " bytes)");
        stopped_by_error = true;
        break;
      }
      const std::uint64_t next = offset + kRecordPrefixBytes + length;
      const bool needs_content = opcode == kOpSchema || opcode == kOpChannel ||
                                 opcode == kOpMessage || opcode == kOpChunk ||
                                 opcode == kOpDataEnd;
      if (needs_content && !readBytes(offset + kRecordPrefixBytes, length, content)) {
        error(offset, "cannot read " + std::to_string(length) + " bytes");
        stopped_by_error = true;
        break;
      }
      Cursor fields(content.data(), needs_content ? content.size() : 0);
      bool parsed = true;
      bool stop = false;
      switch (opcode) {
        case kOpSchema: {
          Schema schema;
          parsed = parseSchema(fields, schema);
          if (parsed && schema.id != 0) addUnique(scan.schemas, std::move(schema), offset, "Schema");
          break;
        }
        case kOpChannel: {
          Channel channel;
          parsed = parseChannel(fields, channel);
          if (parsed) addUnique(scan.channels, std::move(channel), offset, "Channel");
          break;
        }
        case kOpMessage: {
          const std::uint16_t channel_id = fields.u16();
          fields.u32();
          const std::uint64_t log_time_ns = fields.u64();
          fields.u64();
          parsed = fields.ok();
          if (parsed) {
            Block block;
            block.is_chunk = false;
            block.offset = offset;
            block.length = next - offset;
            block.start_ns = block.end_ns = log_time_ns;
            scan.blocks.push_back(block);
            scan.channel_stats[channel_id].add(log_time_ns);
          }
          break;
        }
        case kOpChunk: {
          std::vector<Schema> chunk_schemas = scan.schemas;
          std::vector<Channel> chunk_channels = scan.channels;
          if (decodeChunk(offset, content.data(), content.size(), records, messages,
                          &chunk_schemas, &chunk_channels)) {
            ChunkHeader chunk;
            parseChunkHeader(content.data(), content.size(), chunk);
            Block block;
            block.offset = offset;
            block.length = next - offset;
            block.start_ns = chunk.start_ns;
            block.end_ns = chunk.end_ns;
            block.compression = chunk.compression;
            scan.blocks.push_back(block);
            scan.schemas = std::move(chunk_schemas);
            scan.channels = std::move(chunk_channels);
            for (const DecodedMessage& message : messages) {
              scan.channel_stats[message.channel_id].add(message.log_time_ns);
            }
            ++scan.chunk_count;
          }
          break;
        }
        case kOpMetadata:
          scan.metadata_records.emplace_back(offset, next - offset);
          break;
        case kOpMessageIndex:
        case kOpAttachment:
          break;
        case kOpDataEnd:
          scan.data_section_crc = fields.u32();
          parsed = fields.ok();
          scan.found_data_end = true;
          scan.data_end_offset = offset;
          stop = true;
          break;
        case kOpFooter:
          stop = true;
          break;
        case kOpHeader:
          warning(offset, "second Header record skipped");
          break;
        case kOpChunkIndex:
        case kOpAttachmentIndex:
        case kOpStatistics:
        case kOpMetadataIndex:
        case kOpSummaryOffset:
          warning(offset, std::string(opcodeName(opcode)) +
                              " record is not allowed in the data section; skipped");
          break;
        default:
          if (opcode < 0x80) {
            warning(offset, "unknown opcode " + std::to_string(opcode) + " skipped (" +
                                std::to_string(length) + " bytes)");
          }
          break;
      }
      if (!parsed) {
        error(offset, std::string("malformed ") + opcodeName(opcode) + " record");
      }
      if (stop) break;
      offset = next;
    }
    if (!scan.found_data_end) {
      scan.data_end_offset = offset;
      if (!stopped_by_error) {
        warning(offset, "no DataEnd record: the file was not closed; recovered data up to here");
      }
    }
    // Messages on channels that were never declared cannot be decoded.
    for (const auto& [channel_id, stats] : scan.channel_stats) {
      bool known = false;
      for (const Channel& channel : scan.channels) known = known || channel.id == channel_id;
      if (!known) {
        warning(header_end, std::to_string(stats.count) + " messages on undeclared channel " +
                                std::to_string(channel_id) + " are skipped");
      }
    }
  }

  /// Reads a block and decodes its messages into `messages` (data in `buffer`).
  bool loadBlock(const Block& block, std::vector<std::uint8_t>& buffer,
                 std::vector<DecodedMessage>& messages) {
    messages.clear();
    std::vector<std::uint8_t> record;
    if (!readBytes(block.offset, block.length, record) || record.size() < kRecordPrefixBytes) {
      error(block.offset, "cannot read the " + std::to_string(block.length) + "-byte record");
      return false;
    }
    Cursor prefix(record.data(), record.size());
    const std::uint8_t opcode = prefix.u8();
    const std::uint64_t length = prefix.u64();
    const std::uint8_t expected = block.is_chunk ? kOpChunk : kOpMessage;
    if (opcode != expected || length != block.length - kRecordPrefixBytes) {
      error(block.offset, std::string("expected a ") + opcodeName(expected) + " record of " +
                              std::to_string(block.length) + " bytes here, found " +
                              opcodeName(opcode) + " with content length " +
                              std::to_string(length));
      return false;
    }
    if (block.is_chunk) {
      return decodeChunk(block.offset, record.data() + kRecordPrefixBytes,
                         record.size() - kRecordPrefixBytes, buffer, messages, nullptr, nullptr);
    }
    buffer = std::move(record);
    Cursor fields(buffer.data() + kRecordPrefixBytes, buffer.size() - kRecordPrefixBytes);
    DecodedMessage message{};
    message.channel_id = fields.u16();
    message.sequence = fields.u32();
    message.log_time_ns = fields.u64();
    message.publish_time_ns = fields.u64();
    if (!fields.ok()) {
      error(block.offset, "malformed Message record");
      return false;
    }
    message.data_offset = kRecordPrefixBytes + 22;
    message.size = buffer.size() - message.data_offset;
    messages.push_back(message);
    return true;
  }

  bool makeView(const Block& block, const std::vector<std::uint8_t>& buffer,
                const DecodedMessage& message, MessageView& view) {
    view.channel = findChannel(message.channel_id);
    if (!view.channel) return false;
    view.schema = view.channel->schema_id == 0 ? nullptr : findSchema(view.channel->schema_id);
    view.sequence = message.sequence;
    view.log_time_ns = message.log_time_ns;
    view.publish_time_ns = message.publish_time_ns;
    view.data = buffer.data() + message.data_offset;
    view.size = message.size;
    view.record_offset = block.offset;
    return true;
  }

  std::uint64_t readInFileOrder(const std::function<bool(const MessageView&)>& visit) {
    std::uint64_t visited = 0;
    std::vector<std::uint8_t> buffer;
    std::vector<DecodedMessage> messages;
    MessageView view;
    for (const Block& block : blocks) {
      if (!loadBlock(block, buffer, messages)) continue;
      for (const DecodedMessage& message : messages) {
        if (!makeView(block, buffer, message, view)) continue;
        ++visited;
        if (!visit(view)) return visited;
      }
    }
    return visited;
  }

  /// k-way merge: a block is loaded once no loaded message is later than its start time.
  std::uint64_t readInLogTimeOrder(const std::function<bool(const MessageView&)>& visit) {
    struct Loaded {
      std::vector<std::uint8_t> buffer;
      std::vector<DecodedMessage> messages;
      std::size_t remaining = 0;
    };
    struct Entry {
      std::uint64_t log_time_ns;
      std::size_t block;    // file-order index: ties keep file order
      std::size_t message;  // index in the block
      bool operator>(const Entry& other) const {
        if (log_time_ns != other.log_time_ns) return log_time_ns > other.log_time_ns;
        if (block != other.block) return block > other.block;
        return message > other.message;
      }
    };
    std::vector<std::size_t> by_start(blocks.size());
    for (std::size_t i = 0; i < by_start.size(); ++i) by_start[i] = i;
    std::stable_sort(by_start.begin(), by_start.end(), [&](std::size_t a, std::size_t b) {
      return blocks[a].start_ns < blocks[b].start_ns;
    });
    std::unordered_map<std::size_t, Loaded> loaded;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
    std::size_t next = 0;
    std::uint64_t visited = 0;
    MessageView view;
    while (true) {
      while (next < by_start.size() &&
             (heap.empty() || blocks[by_start[next]].start_ns <= heap.top().log_time_ns)) {
        const std::size_t index = by_start[next++];
        Loaded block;
        if (!loadBlock(blocks[index], block.buffer, block.messages) || block.messages.empty()) {
          continue;
        }
        block.remaining = block.messages.size();
        for (std::size_t m = 0; m < block.messages.size(); ++m) {
          heap.push({block.messages[m].log_time_ns, index, m});
        }
        loaded.emplace(index, std::move(block));
      }
      if (heap.empty()) break;
      const Entry top = heap.top();
      heap.pop();
      Loaded& block = loaded.at(top.block);
      if (makeView(blocks[top.block], block.buffer, block.messages[top.message], view)) {
        ++visited;
        if (!visit(view)) return visited;
      }
      if (--block.remaining == 0) loaded.erase(top.block);
    }
    return visited;
  }

  /// Per-channel statistics of an indexed file from its Message Index records.
  void computeIndexedStats() {
    std::vector<std::uint8_t> index;
    std::vector<std::uint8_t> buffer;
    std::vector<DecodedMessage> messages;
    for (const Block& block : blocks) {
      const std::uint64_t index_offset = block.offset + block.length;
      if (block.message_index_length == 0 ||
          !readBytes(index_offset, block.message_index_length, index)) {
        if (loadBlock(block, buffer, messages)) {
          for (const DecodedMessage& message : messages) {
            channel_stats[message.channel_id].add(message.log_time_ns);
          }
        }
        continue;
      }
      std::size_t position = 0;
      while (position < index.size()) {
        Cursor cursor(index.data() + position, index.size() - position);
        const std::uint8_t opcode = cursor.u8();
        const std::uint64_t length = cursor.u64();
        const std::uint8_t* content = cursor.skip(length);
        if (!content) {
          error(index_offset + position, "Message Index record runs past the chunk's index region");
          break;
        }
        if (opcode == kOpMessageIndex) {
          Cursor fields(content, length);
          const std::uint16_t channel_id = fields.u16();
          const std::uint32_t array_bytes = fields.u32();
          const std::uint8_t* array = fields.skip(array_bytes);
          if (!fields.ok() || array_bytes % 16 != 0) {
            error(index_offset + position, "malformed Message Index record");
            break;
          }
          Cursor entries(array, array_bytes);
          ChannelStats& stats = channel_stats[channel_id];
          while (entries.remaining() > 0) {
            stats.add(entries.u64());
            entries.u64();
          }
        }
        position += kRecordPrefixBytes + length;
      }
    }
    stats_ready = true;
  }
};

// ---- public API ------------------------------------------------------------------------
McapReader::McapReader(std::unique_ptr<ByteSource> source, McapReadOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->source = std::move(source);
  impl_->options = options;
  if (!impl_->source) {
    impl_->error(0, "no byte source");
    return;
  }
  impl_->open();
}

McapReader McapReader::openFile(const std::string& path, McapReadOptions options) {
  return McapReader(std::make_unique<FileSource>(path), options);
}

McapReader::~McapReader() = default;
McapReader::McapReader(McapReader&&) noexcept = default;
McapReader& McapReader::operator=(McapReader&&) noexcept = default;

const std::vector<McapDiagnostic>& McapReader::diagnostics() const { return impl_->diagnostics; }
bool McapReader::ok() const { return !impl_->has_error; }
bool McapReader::isIndexed() const { return impl_->indexed; }
const std::string& McapReader::profile() const { return impl_->profile; }
const std::string& McapReader::library() const { return impl_->library; }
const std::vector<Schema>& McapReader::schemas() const { return impl_->schemas; }
const std::vector<Channel>& McapReader::channels() const { return impl_->channels; }
const Schema* McapReader::schema(std::uint16_t id) const { return impl_->findSchema(id); }
const Channel* McapReader::channel(std::uint16_t id) const { return impl_->findChannel(id); }

McapSummary McapReader::summary() {
  Impl& impl = *impl_;
  if (!impl.stats_ready && impl.header_ok) impl.computeIndexedStats();
  McapSummary summary;
  summary.profile = impl.profile;
  summary.library = impl.library;
  summary.indexed = impl.indexed;
  std::set<std::string> compressions;
  for (const Block& block : impl.blocks) {
    if (block.is_chunk) compressions.insert(block.compression);
  }
  summary.compressions.assign(compressions.begin(), compressions.end());
  summary.chunk_count = impl.indexed ? static_cast<std::uint32_t>(impl.blocks.size())
                                     : impl.scanned_chunk_count;
  summary.metadata_count = static_cast<std::uint32_t>(impl.metadata_records.size());
  bool any_message = false;
  for (const Channel& channel : impl.channels) {
    ChannelSummary entry;
    entry.channel_id = channel.id;
    entry.topic = channel.topic;
    entry.message_encoding = channel.message_encoding;
    const Schema* schema = impl.findSchema(channel.schema_id);
    if (schema) entry.schema_name = schema->name;
    const auto stats = impl.channel_stats.find(channel.id);
    if (stats != impl.channel_stats.end() && stats->second.count > 0) {
      entry.message_count = stats->second.count;
      entry.first_log_time_ns = stats->second.first_ns;
      entry.last_log_time_ns = stats->second.last_ns;
      summary.message_start_time_ns = any_message
                                          ? std::min(summary.message_start_time_ns,
                                                     entry.first_log_time_ns)
                                          : entry.first_log_time_ns;
      summary.message_end_time_ns =
          any_message ? std::max(summary.message_end_time_ns, entry.last_log_time_ns)
                      : entry.last_log_time_ns;
      any_message = true;
    }
    if (impl.indexed && impl.has_statistics) {
      const auto counted = impl.statistics_channel_counts.find(channel.id);
      if (counted != impl.statistics_channel_counts.end()) entry.message_count = counted->second;
    }
    summary.message_count += entry.message_count;
    summary.channels.push_back(std::move(entry));
  }
  if (impl.indexed && impl.has_statistics) {
    summary.message_count = impl.statistics_message_count;
    summary.message_start_time_ns = impl.statistics_start_ns;
    summary.message_end_time_ns = impl.statistics_end_ns;
  }
  return summary;
}

std::uint64_t McapReader::readMessages(ReadOrder order,
                                       const std::function<bool(const MessageView&)>& visit) {
  if (!impl_->header_ok) return 0;
  return order == ReadOrder::kFile ? impl_->readInFileOrder(visit)
                                   : impl_->readInLogTimeOrder(visit);
}

std::vector<Metadata> McapReader::readMetadata() {
  std::vector<Metadata> result;
  std::vector<std::uint8_t> record;
  for (const auto& [offset, length] : impl_->metadata_records) {
    if (length < kRecordPrefixBytes || !impl_->readBytes(offset, length, record)) {
      impl_->error(offset, "cannot read the " + std::to_string(length) + "-byte Metadata record");
      continue;
    }
    Cursor cursor(record.data(), record.size());
    const std::uint8_t opcode = cursor.u8();
    const std::uint64_t content_length = cursor.u64();
    Metadata metadata;
    metadata.name = cursor.string();
    metadata.metadata = cursor.stringMap();
    if (opcode != kOpMetadata || content_length != length - kRecordPrefixBytes || !cursor.ok()) {
      impl_->error(offset, "expected a Metadata record here");
      continue;
    }
    result.push_back(std::move(metadata));
  }
  return result;
}

bool McapReader::validate() {
  Impl& impl = *impl_;
  if (!impl.header_ok) return false;
  ScanResult scan;
  impl.scanDataSection(scan);

  if (scan.found_data_end && scan.data_section_crc != 0 && impl.options.validate_crcs) {
    std::uint32_t crc = kCrcInit;
    std::vector<std::uint8_t> piece;
    constexpr std::uint64_t kPieceBytes = 1 << 20;
    for (std::uint64_t at = 0; at < scan.data_end_offset; at += kPieceBytes) {
      const std::uint64_t bytes = std::min(kPieceBytes, scan.data_end_offset - at);
      impl.readBytes(at, bytes, piece);
      crc = crc32Update(crc, piece.data(), piece.size());
    }
    crc = crc32Final(crc);
    if (crc != scan.data_section_crc) {
      impl.error(scan.data_end_offset, "data section CRC mismatch: bytes 0.." +
                                           std::to_string(scan.data_end_offset) + " give " +
                                           hex(crc) + ", DataEnd says " +
                                           hex(scan.data_section_crc));
    }
  }

  if (impl.indexed) {
    const std::uint64_t footer_offset = impl.source->size() - kFooterRecordBytes - 8;
    std::vector<std::uint64_t> indexed_chunks;
    std::vector<std::uint64_t> scanned_chunks;
    for (const Block& block : impl.blocks) indexed_chunks.push_back(block.offset);
    for (const Block& block : scan.blocks) {
      if (block.is_chunk) scanned_chunks.push_back(block.offset);
    }
    if (indexed_chunks != scanned_chunks) {
      impl.error(footer_offset, "summary indexes " + std::to_string(indexed_chunks.size()) +
                                    " chunks, the data section holds " +
                                    std::to_string(scanned_chunks.size()) + " valid chunks");
    }
    if (!scan.found_data_end || scan.data_end_offset != impl.data_end_offset) {
      impl.error(impl.data_end_offset, "DataEnd is not right before the summary section");
    }
    if (impl.has_statistics) {
      for (const Channel& channel : impl.channels) {
        const auto counted = impl.statistics_channel_counts.find(channel.id);
        const std::uint64_t expected =
            counted == impl.statistics_channel_counts.end() ? 0 : counted->second;
        const auto found = scan.channel_stats.find(channel.id);
        const std::uint64_t actual = found == scan.channel_stats.end() ? 0 : found->second.count;
        if (expected != actual) {
          impl.error(footer_offset, "Statistics count " + std::to_string(expected) +
                                        " messages on channel " + std::to_string(channel.id) +
                                        " ('" + channel.topic + "'), the data holds " +
                                        std::to_string(actual));
        }
      }
    }
    for (const Channel& channel : scan.channels) {
      const Channel* listed = impl.findChannel(channel.id);
      if (!listed || !(*listed == channel)) {
        impl.error(footer_offset, "summary Channel records differ from channel " +
                                      std::to_string(channel.id) + " in the data section");
      }
    }
    for (const Schema& schema : scan.schemas) {
      const Schema* listed = impl.findSchema(schema.id);
      if (!listed || !(*listed == schema)) {
        impl.error(footer_offset, "summary Schema records differ from schema " +
                                      std::to_string(schema.id) + " in the data section");
      }
    }
  }
  return ok();
}

}  // namespace hx::recorder
