// The Foxglove WebSocket protocol v1 (subprotocol "foxglove.websocket.v1",
// https://github.com/foxglove/ws-protocol, docs/spec.md) as hx bridge speaks
// it: the server's JSON messages, the binary Message Data frame, and the
// client's messages parsed and checked. No DDS and no sockets here: the node
// (node/bridge_main.cc) moves these texts and bytes.
//
// hx extension: a subscription may carry "maxRateHz" (a number > 0), the
// most messages per second the client wants on that channel; servers that
// do not know it ignore it (docs/bridge.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hx::bridge {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr uint8_t kMessageDataOpcode = 0x01;        // server -> client
inline constexpr uint8_t kClientMessageDataOpcode = 0x01;  // client -> server
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;

/// A server channel: one hx topic, CDR messages with an omgidl schema.
struct Channel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding = "cdr";
  std::string schema_name;  // "hx::CableState"
  std::string schema;       // self-contained IDL text
  std::string schema_encoding = "omgidl";
};

struct ServerInfo {
  std::string name;
  std::vector<std::string> capabilities;         // e.g. "clientPublish"
  std::vector<std::string> supported_encodings;  // sent only when not empty
  std::vector<std::pair<std::string, std::string>> metadata;
  std::string session_id;
};

std::string server_info_json(const ServerInfo& info);
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<uint32_t>& channel_ids);
/// level: 0 info, 1 warning, 2 error; `id` empty: none.
std::string status_json(int level, const std::string& message, const std::string& id = "");

/// Writes one Message Data frame into `out` (replacing its contents):
/// opcode 0x01, subscription id (u32 LE), receive time (u64 ns LE), payload.
void frame_message_data(std::string& out, uint32_t subscription_id, uint64_t receive_time_ns,
                        const uint8_t* payload, std::size_t payload_size);

/// One subscription of a client's "subscribe".
struct Subscription {
  uint32_t id = 0;
  uint32_t channel_id = 0;
  double max_rate_hz = 0.0;  // 0: every message (hx extension "maxRateHz")
};

/// One channel of a client's "advertise" (clientPublish).
struct ClientChannel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};

/// A client's JSON message, checked. `error` is set (and nothing else is
/// meaningful) when the text is not a message this server understands.
struct ClientMessage {
  enum class Op { kSubscribe, kUnsubscribe, kAdvertise, kUnadvertise, kOther };
  Op op = Op::kOther;
  std::string op_name;
  std::vector<Subscription> subscriptions;   // kSubscribe
  std::vector<uint32_t> ids;                 // kUnsubscribe: subscription ids; kUnadvertise: channel ids
  std::vector<ClientChannel> channels;       // kAdvertise
  std::string error;
};
ClientMessage parse_client_message(const std::string& text);

/// A client's binary Client Message Data frame: opcode 0x01, channel id
/// (u32 LE), payload. nullopt when it is too short or has another opcode.
struct ClientData {
  uint32_t channel_id = 0;
  const uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
};
std::optional<ClientData> parse_client_data(const uint8_t* data, std::size_t size);

/// "--max-rate TOPIC=HZ": the topic and the rate; throws std::invalid_argument
/// naming the text when it is not TOPIC=positive number.
std::pair<std::string, double> parse_max_rate(const std::string& text);

}  // namespace hx::bridge
