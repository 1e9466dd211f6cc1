#pragma once
// Types shared by the MCAP writer and reader (https://mcap.dev/spec).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hx::recorder {

/// Chunk compression. MCAP names: "" (none), "lz4" (LZ4 frame format), "zstd".
enum class Compression : std::uint8_t { kNone, kLz4, kZstd };

/// The MCAP name of a compression ("", "lz4", "zstd").
std::string_view compressionName(Compression compression);

/// Parses "none", "" , "lz4" or "zstd" (configuration spelling); nullopt otherwise.
std::optional<Compression> parseCompression(std::string_view name);

using KeyValueMap = std::map<std::string, std::string>;

/// A Schema record (op 0x03). id 0 is reserved for "no schema".
struct Schema {
  std::uint16_t id = 0;
  std::string name;      ///< e.g. "hx::Sample" (the OMG IDL root type)
  std::string encoding;  ///< e.g. "omgidl", "ros2msg", "" (none)
  std::vector<std::uint8_t> data;

  bool operator==(const Schema& other) const;
};

/// A Channel record (op 0x04).
struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic;
  std::string message_encoding;  ///< e.g. "cdr"
  KeyValueMap metadata;          ///< the recorder stores the QoS here

  bool operator==(const Channel& other) const;
};

/// A Metadata record (op 0x0C).
struct Metadata {
  std::string name;
  KeyValueMap metadata;

  bool operator==(const Metadata& other) const;
};

}  // namespace hx::recorder
