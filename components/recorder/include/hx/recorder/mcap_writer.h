#pragma once
// McapWriter: writes an indexed, chunked MCAP file (https://mcap.dev/spec).
//
// Layout written:
//   Magic Header (Schema | Channel | Metadata | Chunk MessageIndex*)* DataEnd
//   Schema* Channel* Statistics ChunkIndex* MetadataIndex* SummaryOffset* Footer Magic
// Schema and Channel records go to the data section outside chunks as soon as
// they are added, so a file cut short (writer killed) still declares every
// channel whose messages are in a complete chunk. Chunks are written (and the
// sink flushed) when they exceed options.chunk_size_bytes or when flush() is
// called; each chunk is followed by one Message Index record per channel.
// Not thread-safe: one thread owns a writer.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hx/recorder/mcap_format.h"

namespace hx::recorder {

/// Where the bytes go. write() and flush() throw std::runtime_error on I/O failure.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void write(const std::uint8_t* data, std::size_t size) = 0;
  /// Pushes buffered bytes to the operating system (called after each chunk).
  virtual void flush() = 0;
  /// Called once by McapWriter::close() after the last byte.
  virtual void close() { flush(); }
};

/// A file opened for writing (truncated). Throws std::runtime_error naming the path.
class FileSink final : public ByteSink {
 public:
  explicit FileSink(const std::string& path);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  void write(const std::uint8_t* data, std::size_t size) override;
  void flush() override;
  /// Flushes and closes; throws on failure. Called by the destructor (errors ignored there).
  void close() override;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// Keeps the bytes in memory (tests, benchmarks).
class MemorySink final : public ByteSink {
 public:
  void write(const std::uint8_t* data, std::size_t size) override;
  void flush() override {}
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

struct McapWriterOptions {
  std::string profile = "hx";  ///< Header profile ("" or "hx")
  std::string library = "hx";  ///< Header library
  Compression compression = Compression::kZstd;
  int compression_level = 1;                   ///< zstd level / lz4 level (0 = fast default)
  std::size_t chunk_size_bytes = 1024 * 1024;  ///< uncompressed bytes that close a chunk
  bool compute_crcs = true;  ///< chunk, data-section and summary CRC32s
};

/// Counters since open.
struct McapWriterStatistics {
  std::uint64_t message_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t bytes_written = 0;  ///< bytes handed to the sink
  std::uint64_t uncompressed_chunk_bytes = 0;
};

class McapWriter {
 public:
  /// Writes magic and header to `sink`. Throws std::invalid_argument on bad options.
  McapWriter(std::unique_ptr<ByteSink> sink, McapWriterOptions options = {});
  /// Opens `path` (FileSink) and writes magic and header.
  static std::unique_ptr<McapWriter> openFile(const std::string& path,
                                              McapWriterOptions options = {});
  /// Closes the file if close() was not called (errors are swallowed there: call close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Adds a schema and returns its id (1, 2, ...). Written to the data section now.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          const std::vector<std::uint8_t>& data);
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          const std::string& text);
  /// Adds a channel and returns its id (1, 2, ...). schema_id 0 means no schema.
  /// Throws std::invalid_argument for an unknown schema id.
  std::uint16_t addChannel(const std::string& topic, const std::string& message_encoding,
                           std::uint16_t schema_id, const KeyValueMap& metadata = {});
  /// Appends a message to the open chunk; writes the chunk when it is full. Allocates
  /// only while buffers grow and once per written chunk (its index entry).
  /// Throws std::invalid_argument for an unknown channel id, std::runtime_error on I/O failure.
  void writeMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                    std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  /// Writes a Metadata record (indexed in the summary). Closes the open chunk first.
  void addMetadata(const std::string& name, const KeyValueMap& metadata);
  /// Closes the open chunk (if any) and flushes the sink: call it on a timer so that
  /// at most one interval of data is lost when the process dies.
  void flush();
  /// Writes the last chunk, DataEnd, summary, summary offsets, footer and magic.
  void close();

  bool isClosed() const { return closed_; }
  const McapWriterStatistics& statistics() const { return statistics_; }
  /// Bytes in the open (not yet written) chunk.
  std::size_t openChunkBytes() const { return chunk_records_.size(); }
  /// The sink (e.g. a MemorySink after close()).
  const ByteSink& sink() const { return *sink_; }

 private:
  struct ChunkIndexEntry;
  void writeToSink(const std::uint8_t* data, std::size_t size);
  void writeToSink(const std::vector<std::uint8_t>& bytes) {
    writeToSink(bytes.data(), bytes.size());
  }
  void writeChunk();
  void writeSummaryAndFooter();

  std::unique_ptr<ByteSink> sink_;
  McapWriterOptions options_;
  bool closed_ = false;
  bool in_data_section_ = true;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_state_ = 0;
  std::uint32_t summary_crc_state_ = 0;
  bool in_summary_ = false;

  std::vector<Schema> schemas_;    // id = index + 1
  std::vector<Channel> channels_;  // id = index + 1
  std::vector<std::uint64_t> channel_message_counts_;  // index = channel id

  // Open chunk.
  std::vector<std::uint8_t> chunk_records_;
  std::uint64_t chunk_start_time_ns_ = 0;
  std::uint64_t chunk_end_time_ns_ = 0;
  std::uint64_t chunk_message_count_ = 0;
  std::vector<std::vector<std::uint64_t>> chunk_message_index_;  // [channel] = (time, offset)...
  std::vector<std::uint16_t> chunk_channels_;                    // channels used in the chunk

  // Scratch buffers reused across chunks.
  std::vector<std::uint8_t> compressed_;
  std::vector<std::uint8_t> record_;
  struct Compressor;
  std::unique_ptr<Compressor> compressor_;

  std::vector<ChunkIndexEntry> chunk_indexes_;
  struct MetadataIndexEntry {
    std::uint64_t offset;
    std::uint64_t length;
    std::string name;
  };
  std::vector<MetadataIndexEntry> metadata_indexes_;
  std::uint64_t message_start_time_ns_ = 0;
  std::uint64_t message_end_time_ns_ = 0;
  McapWriterStatistics statistics_;
};

}  // namespace hx::recorder
