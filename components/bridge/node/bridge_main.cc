// hx_bridge — the live DDS domain as a Foxglove WebSocket server
// (subprotocol foxglove.websocket.v1; docs/bridge.md).
//
// Reads:  every topic that has a writer (discovered at run time, also those
//         that appear later), any hx type, as raw CDR: one keep-last reader
//         per topic with the first writer's reliability and durability.
// Writes: WebSocket clients (ws://ADDRESS:PORT): each topic advertised as a
//         "cdr" channel with its omgidl schema (the MCAP recordings' schema),
//         Message Data frames per subscription; plain HTTP GET of --web-root.
//         With --allow-publish, those topics from clients (validated as
//         their hx type), with the registry's QoS.
//         ComponentStatus on hx/diagnostics/status (values: clients, channels,
//         subscriptions, sent, dropped, published, publish_rejected).
//
//   hx_bridge [--address 127.0.0.1] [--port 8765] [--max-rate TOPIC=HZ ...]
//             [--allow-publish TOPIC[,TOPIC]] [--queue N] [--web-root DIR]
//
// Threads: the middleware's listeners only signal a Wakeup. The node thread
// takes the samples, downsamples them per subscription and puts them into
// each subscriber's bounded queue (drop-oldest: a slow client loses its
// oldest messages, nothing waits). The WebSocket thread (asio) moves queued
// messages into the socket while the connection has less than
// kMaxBufferedBytes in flight, and handles every client message.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hx/bridge/channel_table.h"
#include "hx/bridge/drop_oldest_queue.h"
#include "hx/bridge/protocol.h"
#include "hx/bridge/rate_limiter.h"
#include "hx/bridge/static_files.h"
#include "hx/core/clock.h"
#include "hx/core/command_line.h"
#include "hx/core/config.h"
#include "hx/core/config_path.h"
#include "hx/core/node.h"
#include "hx/core/observer.h"
#include "hx/core/security.h"
#include "hx/core/topics.h"
#include "hx/cdr_decoder.h"
#include "hx/idl_text.h"
#include "hx/recorder/recording.h"

namespace {

namespace bridge = hx::bridge;
using Server = websocketpp::server<websocketpp::config::asio>;
using ConnectionHdl = websocketpp::connection_hdl;

// Bytes handed to a connection and not yet written to its socket, above
// which queued messages wait (and the oldest are dropped) instead.
constexpr std::size_t kMaxBufferedBytes = 64 * 1024;
// The socket's kernel send buffer (the kernel doubles it): small, so that a
// client that stops reading is noticed within about a second at 1 kHz
// (hx/cable/{platform}/state: ~270 B a frame), not after the 4 MB that autotuning
// gives a loopback socket (measured: 1.08 MB queued after 4 s paused).
constexpr int kSocketSendBufferBytes = 32 * 1024;
// Keep-last depth of the bridge's readers: never holds a writer back.
constexpr int kReaderDepth = 16;

struct BridgeOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 8765;
  std::vector<std::string> max_rates;    // TOPIC=HZ
  std::vector<std::string> allow_publish;
  std::size_t queue_messages = 256;
  std::string web_root;
};

struct ClientSubscription {
  uint32_t id = 0;
  uint32_t channel_id = 0;
  bridge::RateLimiter limiter;
};

// A client publication (clientPublish): its client channel and topic.
struct ClientPublication {
  std::string topic;
  std::string schema_name;
};

struct Client {
  Client(uint64_t number_, ConnectionHdl hdl_, std::size_t capacity) : number(number_), hdl(std::move(hdl_)), queue(capacity) {}
  const uint64_t number;
  const ConnectionHdl hdl;
  std::string remote;
  std::mutex mutex;  // guards queue and subscriptions (node thread and WebSocket thread)
  bridge::DropOldestQueue<std::string> queue;
  std::vector<ClientSubscription> subscriptions;
  std::atomic<bool> flush_posted{false};
  // WebSocket thread only:
  std::set<uint32_t> advertised;
  std::map<uint32_t, ClientPublication> publications;
  std::string out;  // the message being sent
  // Node thread only:
  uint64_t dropped_logged = 0;
  int64_t last_drop_log_ns = 0;
};

std::vector<std::string> split_commas(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const std::string& item : items) {
    std::stringstream s(item);
    std::string part;
    while (std::getline(s, part, ','))
      if (!part.empty()) out.push_back(part);
  }
  return out;
}

class Bridge {
 public:
  Bridge(const BridgeOptions& options, Server& server, asio::io_context& io)
      : options_(options), server_(server), io_(io) {
    for (const std::string& text : options.max_rates) default_rates_.insert(bridge::parse_max_rate(text));
    for (const std::string& topic : split_commas(options.allow_publish)) {
      const hx::TopicInfo* info = hx::find_topic(topic);
      if (!info) throw std::invalid_argument("--allow-publish: '" + topic + "' is not a topic of the hx contract (hx topics --contract)");
      allowed_publish_[topic] = info;
    }
    if (!allowed_publish_.empty()) idl_types_ = std::make_unique<hx::IdlTypes>(hx::IdlTypes::parse(hx::all_idl()));
    server_.set_validate_handler([this](ConnectionHdl hdl) { return on_validate(hdl); });
    server_.set_open_handler([this](ConnectionHdl hdl) { on_open(hdl); });
    server_.set_close_handler([this](ConnectionHdl hdl) { on_close(hdl); });
    server_.set_message_handler([this](ConnectionHdl hdl, Server::message_ptr msg) { on_message(hdl, msg); });
    server_.set_http_handler([this](ConnectionHdl hdl) { on_http(hdl); });
    // After accept (the socket is open only then; websocketpp's socket_init
    // handler runs before it): a small kernel send buffer, no Nagle delay.
    server_.set_tcp_post_init_handler([this](ConnectionHdl hdl) {
      websocketpp::lib::error_code ec;
      Server::connection_ptr con = server_.get_con_from_hdl(hdl, ec);
      if (ec) return;
      asio::error_code option_ec;
      con->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), option_ec);
      con->get_raw_socket().set_option(asio::socket_base::send_buffer_size(kSocketSendBufferBytes), option_ec);
      if (option_ec) spdlog::warn("cannot set the send buffer of a connection: {}", option_ec.message());
    });
  }

  /// Joins the domain as an observer (hx/core/observer.h); `node` publishes the status.
  void start_dds(hx::NodeRuntime& node) {
    node_ = &node;
    observer_ = std::make_unique<hx::Observer>(node.options().domain, node.name() + "_rx", kReaderDepth);
    clients_metric_ = &node.gauge("clients");
    channels_metric_ = &node.gauge("channels");
    subscriptions_metric_ = &node.gauge("subscriptions");
    sent_metric_ = &node.counter("sent");
    dropped_metric_ = &node.counter("dropped");
    published_metric_ = &node.counter("published");
    rejected_metric_ = &node.counter("publish_rejected");
    // The writers of the --allow-publish topics now, not at a client's
    // advertise: a writer made then is not yet matched when the client's
    // first message comes right after, and that message was lost (a paused
    // replay that did not pause: replay_view_test under load).
    for (const auto& [topic, info] : allowed_publish_) publish_writer(topic, *info);
  }

  /// The DDS writer of an --allow-publish topic (made once; the WebSocket thread after start).
  hx::RawWriter& publish_writer(const std::string& topic, const hx::TopicInfo& info) {
    auto& writer = publish_writers_[topic];
    if (!writer)
      writer = std::make_unique<hx::RawWriter>(observer_->participant(), topic, std::string(info.type_name),
                                               observer_->participant().writer_qos(std::string(info.qos_profile)));
    return *writer;
  }

  /// The node thread: discovery, samples, figures; until a stop is requested.
  void run() {
    node_->set_state(hx::NodeState::kRunning);
    int64_t next_figures_ns = hx::monotonic_ns() + 1'000'000'000;
    while (!node_->stop_requested()) {
      observer_->wait_for(std::chrono::milliseconds(20));
      apply_discovery();
      drain();
      if (hx::monotonic_ns() >= next_figures_ns) {
        next_figures_ns += 1'000'000'000;
        publish_figures();
      }
    }
    publish_figures();
  }

  /// Closes every connection (WebSocket thread).
  void close_all() {
    std::vector<ConnectionHdl> open;
    {
      std::lock_guard<std::mutex> lock(clients_mutex_);
      for (auto& [key, client] : clients_) open.push_back(client->hdl);
    }
    for (const ConnectionHdl& hdl : open) {  // without the lock: a failed close calls on_close at once
      websocketpp::lib::error_code ec;
      server_.close(hdl, websocketpp::close::status::going_away, "hx_bridge stops", ec);
    }
  }

  /// After the WebSocket thread has ended: DDS entities before the participant.
  void stop_dds() {
    publish_writers_.clear();
    observer_.reset();
  }

  /// Every 5 ms on the WebSocket thread: clients whose queue waits for room.
  void flush_all() {
    std::vector<std::shared_ptr<Client>> clients;
    {
      std::lock_guard<std::mutex> lock(clients_mutex_);
      for (auto& [key, client] : clients_) clients.push_back(client);
    }
    for (auto& client : clients) flush(*client);
  }

 private:
  // ---- node thread -------------------------------------------------------

  void apply_discovery() {
    for (const hx::EndpointInfo& e : observer_->writer_events()) {
      bridge::ChannelTable::Result r;
      {
        std::lock_guard<std::mutex> lock(channels_mutex_);
        r = e.alive ? channels_.add_writer(e.topic, e.type, e.guid) : channels_.remove_writer(e.guid);
      }
      switch (r.change) {
        case bridge::ChannelTable::Change::kAdvertised: advertise(r.channel, e); break;
        case bridge::ChannelTable::Change::kUnadvertised: unadvertise(r.channel); break;
        case bridge::ChannelTable::Change::kNoSchema:
          if (unadvertisable_.insert(e.topic).second)
            spdlog::warn("not advertised: {} ({}): hx has no IDL for that type", e.topic, e.type);
          break;
        case bridge::ChannelTable::Change::kTypeConflict:
          if (unadvertisable_.insert(e.topic + "|" + e.type).second)
            node_->report_error("a second type on " + e.topic + " (" + e.type + ") is not bridged");
          break;
        case bridge::ChannelTable::Change::kNone: break;
      }
    }
  }

  // One reader per channel, with its first writer's reliability and durability.
  void advertise(const bridge::Channel& channel, const hx::EndpointInfo& writer) {
    try {
      const hx::ObservedReader& reader =
          observer_->open(writer.topic, writer.type, writer.reliable, writer.transient_local);
      channel_of_reader_[reader.id] = channel.id;
    } catch (const std::exception& e) {
      node_->report_error("cannot read '" + writer.topic + "' (" + writer.type + "): " + e.what());
      return;
    }
    spdlog::info("advertising {} ({}) as channel {}", channel.topic, channel.schema_name, channel.id);
    asio::post(io_, [this, channel] {
      std::lock_guard<std::mutex> lock(clients_mutex_);
      for (auto& [key, client] : clients_) send_advertise(*client, {channel});
    });
  }

  void unadvertise(const bridge::Channel& channel) {
    spdlog::info("unadvertising {} (channel {}): its last writer is gone", channel.topic, channel.id);
    observer_->close(channel.topic);
    for (auto it = channel_of_reader_.begin(); it != channel_of_reader_.end();)
      it = it->second == channel.id ? channel_of_reader_.erase(it) : std::next(it);
    {
      std::lock_guard<std::mutex> lock(latched_mutex_);
      latched_.erase(channel.id);
    }
    asio::post(io_, [this, id = channel.id] {
      std::lock_guard<std::mutex> lock(clients_mutex_);
      for (auto& [key, client] : clients_) {
        {
          std::lock_guard<std::mutex> client_lock(client->mutex);
          auto& subs = client->subscriptions;
          subs.erase(std::remove_if(subs.begin(), subs.end(), [id](const ClientSubscription& s) { return s.channel_id == id; }),
                     subs.end());
        }
        if (client->advertised.erase(id)) send_text(*client, bridge::unadvertise_json({id}));
      }
    });
  }

  void drain() {
    observer_->take([this](const hx::ObservedReader& reader, const hx::ObservedSample& s) {
      const uint32_t channel_id = channel_of_reader_.at(reader.id);
      const auto receive_ns = static_cast<uint64_t>(s.receive_ns);
      if (reader.transient_local) {
        std::lock_guard<std::mutex> lock(latched_mutex_);
        auto& latched = latched_[channel_id];
        latched.first.assign(s.payload.bytes.begin(), s.payload.bytes.end());
        latched.second = receive_ns;
      }
      dispatch(channel_id, s.payload.bytes, receive_ns);
      return true;
    });
  }

  // Bounded work per sample and subscriber: a rate check and a copy into a
  // queue slot whose buffer is reused; a full queue drops its oldest message.
  void dispatch(uint32_t channel_id, const std::vector<uint8_t>& bytes, uint64_t receive_ns) {
    const int64_t now = hx::monotonic_ns();
    std::lock_guard<std::mutex> lock(clients_mutex_);
    for (auto& [key, client] : clients_) {
      bool queued = false;
      {
        std::lock_guard<std::mutex> client_lock(client->mutex);
        for (ClientSubscription& s : client->subscriptions) {
          if (s.channel_id != channel_id || !s.limiter.pass(now)) continue;
          bridge::frame_message_data(client->queue.push_slot(), s.id, receive_ns, bytes.data(), bytes.size());
          queued = true;
        }
      }
      if (queued && !client->flush_posted.exchange(true))
        asio::post(io_, [this, c = client] {
          c->flush_posted.store(false);
          flush(*c);
        });
    }
  }

  void publish_figures() {
    uint64_t dropped = 0;
    std::size_t clients = 0, subscriptions = 0;
    const int64_t now = hx::monotonic_ns();
    {
      std::lock_guard<std::mutex> lock(clients_mutex_);
      clients = clients_.size();
      for (auto& [key, client] : clients_) {
        uint64_t client_dropped = 0;
        {
          std::lock_guard<std::mutex> client_lock(client->mutex);
          client_dropped = client->queue.dropped();
          subscriptions += client->subscriptions.size();
        }
        dropped += client_dropped;
        // At most one line per client per 5 s.
        if (client_dropped > client->dropped_logged && now - client->last_drop_log_ns >= 5'000'000'000) {
          spdlog::warn("client {} ({}): {} messages dropped (slow client; {} in total)", client->number,
                       client->remote, client_dropped - client->dropped_logged, client_dropped);
          client->dropped_logged = client_dropped;
          client->last_drop_log_ns = now;
          asio::post(io_, [this, c = client, client_dropped] {
            send_text(*c, bridge::status_json(1, "hx bridge: " + std::to_string(client_dropped) +
                                                     " messages dropped for this client (it reads too slowly)",
                                              "hx.dropped"));
          });
        }
      }
    }
    dropped_metric_->set(dropped + dropped_closed_.load());
    clients_metric_->set(static_cast<double>(clients));
    subscriptions_metric_->set(static_cast<double>(subscriptions));
    sent_metric_->set(sent_.load());
    published_metric_->set(published_.load());
    rejected_metric_->set(rejected_.load());
    std::lock_guard<std::mutex> lock(channels_mutex_);
    channels_metric_->set(static_cast<double>(channels_.advertised().size()));
  }

  // ---- WebSocket thread ----------------------------------------------------

  std::shared_ptr<Client> client_of(const ConnectionHdl& hdl) {
    std::lock_guard<std::mutex> lock(clients_mutex_);
    const auto it = clients_.find(hdl);
    return it == clients_.end() ? nullptr : it->second;
  }

  bool on_validate(ConnectionHdl hdl) {
    websocketpp::lib::error_code ec;
    Server::connection_ptr con = server_.get_con_from_hdl(hdl, ec);
    if (ec) return false;
    for (const std::string& protocol : con->get_requested_subprotocols())
      if (protocol == bridge::kSubprotocol) {
        con->select_subprotocol(bridge::kSubprotocol, ec);
        return !ec;
      }
    spdlog::warn("refused a WebSocket client from {}: no subprotocol {}", con->get_remote_endpoint(), bridge::kSubprotocol);
    return false;
  }

  void on_open(ConnectionHdl hdl) {
    websocketpp::lib::error_code ec;
    Server::connection_ptr con = server_.get_con_from_hdl(hdl, ec);
    if (ec) return;
    auto client = std::make_shared<Client>(++client_count_, hdl, options_.queue_messages);
    client->remote = con->get_remote_endpoint();
    {
      std::lock_guard<std::mutex> lock(clients_mutex_);
      clients_[hdl] = client;
    }
    spdlog::info("client {} connected from {}", client->number, client->remote);
    bridge::ServerInfo info;
    info.name = "hx bridge (" + (node_ ? node_->name() : std::string("bridge")) + ")";
    if (!allowed_publish_.empty()) {
      info.capabilities.push_back("clientPublish");
      info.supported_encodings.push_back("cdr");
    }
    info.metadata = {{"hx.domain", std::to_string(node_ ? node_->options().domain.domain_id : 0)},
                     {"hx.maxRateHz", "subscriptions accept maxRateHz (docs/bridge.md)"}};
    info.session_id = std::to_string(session_id_);
    send_text(*client, bridge::server_info_json(info));
    std::vector<bridge::Channel> channels;
    {
      std::lock_guard<std::mutex> lock(channels_mutex_);
      channels = channels_.advertised();
    }
    send_advertise(*client, channels);
  }

  void on_close(ConnectionHdl hdl) {
    std::shared_ptr<Client> client;
    {
      std::lock_guard<std::mutex> lock(clients_mutex_);
      const auto it = clients_.find(hdl);
      if (it == clients_.end()) return;
      client = it->second;
      clients_.erase(it);
    }
    std::lock_guard<std::mutex> lock(client->mutex);
    dropped_closed_ += client->queue.dropped();
    spdlog::info("client {} ({}) disconnected: {} messages dropped", client->number, client->remote,
                 client->queue.dropped());
  }

  void send_text(Client& client, const std::string& text) {
    websocketpp::lib::error_code ec;
    server_.send(client.hdl, text, websocketpp::frame::opcode::text, ec);
  }

  // Advertises the channels the client does not know yet (an empty list
  // still sends one advertise: the spec wants one on every connection).
  void send_advertise(Client& client, const std::vector<bridge::Channel>& channels) {
    std::vector<bridge::Channel> fresh;
    for (const bridge::Channel& c : channels)
      if (client.advertised.insert(c.id).second) fresh.push_back(c);
    if (!fresh.empty() || channels.empty()) send_text(client, bridge::advertise_json(fresh));
  }

  void flush(Client& client) {
    websocketpp::lib::error_code ec;
    Server::connection_ptr con = server_.get_con_from_hdl(client.hdl, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    while (con->get_buffered_amount() < kMaxBufferedBytes) {
      {
        std::lock_guard<std::mutex> lock(client.mutex);
        if (!client.queue.pop(client.out)) return;
      }
      if (con->send(client.out.data(), client.out.size(), websocketpp::frame::opcode::binary)) return;
      sent_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  void on_message(ConnectionHdl hdl, Server::message_ptr msg) {
    std::shared_ptr<Client> client = client_of(hdl);
    if (!client) return;
    if (msg->get_opcode() == websocketpp::frame::opcode::binary) {
      on_client_data(*client, msg->get_payload());
      return;
    }
    const bridge::ClientMessage m = bridge::parse_client_message(msg->get_payload());
    if (!m.error.empty()) {
      send_text(*client, bridge::status_json(2, "hx bridge: " + m.error));
      return;
    }
    switch (m.op) {
      case bridge::ClientMessage::Op::kSubscribe: subscribe(*client, m.subscriptions); break;
      case bridge::ClientMessage::Op::kUnsubscribe: {
        std::lock_guard<std::mutex> lock(client->mutex);
        auto& subs = client->subscriptions;
        for (uint32_t id : m.ids)
          subs.erase(std::remove_if(subs.begin(), subs.end(), [id](const ClientSubscription& s) { return s.id == id; }),
                     subs.end());
        break;
      }
      case bridge::ClientMessage::Op::kAdvertise: client_advertise(*client, m.channels); break;
      case bridge::ClientMessage::Op::kUnadvertise:
        for (uint32_t id : m.ids) client->publications.erase(id);
        break;
      case bridge::ClientMessage::Op::kOther:
        send_text(*client, bridge::status_json(1, "hx bridge: operation '" + m.op_name + "' is not supported"));
        break;
    }
  }

  void subscribe(Client& client, const std::vector<bridge::Subscription>& subscriptions) {
    for (const bridge::Subscription& s : subscriptions) {
      std::string topic;
      {
        std::lock_guard<std::mutex> lock(channels_mutex_);
        if (const bridge::Channel* c = channels_.find(s.channel_id)) topic = c->topic;
      }
      if (topic.empty()) {
        send_text(client, bridge::status_json(2, "hx bridge: subscribe: no channel " + std::to_string(s.channel_id)));
        continue;
      }
      double rate = s.max_rate_hz;
      if (rate <= 0.0)
        if (const auto it = default_rates_.find(topic); it != default_rates_.end()) rate = it->second;
      std::lock_guard<std::mutex> lock(client.mutex);
      bool taken = false;
      for (const ClientSubscription& existing : client.subscriptions) taken |= existing.id == s.id;
      if (taken) {
        send_text(client, bridge::status_json(2, "hx bridge: subscribe: subscription id " + std::to_string(s.id) + " is in use"));
        continue;
      }
      client.subscriptions.push_back({s.id, s.channel_id, bridge::RateLimiter(rate)});
      spdlog::info("client {} subscribed to {} (subscription {}{})", client.number, topic, s.id,
                   rate > 0 ? ", at most " + std::to_string(rate) + " Hz" : "");
      // A latched topic's last sample, so that a late subscriber sees it.
      std::lock_guard<std::mutex> latched_lock(latched_mutex_);
      if (const auto it = latched_.find(s.channel_id); it != latched_.end())
        bridge::frame_message_data(client.queue.push_slot(), s.id, it->second.second, it->second.first.data(),
                                   it->second.first.size());
    }
    flush(client);
  }

  void client_advertise(Client& client, const std::vector<bridge::ClientChannel>& channels) {
    for (const bridge::ClientChannel& c : channels) {
      const auto allowed = allowed_publish_.find(c.topic);
      std::string refusal;
      if (allowed == allowed_publish_.end())
        refusal = "publishing " + c.topic + " is not allowed (hx_bridge --allow-publish)";
      else if (c.encoding != "cdr")
        refusal = c.topic + ": encoding must be cdr, not '" + c.encoding + "'";
      else if (c.schema_name != hx::recorder::schema_name_of(std::string(allowed->second->type_name)))
        refusal = c.topic + ": schemaName must be " + std::string(allowed->second->type_name) + ", not '" +
                  c.schema_name + "'";
      if (!refusal.empty()) {
        rejected_.fetch_add(1);
        send_text(client, bridge::status_json(2, "hx bridge: " + refusal));
        continue;
      }
      if (!publish_writers_.count(c.topic)) {
        try {
          publish_writer(c.topic, *allowed->second);
        } catch (const std::exception& e) {
          rejected_.fetch_add(1);
          send_text(client, bridge::status_json(2, std::string("hx bridge: cannot write ") + c.topic + ": " + e.what()));
          continue;
        }
      }
      client.publications[c.id] = {c.topic, c.schema_name};
      spdlog::info("client {} publishes {} (client channel {})", client.number, c.topic, c.id);
    }
  }

  void on_client_data(Client& client, const std::string& payload) {
    const auto data = bridge::parse_client_data(reinterpret_cast<const uint8_t*>(payload.data()), payload.size());
    auto reject = [&](const std::string& why) {
      rejected_.fetch_add(1);
      send_text(client, bridge::status_json(2, "hx bridge: " + why, "hx.publish"));
    };
    if (!data) return reject("a binary message must be Client Message Data (opcode 0x01, channel id u32)");
    const auto it = client.publications.find(data->channel_id);
    if (it == client.publications.end())
      return reject("client channel " + std::to_string(data->channel_id) + " is not advertised");
    try {
      idl_types_->decode(it->second.schema_name, data->payload, data->payload_size);
    } catch (const std::exception& e) {
      return reject(it->second.topic + ": the payload is not a " + it->second.schema_name + " (" + e.what() + ")");
    }
    publish_sample_.bytes.assign(data->payload, data->payload + data->payload_size);
    if (!publish_writers_.at(it->second.topic)->write(publish_sample_))
      return reject(it->second.topic + ": the DDS write failed");
    published_.fetch_add(1);
  }

  void on_http(ConnectionHdl hdl) {
    websocketpp::lib::error_code ec;
    Server::connection_ptr con = server_.get_con_from_hdl(hdl, ec);
    if (ec) return;
    const auto path = bridge::resolve_static_path(options_.web_root, con->get_resource());
    std::ifstream in;
    if (path && con->get_request().get_method() == "GET") in.open(*path, std::ios::binary);
    std::error_code fs_ec;
    if (!path || !in || !std::filesystem::is_regular_file(*path, fs_ec)) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->append_header("Content-Type", "text/plain; charset=utf-8");
      con->set_body("404 not found\n");
      return;
    }
    std::stringstream body;
    body << in.rdbuf();
    con->set_status(websocketpp::http::status_code::ok);
    con->append_header("Content-Type", bridge::content_type_of(*path));
    con->append_header("Cache-Control", "no-cache");
    con->set_body(body.str());
  }

  struct HdlLess {
    bool operator()(const ConnectionHdl& a, const ConnectionHdl& b) const { return a.owner_before(b); }
  };

  const BridgeOptions& options_;
  Server& server_;
  asio::io_context& io_;
  hx::NodeRuntime* node_ = nullptr;
  std::map<std::string, double> default_rates_;
  std::map<std::string, const hx::TopicInfo*> allowed_publish_;
  std::unique_ptr<hx::IdlTypes> idl_types_;
  const int64_t session_id_ = hx::realtime_ns();

  std::unique_ptr<hx::Observer> observer_;
  std::map<uint32_t, uint32_t> channel_of_reader_;         // ObservedReader::id -> channel id; node thread
  std::set<std::string> unadvertisable_;                   // node thread
  std::map<std::string, std::unique_ptr<hx::RawWriter>> publish_writers_;  // WebSocket thread
  hx::RawSample publish_sample_;

  std::mutex channels_mutex_;
  bridge::ChannelTable channels_;
  std::mutex latched_mutex_;
  std::map<uint32_t, std::pair<std::vector<uint8_t>, uint64_t>> latched_;
  std::mutex clients_mutex_;  // taken before a client's mutex
  std::map<ConnectionHdl, std::shared_ptr<Client>, HdlLess> clients_;
  uint64_t client_count_ = 0;

  std::atomic<uint64_t> sent_{0}, published_{0}, rejected_{0}, dropped_closed_{0};
  // ComponentStatus figures, copied each second (made in start_dds).
  hx::Gauge* clients_metric_ = nullptr;
  hx::Gauge* channels_metric_ = nullptr;
  hx::Gauge* subscriptions_metric_ = nullptr;
  hx::Counter* sent_metric_ = nullptr;
  hx::Counter* dropped_metric_ = nullptr;
  hx::Counter* published_metric_ = nullptr;
  hx::Counter* rejected_metric_ = nullptr;
};

void schedule_flush(asio::steady_timer& timer, Bridge& bridge) {
  timer.expires_after(std::chrono::milliseconds(5));
  timer.async_wait([&timer, &bridge](const asio::error_code& ec) {
    if (ec) return;
    bridge.flush_all();
    schedule_flush(timer, bridge);
  });
}

void add_bridge_options(hx::CommandLine& app, BridgeOptions& o) {
  app.add_option("--address", o.address, "Address to listen on (0.0.0.0: every interface)")->capture_default_str();
  app.add_option("--port", o.port, "TCP port of the WebSocket server and the web page")->capture_default_str();
  app.add_option("--max-rate", o.max_rates,
                 "TOPIC=HZ: the most messages per second a subscription of TOPIC gets when the client asks for "
                 "no maxRateHz of its own (repeatable)");
  app.add_option("--allow-publish", o.allow_publish,
                 "TOPIC[,TOPIC]: topics clients may publish (clientPublish; cdr payloads checked against the "
                 "topic's hx type). Default: none, read-only");
  app.add_option("--queue", o.queue_messages,
                 "Messages queued per client before the oldest are dropped (a slow client's backlog)")
      ->capture_default_str()
      ->range(std::size_t{1}, std::size_t{1} << 20);
  app.add_option("--web-root", o.web_root,
                 "Directory served over HTTP on the same port (GET / is index.html; default: $HX_WEB_ROOT, else "
                 "<exe>/../share/hx/web when present: the installed page, or the repository's web/ from build/bin)");
}

/// The WebSocket server listening on --address:--port, before DDS starts.
void listen(Server& server, const BridgeOptions& o) {
  asio::error_code ec;
  const asio::ip::address address = asio::ip::make_address(o.address, ec);
  if (ec) throw std::invalid_argument("--address: '" + o.address + "' is not an IP address");
  server.listen(asio::ip::tcp::endpoint(address, o.port), ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + o.address + ":" + std::to_string(o.port) + ": " + ec.message() +
                             (ec == asio::error::address_in_use ? " (another server has port " + std::to_string(o.port) +
                                                                      "; choose another with --port)"
                                                                : ""));
  server.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept on port " + std::to_string(o.port) + ": " + ec.message());
}

/// In a secure lab, the identity must be granted its status and the
/// --allow-publish topics: said before DDS starts, naming the role, rather
/// than Fast DDS refusing a writer later (the status at start, a client's
/// topic at its advertise).
void check_grants(const hx::NodeOptions& node_options, const BridgeOptions& o) {
  std::vector<std::string> topics = split_commas(o.allow_publish);
  topics.insert(topics.begin(), std::string(hx::topics::kStatus.name));
  const std::string identity = hx::security::identity_for(node_options.name, false);
  if (const std::string why = hx::security::refusal(identity, topics, true); !why.empty())
    throw hx::ConfigError(why + ". Run it with an identity whose role grants them (--identity operator for " +
                          "--allow-publish hx/replay/control: hx security add DIR operator --role operator)");
}

/// Serves until SIGINT, SIGTERM or --duration; then closes every connection.
int serve(const hx::NodeOptions& node_options, const BridgeOptions& o) {
  for (const std::string& text : o.max_rates) bridge::parse_max_rate(text);  // a bad one exits before DDS starts
  check_grants(node_options, o);
  asio::io_context io;
  Server server;
  server.clear_access_channels(websocketpp::log::alevel::all);
  server.clear_error_channels(websocketpp::log::elevel::all);
  server.init_asio(&io);
  server.set_reuse_addr(true);
  Bridge bridge(o, server, io);
  listen(server, o);
  hx::NodeRuntime node(node_options);
  bridge.start_dds(node);
  asio::steady_timer flush_timer(io);
  schedule_flush(flush_timer, bridge);
  std::thread websocket_thread([&io] { io.run(); });
  spdlog::info("serving ws://{}:{} (foxglove.websocket.v1){}{}", o.address, o.port,
               o.web_root.empty() ? "" : ", http://" + o.address + ":" + std::to_string(o.port) + "/ from " + o.web_root,
               o.allow_publish.empty() ? ", read-only" : "");
  bridge.run();
  node.set_state(hx::NodeState::kStopping);
  asio::post(io, [&] {
    flush_timer.cancel();
    asio::error_code stop_ec;
    server.stop_listening(stop_ec);
    bridge.close_all();
  });
  // Closing handshakes get a moment; then the loop ends whatever is left.
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (!io.stopped() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  io.stop();
  websocket_thread.join();
  bridge.stop_dds();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  hx::CommandLine app{
      "hx_bridge: the live DDS domain as a Foxglove WebSocket server (foxglove.websocket.v1): every topic as a "
      "cdr channel with its omgidl schema; in Foxglove: Open connection -> Foxglove WebSocket -> "
      "ws://127.0.0.1:8765 (docs/bridge.md)"};
  hx::NodeOptions node_options;
  node_options.name = "bridge";
  node_options.priority = 0;  // a viewer's server: never ahead of the loops
  BridgeOptions o;
  hx::add_node_options(app, node_options);
  add_bridge_options(app, o);
  if (const std::optional<int> exit_code = app.parse(argc, argv)) return *exit_code;
  if (o.web_root.empty()) o.web_root = bridge::default_web_root(hx::share_directory());
  hx::run_node_main("hx_bridge", [&] { return serve(node_options, o); });
}
