#include "hx/bridge/protocol.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace hx::bridge {

namespace {
using nlohmann::json;

void put_le(std::string& out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

uint32_t read_u32_le(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}

// A non-negative integer that fits in 32 bits, or an error naming `what`.
bool get_id(const json& object, const char* key, uint32_t& out, std::string& error) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer() || it->get<int64_t>() < 0 ||
      it->get<int64_t>() > std::numeric_limits<uint32_t>::max()) {
    error = std::string("'") + key + "' must be an integer in 0..4294967295";
    return false;
  }
  out = static_cast<uint32_t>(it->get<int64_t>());
  return true;
}

bool get_string(const json& object, const char* key, std::string& out, std::string& error) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_string()) {
    error = std::string("'") + key + "' must be a string";
    return false;
  }
  out = it->get<std::string>();
  return true;
}
}  // namespace

std::string server_info_json(const ServerInfo& info) {
  json j{{"op", "serverInfo"}, {"name", info.name}, {"capabilities", info.capabilities}};
  if (!info.supported_encodings.empty()) j["supportedEncodings"] = info.supported_encodings;
  json metadata = json::object();
  for (const auto& [key, value] : info.metadata) metadata[key] = value;
  j["metadata"] = metadata;
  if (!info.session_id.empty()) j["sessionId"] = info.session_id;
  return j.dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_json(const std::vector<uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string status_json(int level, const std::string& message, const std::string& id) {
  json j{{"op", "status"}, {"level", level}, {"message", message}};
  if (!id.empty()) j["id"] = id;
  return j.dump();
}

void frame_message_data(std::string& out, uint32_t subscription_id, uint64_t receive_time_ns,
                        const uint8_t* payload, std::size_t payload_size) {
  out.clear();
  out.reserve(kMessageDataHeaderBytes + payload_size);
  out.push_back(static_cast<char>(kMessageDataOpcode));
  put_le(out, subscription_id, 4);
  put_le(out, receive_time_ns, 8);
  out.append(reinterpret_cast<const char*>(payload), payload_size);
}

ClientMessage parse_client_message(const std::string& text) {
  ClientMessage m;
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    m.error = "not a JSON object";
    return m;
  }
  if (!get_string(j, "op", m.op_name, m.error)) return m;
  if (m.op_name == "subscribe") {
    m.op = ClientMessage::Op::kSubscribe;
    const auto list = j.find("subscriptions");
    if (list == j.end() || !list->is_array()) {
      m.error = "subscribe: 'subscriptions' must be an array";
      return m;
    }
    for (const json& s : *list) {
      Subscription sub;
      if (!s.is_object() || !get_id(s, "id", sub.id, m.error) || !get_id(s, "channelId", sub.channel_id, m.error)) {
        if (m.error.empty()) m.error = "a subscription must be an object";
        m.error = "subscribe: " + m.error;
        return m;
      }
      if (const auto rate = s.find("maxRateHz"); rate != s.end() && !rate->is_null()) {
        if (!rate->is_number() || !(rate->get<double>() > 0.0) || !std::isfinite(rate->get<double>())) {
          m.error = "subscribe: 'maxRateHz' must be a number > 0";
          return m;
        }
        sub.max_rate_hz = rate->get<double>();
      }
      m.subscriptions.push_back(sub);
    }
  } else if (m.op_name == "unsubscribe" || m.op_name == "unadvertise") {
    const bool unsubscribe = m.op_name == "unsubscribe";
    m.op = unsubscribe ? ClientMessage::Op::kUnsubscribe : ClientMessage::Op::kUnadvertise;
    const char* key = unsubscribe ? "subscriptionIds" : "channelIds";
    const auto list = j.find(key);
    if (list == j.end() || !list->is_array()) {
      m.error = m.op_name + ": '" + key + "' must be an array";
      return m;
    }
    for (const json& id : *list) {
      if (!id.is_number_integer() || id.get<int64_t>() < 0 || id.get<int64_t>() > std::numeric_limits<uint32_t>::max()) {
        m.error = m.op_name + ": ids must be integers in 0..4294967295";
        return m;
      }
      m.ids.push_back(static_cast<uint32_t>(id.get<int64_t>()));
    }
  } else if (m.op_name == "advertise") {
    m.op = ClientMessage::Op::kAdvertise;
    const auto list = j.find("channels");
    if (list == j.end() || !list->is_array()) {
      m.error = "advertise: 'channels' must be an array";
      return m;
    }
    for (const json& c : *list) {
      ClientChannel channel;
      if (!c.is_object() || !get_id(c, "id", channel.id, m.error) || !get_string(c, "topic", channel.topic, m.error) ||
          !get_string(c, "encoding", channel.encoding, m.error) ||
          !get_string(c, "schemaName", channel.schema_name, m.error)) {
        if (m.error.empty()) m.error = "a channel must be an object";
        m.error = "advertise: " + m.error;
        return m;
      }
      m.channels.push_back(std::move(channel));
    }
  }
  return m;
}

std::optional<ClientData> parse_client_data(const uint8_t* data, std::size_t size) {
  if (size < 5 || data[0] != kClientMessageDataOpcode) return std::nullopt;
  ClientData d;
  d.channel_id = read_u32_le(data + 1);
  d.payload = data + 5;
  d.payload_size = size - 5;
  return d;
}

std::pair<std::string, double> parse_max_rate(const std::string& text) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("--max-rate: expected TOPIC=HZ, got '" + text + "'");
  const std::string number = text.substr(eq + 1);
  char* end = nullptr;
  const double hz = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size() || !(hz > 0.0) || !std::isfinite(hz))
    throw std::invalid_argument("--max-rate: the rate in '" + text + "' must be a number > 0 (Hz)");
  return {text.substr(0, eq), hz};
}

}  // namespace hx::bridge
