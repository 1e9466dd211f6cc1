#include "hx/recorder/mcap_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "mcap_codec.h"

namespace hx::recorder {

using namespace detail;  // NOLINT(google-build-using-namespace): internal helpers, .cc only

// ---- sinks -------------------------------------------------------------------------
FileSink::FileSink(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    throw std::runtime_error("cannot open '" + path + "' for writing: " + std::strerror(errno));
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
}

FileSink::~FileSink() {
  if (file_) std::fclose(file_);
}

void FileSink::write(const std::uint8_t* data, std::size_t size) {
  if (!file_) throw std::runtime_error("write to closed file '" + path_ + "'");
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) {
    throw std::runtime_error("write to '" + path_ + "' failed: " + std::strerror(errno));
  }
}

void FileSink::flush() {
  if (file_ && std::fflush(file_) != 0) {
    throw std::runtime_error("flush of '" + path_ + "' failed: " + std::strerror(errno));
  }
}

void FileSink::close() {
  if (!file_) return;
  std::FILE* file = file_;
  file_ = nullptr;
  if (std::fclose(file) != 0) {
    throw std::runtime_error("close of '" + path_ + "' failed: " + std::strerror(errno));
  }
}

void MemorySink::write(const std::uint8_t* data, std::size_t size) {
  bytes_.insert(bytes_.end(), data, data + size);
}

// ---- writer ------------------------------------------------------------------------
struct McapWriter::Compressor : ChunkCompressor {
  using ChunkCompressor::ChunkCompressor;
};

struct McapWriter::ChunkIndexEntry {
  std::uint64_t message_start_time_ns;
  std::uint64_t message_end_time_ns;
  std::uint64_t chunk_start_offset;
  std::uint64_t chunk_length;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
  std::uint64_t message_index_length;
  std::uint64_t compressed_size;
  std::uint64_t uncompressed_size;
};

McapWriter::McapWriter(std::unique_ptr<ByteSink> sink, McapWriterOptions options)
    : sink_(std::move(sink)), options_(std::move(options)) {
  if (!sink_) throw std::invalid_argument("McapWriter: null sink");
  if (options_.chunk_size_bytes == 0) {
    throw std::invalid_argument("McapWriter: chunk_size_bytes must be > 0");
  }
  compressor_ = std::make_unique<Compressor>(options_.compression, options_.compression_level);
  chunk_records_.reserve(options_.chunk_size_bytes + 64 * 1024);
  channel_message_counts_.push_back(0);  // channel id 0 is never assigned
  chunk_message_index_.emplace_back();
  data_crc_state_ = kCrcInit;

  record_.assign(kMagic, kMagic + sizeof(kMagic));
  const std::size_t length_at = beginRecord(record_, kOpHeader);
  putString(record_, options_.profile);
  putString(record_, options_.library);
  endRecord(record_, length_at);
  writeToSink(record_);
}

std::unique_ptr<McapWriter> McapWriter::openFile(const std::string& path,
                                                 McapWriterOptions options) {
  return std::make_unique<McapWriter>(std::make_unique<FileSink>(path), std::move(options));
}

McapWriter::~McapWriter() {
  if (closed_) return;
  try {
    close();
  } catch (...) {
    // A destructor must not throw; call close() to see the error.
  }
}

void McapWriter::writeToSink(const std::uint8_t* data, std::size_t size) {
  sink_->write(data, size);
  position_ += size;
  statistics_.bytes_written += size;
  if (options_.compute_crcs) {
    if (in_data_section_) data_crc_state_ = crc32Update(data_crc_state_, data, size);
    if (in_summary_) summary_crc_state_ = crc32Update(summary_crc_state_, data, size);
  }
}

namespace {
void encodeSchema(std::vector<std::uint8_t>& out, const Schema& schema) {
  const std::size_t length_at = beginRecord(out, kOpSchema);
  putU16(out, schema.id);
  putString(out, schema.name);
  putString(out, schema.encoding);
  putU32(out, static_cast<std::uint32_t>(schema.data.size()));
  out.insert(out.end(), schema.data.begin(), schema.data.end());
  endRecord(out, length_at);
}

void encodeChannel(std::vector<std::uint8_t>& out, const Channel& channel) {
  const std::size_t length_at = beginRecord(out, kOpChannel);
  putU16(out, channel.id);
  putU16(out, channel.schema_id);
  putString(out, channel.topic);
  putString(out, channel.message_encoding);
  putStringMap(out, channel.metadata);
  endRecord(out, length_at);
}
}  // namespace

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    const std::vector<std::uint8_t>& data) {
  if (closed_) throw std::logic_error("McapWriter::addSchema after close()");
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("McapWriter: more than 65535 schemas");
  }
  if (data.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("McapWriter: schema '" + name + "' larger than 4 GiB");
  }
  Schema schema{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  record_.clear();
  encodeSchema(record_, schema);
  writeToSink(record_);
  schemas_.push_back(std::move(schema));
  return schemas_.back().id;
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    const std::string& text) {
  return addSchema(name, encoding, std::vector<std::uint8_t>(text.begin(), text.end()));
}

std::uint16_t McapWriter::addChannel(const std::string& topic,
                                     const std::string& message_encoding,
                                     std::uint16_t schema_id, const KeyValueMap& metadata) {
  if (closed_) throw std::logic_error("McapWriter::addChannel after close()");
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument("McapWriter::addChannel('" + topic + "'): unknown schema id " +
                                std::to_string(schema_id));
  }
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("McapWriter: more than 65535 channels");
  }
  Channel channel{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic,
                  message_encoding, metadata};
  record_.clear();
  encodeChannel(record_, channel);
  writeToSink(record_);
  channels_.push_back(std::move(channel));
  channel_message_counts_.push_back(0);
  chunk_message_index_.emplace_back();
  return channels_.back().id;
}

void McapWriter::writeMessage(std::uint16_t channel_id, std::uint32_t sequence,
                              std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                              const std::uint8_t* data, std::size_t size) {
  if (closed_) throw std::logic_error("McapWriter::writeMessage after close()");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument("McapWriter::writeMessage: unknown channel id " +
                                std::to_string(channel_id));
  }
  constexpr std::size_t kFieldsBytes = 2 + 4 + 8 + 8;
  const std::size_t offset = chunk_records_.size();
  chunk_records_.resize(offset + kRecordPrefixBytes + kFieldsBytes + size);
  std::uint8_t* out = chunk_records_.data() + offset;
  out[0] = kOpMessage;
  storeU64(out + 1, kFieldsBytes + size);
  out[9] = static_cast<std::uint8_t>(channel_id);
  out[10] = static_cast<std::uint8_t>(channel_id >> 8);
  storeU32(out + 11, sequence);
  storeU64(out + 15, log_time_ns);
  storeU64(out + 23, publish_time_ns);
  if (size > 0) std::memcpy(out + 31, data, size);

  std::vector<std::uint64_t>& index = chunk_message_index_[channel_id];
  if (index.empty()) chunk_channels_.push_back(channel_id);
  index.push_back(log_time_ns);
  index.push_back(offset);

  if (chunk_message_count_ == 0) {
    chunk_start_time_ns_ = chunk_end_time_ns_ = log_time_ns;
  } else {
    chunk_start_time_ns_ = std::min(chunk_start_time_ns_, log_time_ns);
    chunk_end_time_ns_ = std::max(chunk_end_time_ns_, log_time_ns);
  }
  if (statistics_.message_count == 0) {
    message_start_time_ns_ = message_end_time_ns_ = log_time_ns;
  } else {
    message_start_time_ns_ = std::min(message_start_time_ns_, log_time_ns);
    message_end_time_ns_ = std::max(message_end_time_ns_, log_time_ns);
  }
  ++chunk_message_count_;
  ++channel_message_counts_[channel_id];
  ++statistics_.message_count;
  if (chunk_records_.size() >= options_.chunk_size_bytes) writeChunk();
}

void McapWriter::writeChunk() {
  if (chunk_records_.empty()) return;
  const std::uint32_t crc =
      options_.compute_crcs ? crc32(chunk_records_.data(), chunk_records_.size()) : 0;
  const bool compressed = options_.compression != Compression::kNone;
  if (compressed) compressor_->compress(chunk_records_.data(), chunk_records_.size(), compressed_);
  const std::vector<std::uint8_t>& payload = compressed ? compressed_ : chunk_records_;
  const std::string_view compression = compressionName(options_.compression);

  ChunkIndexEntry entry{};
  entry.message_start_time_ns = chunk_start_time_ns_;
  entry.message_end_time_ns = chunk_end_time_ns_;
  entry.chunk_start_offset = position_;
  entry.compressed_size = payload.size();
  entry.uncompressed_size = chunk_records_.size();

  record_.clear();
  putU8(record_, kOpChunk);
  putU64(record_, 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + payload.size());
  putU64(record_, chunk_start_time_ns_);
  putU64(record_, chunk_end_time_ns_);
  putU64(record_, chunk_records_.size());
  putU32(record_, crc);
  putString(record_, compression);
  putU64(record_, payload.size());
  writeToSink(record_);
  writeToSink(payload);
  entry.chunk_length = position_ - entry.chunk_start_offset;

  // One Message Index record per channel, in channel id order.
  std::sort(chunk_channels_.begin(), chunk_channels_.end());
  const std::uint64_t index_start = position_;
  record_.clear();
  for (const std::uint16_t channel_id : chunk_channels_) {
    std::vector<std::uint64_t>& index = chunk_message_index_[channel_id];
    entry.message_index_offsets.emplace_back(channel_id, index_start + record_.size());
    const std::size_t length_at = beginRecord(record_, kOpMessageIndex);
    putU16(record_, channel_id);
    putU32(record_, static_cast<std::uint32_t>(index.size() * 8));
    for (const std::uint64_t value : index) putU64(record_, value);
    endRecord(record_, length_at);
    index.clear();
  }
  writeToSink(record_);
  entry.message_index_length = position_ - index_start;
  sink_->flush();

  chunk_indexes_.push_back(std::move(entry));
  ++statistics_.chunk_count;
  statistics_.uncompressed_chunk_bytes += chunk_records_.size();
  chunk_records_.clear();
  chunk_channels_.clear();
  chunk_message_count_ = 0;
}

void McapWriter::addMetadata(const std::string& name, const KeyValueMap& metadata) {
  if (closed_) throw std::logic_error("McapWriter::addMetadata after close()");
  writeChunk();
  const std::uint64_t offset = position_;
  record_.clear();
  const std::size_t length_at = beginRecord(record_, kOpMetadata);
  putString(record_, name);
  putStringMap(record_, metadata);
  endRecord(record_, length_at);
  writeToSink(record_);
  metadata_indexes_.push_back({offset, record_.size(), name});
}

void McapWriter::flush() {
  if (closed_) return;
  writeChunk();
  sink_->flush();
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  writeChunk();
  in_data_section_ = false;
  record_.clear();
  const std::size_t length_at = beginRecord(record_, kOpDataEnd);
  putU32(record_, options_.compute_crcs ? crc32Final(data_crc_state_) : 0);
  endRecord(record_, length_at);
  writeToSink(record_);
  writeSummaryAndFooter();
  sink_->close();
}

void McapWriter::writeSummaryAndFooter() {
  const std::uint64_t summary_start = position_;
  summary_crc_state_ = kCrcInit;
  in_summary_ = true;

  struct Group {
    std::uint8_t opcode;
    std::uint64_t start;
    std::uint64_t length;
  };
  std::vector<Group> groups;
  auto writeGroup = [&](std::uint8_t opcode) {
    if (record_.empty()) return;
    groups.push_back({opcode, position_, record_.size()});
    writeToSink(record_);
  };

  record_.clear();
  for (const Schema& schema : schemas_) encodeSchema(record_, schema);
  writeGroup(kOpSchema);

  record_.clear();
  for (const Channel& channel : channels_) encodeChannel(record_, channel);
  writeGroup(kOpChannel);

  record_.clear();
  {
    const std::size_t length_at = beginRecord(record_, kOpStatistics);
    putU64(record_, statistics_.message_count);
    putU16(record_, static_cast<std::uint16_t>(schemas_.size()));
    putU32(record_, static_cast<std::uint32_t>(channels_.size()));
    putU32(record_, 0);  // attachments
    putU32(record_, static_cast<std::uint32_t>(metadata_indexes_.size()));
    putU32(record_, statistics_.chunk_count);
    putU64(record_, message_start_time_ns_);
    putU64(record_, message_end_time_ns_);
    const std::size_t map_at = record_.size();
    putU32(record_, 0);
    for (const Channel& channel : channels_) {
      putU16(record_, channel.id);
      putU64(record_, channel_message_counts_[channel.id]);
    }
    storeU32(record_.data() + map_at, static_cast<std::uint32_t>(record_.size() - map_at - 4));
    endRecord(record_, length_at);
  }
  writeGroup(kOpStatistics);

  record_.clear();
  for (const ChunkIndexEntry& entry : chunk_indexes_) {
    const std::size_t length_at = beginRecord(record_, kOpChunkIndex);
    putU64(record_, entry.message_start_time_ns);
    putU64(record_, entry.message_end_time_ns);
    putU64(record_, entry.chunk_start_offset);
    putU64(record_, entry.chunk_length);
    putU32(record_, static_cast<std::uint32_t>(entry.message_index_offsets.size() * 10));
    for (const auto& [channel_id, offset] : entry.message_index_offsets) {
      putU16(record_, channel_id);
      putU64(record_, offset);
    }
    putU64(record_, entry.message_index_length);
    putString(record_, compressionName(options_.compression));
    putU64(record_, entry.compressed_size);
    putU64(record_, entry.uncompressed_size);
    endRecord(record_, length_at);
  }
  writeGroup(kOpChunkIndex);

  record_.clear();
  for (const MetadataIndexEntry& entry : metadata_indexes_) {
    const std::size_t length_at = beginRecord(record_, kOpMetadataIndex);
    putU64(record_, entry.offset);
    putU64(record_, entry.length);
    putString(record_, entry.name);
    endRecord(record_, length_at);
  }
  writeGroup(kOpMetadataIndex);

  const std::uint64_t summary_offset_start = position_;
  record_.clear();
  for (const Group& group : groups) {
    const std::size_t length_at = beginRecord(record_, kOpSummaryOffset);
    putU8(record_, group.opcode);
    putU64(record_, group.start);
    putU64(record_, group.length);
    endRecord(record_, length_at);
  }
  writeToSink(record_);

  // Footer: the summary CRC covers everything from summary_start up to the CRC field.
  record_.clear();
  putU8(record_, kOpFooter);
  putU64(record_, kFooterContentBytes);
  putU64(record_, summary_start);
  putU64(record_, summary_offset_start);
  writeToSink(record_);
  in_summary_ = false;
  record_.clear();
  putU32(record_, options_.compute_crcs ? crc32Final(summary_crc_state_) : 0);
  record_.insert(record_.end(), kMagic, kMagic + sizeof(kMagic));
  writeToSink(record_);
}

}  // namespace hx::recorder
