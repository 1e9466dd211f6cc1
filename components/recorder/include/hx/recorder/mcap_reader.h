#pragma once
// McapReader: reads MCAP files (https://mcap.dev/spec), indexed or not.
//
// Fast path: trailing magic + Footer -> summary section (CRC-checked): schemas,
// channels, statistics, chunk indexes, metadata indexes. Recovery path (no or
// bad footer/summary, e.g. the writer was killed): records are scanned from the
// start; every message in a complete, CRC-valid chunk is recovered and the scan
// stops at the first record that runs past the end of the file.
//
// Problems never throw and never crash: each becomes a McapDiagnostic with the
// byte offset of the record at fault. Unknown opcodes are skipped (spec).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hx/recorder/mcap_format.h"

namespace hx::recorder {

/// Random-access bytes. read() returns false if [offset, offset + size) is not inside.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  virtual bool read(std::uint64_t offset, std::size_t size, std::uint8_t* out) const = 0;
};

/// A file opened read-only (pread). Throws std::runtime_error naming the path.
class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::string& path);
  ~FileSource() override;
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  std::uint64_t size() const override { return size_; }
  bool read(std::uint64_t offset, std::size_t size, std::uint8_t* out) const override;

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// Bytes held in memory (tests).
class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {}
  std::uint64_t size() const override { return bytes_.size(); }
  bool read(std::uint64_t offset, std::size_t size, std::uint8_t* out) const override;

 private:
  std::vector<std::uint8_t> bytes_;
};

struct McapDiagnostic {
  enum class Severity { kWarning, kError };
  Severity severity = Severity::kError;
  std::uint64_t offset = 0;  ///< byte offset in the file of the record (or field) at fault
  std::string message;
  /// "error at byte 1234: Chunk CRC mismatch ..."
  std::string toString() const;
};

struct McapReadOptions {
  bool force_scan = false;     ///< ignore the summary, scan from the start (recovery path)
  bool validate_crcs = true;   ///< check chunk CRCs (and the summary CRC at open)
};

/// One message, valid only during the visit callback.
struct MessageView {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;  ///< nullptr when the channel has no schema
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint64_t record_offset = 0;  ///< of the Chunk (or the unchunked Message) in the file
};

enum class ReadOrder {
  kFile,     ///< chunk by chunk, records in the order written
  kLogTime,  ///< ascending log_time; ties keep file order
};

struct ChannelSummary {
  std::uint16_t channel_id = 0;
  std::string topic;
  std::string message_encoding;
  std::string schema_name;  ///< empty when no schema
  std::uint64_t message_count = 0;
  std::uint64_t first_log_time_ns = 0;  ///< 0 when the channel has no messages
  std::uint64_t last_log_time_ns = 0;
};

/// What `hx info` prints.
struct McapSummary {
  std::string profile;
  std::string library;
  bool indexed = false;  ///< true: from the summary section; false: from a full scan
  std::uint64_t message_count = 0;
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint32_t chunk_count = 0;
  std::uint32_t metadata_count = 0;
  std::vector<std::string> compressions;  ///< distinct chunk compressions ("" = none)
  std::vector<ChannelSummary> channels;   ///< by channel id
};

class McapReader {
 public:
  /// Opens and indexes `source`; problems go to diagnostics().
  explicit McapReader(std::unique_ptr<ByteSource> source, McapReadOptions options = {});
  /// Opens `path`. Throws std::runtime_error only if the file cannot be opened.
  static McapReader openFile(const std::string& path, McapReadOptions options = {});
  ~McapReader();
  McapReader(McapReader&&) noexcept;
  McapReader& operator=(McapReader&&) noexcept;
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  /// All problems found so far (open, reads, validate), in the order found.
  const std::vector<McapDiagnostic>& diagnostics() const;
  /// True while no diagnostic of severity kError has been recorded.
  bool ok() const;
  /// True when the summary section was used (fast path).
  bool isIndexed() const;
  const std::string& profile() const;
  const std::string& library() const;

  const std::vector<Schema>& schemas() const;    ///< by id
  const std::vector<Channel>& channels() const;  ///< by id
  const Schema* schema(std::uint16_t id) const;  ///< nullptr if unknown
  const Channel* channel(std::uint16_t id) const;

  /// Per-channel counts and times. Indexed files: from Statistics and Message Index
  /// records (no decompression). Otherwise from the scan done at open.
  McapSummary summary();

  /// Visits every readable message; `visit` returns false to stop. Returns the number
  /// visited. Chunks that fail (CRC, decompression) are reported and skipped.
  std::uint64_t readMessages(ReadOrder order, const std::function<bool(const MessageView&)>& visit);

  /// All Metadata records.
  std::vector<Metadata> readMetadata();

  /// Full check: scans every record, checks chunk and data-section CRCs, and (for an
  /// indexed file) that the summary agrees with the scan. Returns ok().
  bool validate();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hx::recorder
