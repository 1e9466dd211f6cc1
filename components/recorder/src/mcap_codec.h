#pragma once
// Internal: MCAP constants, little-endian encoding, bounds-checked decoding,
// CRC32 and chunk (de)compression. Not installed.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hx/recorder/mcap_format.h"

namespace hx::recorder::detail {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr std::size_t kRecordPrefixBytes = 1 + 8;  // opcode + content length
inline constexpr std::size_t kFooterContentBytes = 8 + 8 + 4;
inline constexpr std::size_t kFooterRecordBytes = kRecordPrefixBytes + kFooterContentBytes;

enum Opcode : std::uint8_t {
  kOpHeader = 0x01,
  kOpFooter = 0x02,
  kOpSchema = 0x03,
  kOpChannel = 0x04,
  kOpMessage = 0x05,
  kOpChunk = 0x06,
  kOpMessageIndex = 0x07,
  kOpChunkIndex = 0x08,
  kOpAttachment = 0x09,
  kOpAttachmentIndex = 0x0A,
  kOpStatistics = 0x0B,
  kOpMetadata = 0x0C,
  kOpMetadataIndex = 0x0D,
  kOpSummaryOffset = 0x0E,
  kOpDataEnd = 0x0F,
};

/// "Schema", "Chunk", ... or "unknown".
const char* opcodeName(std::uint8_t opcode);

// ---- CRC32 (IEEE 802.3, reflected, as zlib/MCAP) -----------------------------
inline constexpr std::uint32_t kCrcInit = 0xFFFFFFFFu;
std::uint32_t crc32Update(std::uint32_t state, const std::uint8_t* data, std::size_t size);
inline std::uint32_t crc32Final(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  return crc32Final(crc32Update(kCrcInit, data, size));
}

// ---- encoding ------------------------------------------------------------------
inline void putU8(std::vector<std::uint8_t>& out, std::uint8_t value) { out.push_back(value); }
inline void putU16(std::vector<std::uint8_t>& out, std::uint16_t value) {
  const std::uint8_t bytes[2] = {static_cast<std::uint8_t>(value),
                                 static_cast<std::uint8_t>(value >> 8)};
  out.insert(out.end(), bytes, bytes + 2);
}
inline void putU32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  std::uint8_t bytes[4];
  for (int i = 0; i < 4; ++i) bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
  out.insert(out.end(), bytes, bytes + 4);
}
inline void putU64(std::vector<std::uint8_t>& out, std::uint64_t value) {
  std::uint8_t bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
  out.insert(out.end(), bytes, bytes + 8);
}
inline void storeU64(std::uint8_t* at, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) at[i] = static_cast<std::uint8_t>(value >> (8 * i));
}
inline void storeU32(std::uint8_t* at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) at[i] = static_cast<std::uint8_t>(value >> (8 * i));
}
void putString(std::vector<std::uint8_t>& out, std::string_view text);
void putStringMap(std::vector<std::uint8_t>& out, const KeyValueMap& map);
/// Starts a record: opcode and a length placeholder. Returns the position of the placeholder.
inline std::size_t beginRecord(std::vector<std::uint8_t>& out, std::uint8_t opcode) {
  out.push_back(opcode);
  const std::size_t at = out.size();
  putU64(out, 0);
  return at;
}
inline void endRecord(std::vector<std::uint8_t>& out, std::size_t length_at) {
  storeU64(out.data() + length_at, out.size() - length_at - 8);
}

// ---- decoding (never reads out of bounds; a failed read sets ok = false) -----
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool ok() const { return ok_; }
  std::size_t position() const { return position_; }
  std::size_t remaining() const { return size_ - position_; }
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::uint64_t u64();
  std::string string();
  /// uint32 length-prefixed bytes.
  std::vector<std::uint8_t> bytes32();
  /// Advances over `count` bytes and returns a pointer to them (nullptr on failure).
  const std::uint8_t* skip(std::uint64_t count);
  KeyValueMap stringMap();
  void fail() { ok_ = false; }

 private:
  bool need(std::uint64_t count);
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
  bool ok_ = true;
};

// ---- compression ---------------------------------------------------------------
/// Compresses `input` into `output` (resized). Throws std::runtime_error on failure.
class ChunkCompressor {
 public:
  ChunkCompressor(Compression compression, int level);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;
  void compress(const std::uint8_t* input, std::size_t size, std::vector<std::uint8_t>& output);

 private:
  Compression compression_;
  int level_;
  void* zstd_context_ = nullptr;
};

/// Decompresses a chunk's records. `compression` is the MCAP name. Returns an empty
/// string on success, otherwise what went wrong. Never allocates more than
/// max_uncompressed_bytes.
std::string decompressChunk(std::string_view compression, const std::uint8_t* input,
                            std::size_t size, std::uint64_t uncompressed_size,
                            std::vector<std::uint8_t>& output);
inline constexpr std::uint64_t kMaxChunkUncompressedBytes = 1ull << 30;

}  // namespace hx::recorder::detail
