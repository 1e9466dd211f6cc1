#include "mcap_codec.h"

#include <lz4frame.h>
#include <zstd.h>

#include <array>
#include <stdexcept>

namespace hx::recorder {

std::string_view compressionName(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
  }
  return "";
}

std::optional<Compression> parseCompression(std::string_view name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "lz4") return Compression::kLz4;
  if (name == "zstd") return Compression::kZstd;
  return std::nullopt;
}

bool Schema::operator==(const Schema& other) const {
  return id == other.id && name == other.name && encoding == other.encoding && data == other.data;
}
bool Channel::operator==(const Channel& other) const {
  return id == other.id && schema_id == other.schema_id && topic == other.topic &&
         message_encoding == other.message_encoding && metadata == other.metadata;
}
bool Metadata::operator==(const Metadata& other) const {
  return name == other.name && metadata == other.metadata;
}

namespace detail {

const char* opcodeName(std::uint8_t opcode) {
  switch (opcode) {
    case kOpHeader: return "Header";
    case kOpFooter: return "Footer";
    case kOpSchema: return "Schema";
    case kOpChannel: return "Channel";
    case kOpMessage: return "Message";
    case kOpChunk: return "Chunk";
    case kOpMessageIndex: return "MessageIndex";
    case kOpChunkIndex: return "ChunkIndex";
    case kOpAttachment: return "Attachment";
    case kOpAttachmentIndex: return "AttachmentIndex";
    case kOpStatistics: return "Statistics";
    case kOpMetadata: return "Metadata";
    case kOpMetadataIndex: return "MetadataIndex";
    case kOpSummaryOffset: return "SummaryOffset";
    case kOpDataEnd: return "DataEnd";
    default: return "unknown";
  }
}

// ---- CRC32: slicing-by-8 over the reflected polynomial 0xEDB88320 ----------------
namespace {
using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;
CrcTables makeCrcTables() {
  CrcTables tables{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t crc = i;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    tables[0][i] = crc;
  }
  for (std::uint32_t i = 0; i < 256; ++i) {
    for (int slice = 1; slice < 8; ++slice) {
      const std::uint32_t previous = tables[slice - 1][i];
      tables[slice][i] = (previous >> 8) ^ tables[0][previous & 0xFF];
    }
  }
  return tables;
}
const CrcTables& crcTables() {
  static const CrcTables tables = makeCrcTables();
  return tables;
}
}  // namespace

std::uint32_t crc32Update(std::uint32_t state, const std::uint8_t* data, std::size_t size) {
  const CrcTables& t = crcTables();
  std::uint32_t crc = state;
  while (size >= 8) {
    const std::uint32_t low = crc ^ (static_cast<std::uint32_t>(data[0]) |
                                     static_cast<std::uint32_t>(data[1]) << 8 |
                                     static_cast<std::uint32_t>(data[2]) << 16 |
                                     static_cast<std::uint32_t>(data[3]) << 24);
    crc = t[7][low & 0xFF] ^ t[6][(low >> 8) & 0xFF] ^ t[5][(low >> 16) & 0xFF] ^
          t[4][low >> 24] ^ t[3][data[4]] ^ t[2][data[5]] ^ t[1][data[6]] ^ t[0][data[7]];
    data += 8;
    size -= 8;
  }
  while (size-- > 0) crc = (crc >> 8) ^ t[0][(crc ^ *data++) & 0xFF];
  return crc;
}

// ---- encoding ----------------------------------------------------------------------
void putString(std::vector<std::uint8_t>& out, std::string_view text) {
  putU32(out, static_cast<std::uint32_t>(text.size()));
  out.insert(out.end(), text.begin(), text.end());
}

void putStringMap(std::vector<std::uint8_t>& out, const KeyValueMap& map) {
  const std::size_t length_at = out.size();
  putU32(out, 0);
  for (const auto& [key, value] : map) {
    putString(out, key);
    putString(out, value);
  }
  storeU32(out.data() + length_at, static_cast<std::uint32_t>(out.size() - length_at - 4));
}

// ---- decoding ----------------------------------------------------------------------
bool Cursor::need(std::uint64_t count) {
  if (!ok_ || count > size_ - position_) {
    ok_ = false;
    return false;
  }
  return true;
}
std::uint8_t Cursor::u8() { return need(1) ? data_[position_++] : 0; }
std::uint16_t Cursor::u16() {
  if (!need(2)) return 0;
  const std::uint16_t value =
      static_cast<std::uint16_t>(data_[position_] | (data_[position_ + 1] << 8));
  position_ += 2;
  return value;
}
std::uint32_t Cursor::u32() {
  if (!need(4)) return 0;
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | data_[position_ + i];
  position_ += 4;
  return value;
}
std::uint64_t Cursor::u64() {
  if (!need(8)) return 0;
  std::uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = (value << 8) | data_[position_ + i];
  position_ += 8;
  return value;
}
const std::uint8_t* Cursor::skip(std::uint64_t count) {
  if (!need(count)) return nullptr;
  const std::uint8_t* at = data_ + position_;
  position_ += count;
  return at;
}
std::string Cursor::string() {
  const std::uint32_t length = u32();
  const std::uint8_t* at = skip(length);
  return at ? std::string(reinterpret_cast<const char*>(at), length) : std::string();
}
std::vector<std::uint8_t> Cursor::bytes32() {
  const std::uint32_t length = u32();
  const std::uint8_t* at = skip(length);
  return at ? std::vector<std::uint8_t>(at, at + length) : std::vector<std::uint8_t>();
}
KeyValueMap Cursor::stringMap() {
  KeyValueMap map;
  const std::uint32_t length = u32();
  const std::uint8_t* at = skip(length);
  if (!at) return map;
  Cursor entries(at, length);
  while (entries.ok() && entries.remaining() > 0) {
    std::string key = entries.string();
    std::string value = entries.string();
    if (entries.ok()) map.emplace(std::move(key), std::move(value));
  }
  if (!entries.ok()) fail();
  return map;
}

// ---- compression -------------------------------------------------------------------
ChunkCompressor::ChunkCompressor(Compression compression, int level)
    : compression_(compression), level_(level) {
  if (compression_ == Compression::kZstd) {
    zstd_context_ = ZSTD_createCCtx();
    if (!zstd_context_) throw std::runtime_error("ZSTD_createCCtx failed");
  }
}

ChunkCompressor::~ChunkCompressor() {
  if (zstd_context_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_context_));
}

void ChunkCompressor::compress(const std::uint8_t* input, std::size_t size,
                               std::vector<std::uint8_t>& output) {
  switch (compression_) {
    case Compression::kNone:
      output.assign(input, input + size);
      return;
    case Compression::kZstd: {
      output.resize(ZSTD_compressBound(size));
      const std::size_t written =
          ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_context_), output.data(), output.size(),
                            input, size, level_);
      if (ZSTD_isError(written)) {
        throw std::runtime_error(std::string("zstd compression failed: ") +
                                 ZSTD_getErrorName(written));
      }
      output.resize(written);
      return;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t preferences{};
      preferences.frameInfo.contentSize = size;  // lets readers check the size up front
      preferences.compressionLevel = level_;
      output.resize(LZ4F_compressFrameBound(size, &preferences));
      const std::size_t written =
          LZ4F_compressFrame(output.data(), output.size(), input, size, &preferences);
      if (LZ4F_isError(written)) {
        throw std::runtime_error(std::string("lz4 compression failed: ") +
                                 LZ4F_getErrorName(written));
      }
      output.resize(written);
      return;
    }
  }
}

std::string decompressChunk(std::string_view compression, const std::uint8_t* input,
                            std::size_t size, std::uint64_t uncompressed_size,
                            std::vector<std::uint8_t>& output) {
  if (uncompressed_size > kMaxChunkUncompressedBytes) {
    return "uncompressed_size " + std::to_string(uncompressed_size) + " exceeds the reader's limit " +
           std::to_string(kMaxChunkUncompressedBytes);
  }
  if (compression.empty()) {
    if (size != uncompressed_size) {
      return "uncompressed chunk holds " + std::to_string(size) + " bytes but uncompressed_size is " +
             std::to_string(uncompressed_size);
    }
    output.assign(input, input + size);
    return {};
  }
  if (compression == "zstd") {
    const unsigned long long frame_size = ZSTD_getFrameContentSize(input, size);
    if (frame_size == ZSTD_CONTENTSIZE_ERROR) return "zstd decompression failed: not a zstd frame";
    if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size) {
      return "zstd frame holds " + std::to_string(frame_size) + " bytes but uncompressed_size is " +
             std::to_string(uncompressed_size);
    }
    output.resize(uncompressed_size);
    const std::size_t written = ZSTD_decompress(output.data(), output.size(), input, size);
    if (ZSTD_isError(written)) {
      return std::string("zstd decompression failed: ") + ZSTD_getErrorName(written);
    }
    if (written != uncompressed_size) {
      return "zstd decompressed " + std::to_string(written) + " bytes, uncompressed_size is " +
             std::to_string(uncompressed_size);
    }
    return {};
  }
  if (compression == "lz4") {
    LZ4F_dctx* context = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION))) {
      return "LZ4F_createDecompressionContext failed";
    }
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> owner(
        context, &LZ4F_freeDecompressionContext);
    LZ4F_frameInfo_t info{};
    std::size_t consumed = size;
    std::size_t hint = LZ4F_getFrameInfo(context, &info, input, &consumed);
    if (LZ4F_isError(hint)) {
      return std::string("lz4 decompression failed: ") + LZ4F_getErrorName(hint);
    }
    if (info.contentSize != 0 && info.contentSize != uncompressed_size) {
      return "lz4 frame holds " + std::to_string(info.contentSize) +
             " bytes but uncompressed_size is " + std::to_string(uncompressed_size);
    }
    output.resize(uncompressed_size);
    std::size_t in_position = consumed;
    std::size_t out_position = 0;
    while (hint != 0) {
      std::size_t in_bytes = size - in_position;
      std::size_t out_bytes = output.size() - out_position;
      if (in_bytes == 0) return "lz4 decompression failed: frame is truncated";
      hint = LZ4F_decompress(context, output.data() + out_position, &out_bytes,
                             input + in_position, &in_bytes, nullptr);
      if (LZ4F_isError(hint)) {
        return std::string("lz4 decompression failed: ") + LZ4F_getErrorName(hint);
      }
      in_position += in_bytes;
      out_position += out_bytes;
      if (hint != 0 && in_bytes == 0 && out_bytes == 0) {
        return "lz4 decompression failed: output larger than uncompressed_size " +
               std::to_string(uncompressed_size);
      }
    }
    if (out_position != uncompressed_size) {
      return "lz4 decompressed " + std::to_string(out_position) + " bytes, uncompressed_size is " +
             std::to_string(uncompressed_size);
    }
    return {};
  }
  return "unsupported compression \"" + std::string(compression) + "\"";
}

}  // namespace detail
}  // namespace hx::recorder
