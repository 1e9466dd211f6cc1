// hx bridge's DDS-free parts (docs/bridge.md): the per-subscription rate
// limiter, the drop-oldest queue, the Message Data frame, the JSON messages
// the server builds and the client messages it accepts, the channel table,
// and the static-file paths.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <random>
#include <string>

#include "hx/bridge/channel_table.h"
#include "hx/bridge/drop_oldest_queue.h"
#include "hx/bridge/protocol.h"
#include "hx/bridge/rate_limiter.h"
#include "hx/bridge/static_files.h"

namespace hx::bridge {
namespace {

using nlohmann::json;
constexpr int64_t kMs = 1'000'000;

int passed_over(RateLimiter& limiter, int64_t start_ns, int64_t period_ns, int samples) {
  int passed = 0;
  for (int i = 0; i < samples; ++i) passed += limiter.pass(start_ns + i * period_ns);
  return passed;
}

TEST(RateLimiter, WithoutARateEverySamplePasses) {
  RateLimiter limiter;
  EXPECT_EQ(passed_over(limiter, 0, kMs, 1000), 1000);
}

TEST(RateLimiter, OneKilohertzTo60HzGives60PerSecondNot58) {
  RateLimiter limiter(60.0);
  // 10 s at exactly 1 kHz: 600 (+1 for the first sample), not 10 * 1000 / 17 = 588.
  const int passed = passed_over(limiter, 5 * kMs, kMs, 10'000);
  EXPECT_NEAR(passed, 600, 1);
}

TEST(RateLimiter, JitteredInputStillGivesTheRequestedRate) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> jitter(-400'000, 400'000);  // +-0.4 ms around 1 ms
  RateLimiter limiter(60.0);
  int passed = 0;
  for (int i = 0; i < 20'000; ++i) passed += limiter.pass(i * kMs + jitter(rng));
  EXPECT_NEAR(passed, 1200, 2);  // 20 s at 60 Hz
}

TEST(RateLimiter, SlowerInputPassesWhole) {
  RateLimiter limiter(60.0);
  EXPECT_EQ(passed_over(limiter, 0, 50 * kMs, 100), 100);  // 20 Hz < 60 Hz
}

TEST(RateLimiter, AGapDoesNotCauseABurst) {
  RateLimiter limiter(10.0);
  EXPECT_TRUE(limiter.pass(0));
  EXPECT_TRUE(limiter.pass(1000 * kMs));   // after 1 s of silence
  EXPECT_FALSE(limiter.pass(1001 * kMs));  // not the 9 "missed" ones
  EXPECT_FALSE(limiter.pass(1099 * kMs));
  EXPECT_TRUE(limiter.pass(1100 * kMs));
}

TEST(DropOldestQueue, KeepsTheNewestAndCountsTheDropped) {
  DropOldestQueue<int> q(3);
  for (int i = 1; i <= 5; ++i) q.push_slot() = i;
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.pushed(), 5u);
  int out = 0;
  for (int expected : {3, 4, 5}) {
    ASSERT_TRUE(q.pop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(q.pop(out));
  q.push_slot() = 6;
  ASSERT_TRUE(q.pop(out));
  EXPECT_EQ(out, 6);
  EXPECT_EQ(q.dropped(), 2u);
}

TEST(DropOldestQueue, BuffersCirculateWithoutReallocation) {
  DropOldestQueue<std::string> q(2);
  std::string out;
  for (int i = 0; i < 4; ++i) {
    q.push_slot().assign(1000, 'a');
    q.pop(out);
  }
  std::string& slot = q.push_slot();
  slot.assign(500, 'b');  // the slot holds a buffer of 1000 from a previous swap
  EXPECT_GE(slot.capacity(), 1000u);
}

TEST(DropOldestQueue, ZeroCapacityIsRefused) { EXPECT_THROW(DropOldestQueue<int>(0), std::invalid_argument); }

TEST(Protocol, MessageDataFrameIsOpcodeIdTimeLittleEndianThenPayload) {
  std::string frame = "old";
  const uint8_t payload[] = {0x00, 0x01, 0x00, 0x00, 0xaa};
  frame_message_data(frame, 0x04030201u, 0x0807060504030201ull, payload, sizeof(payload));
  const std::string expected("\x01\x01\x02\x03\x04\x01\x02\x03\x04\x05\x06\x07\x08\x00\x01\x00\x00\xaa", 18);
  EXPECT_EQ(frame, expected);
  EXPECT_EQ(frame.size(), kMessageDataHeaderBytes + sizeof(payload));
}

TEST(Protocol, AdvertiseCarriesCdrAndTheOmgidlSchema) {
  const auto channel = make_channel(3, "hx/cable/a/state", "hx::CableState");
  ASSERT_TRUE(channel);
  const json j = json::parse(advertise_json({*channel}));
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 1u);
  const json& c = j["channels"][0];
  EXPECT_EQ(c["id"], 3);
  EXPECT_EQ(c["topic"], "hx/cable/a/state");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaEncoding"], "omgidl");
  EXPECT_EQ(c["schemaName"], "hx::CableState");
  EXPECT_NE(c["schema"].get<std::string>().find("struct CableState"), std::string::npos);
  EXPECT_EQ(c["schema"].get<std::string>().find("#include"), std::string::npos);
  EXPECT_FALSE(make_channel(1, "hx/bench/x", "other::Unknown"));
}

TEST(Protocol, ServerInfoStatusAndUnadvertise) {
  ServerInfo info;
  info.name = "hx bridge";
  const json plain = json::parse(server_info_json(info));
  EXPECT_EQ(plain["op"], "serverInfo");
  EXPECT_TRUE(plain["capabilities"].empty());
  EXPECT_FALSE(plain.contains("supportedEncodings"));
  info.capabilities = {"clientPublish"};
  info.supported_encodings = {"cdr"};
  info.session_id = "42";
  const json publish = json::parse(server_info_json(info));
  EXPECT_EQ(publish["capabilities"][0], "clientPublish");
  EXPECT_EQ(publish["supportedEncodings"][0], "cdr");
  EXPECT_EQ(publish["sessionId"], "42");
  EXPECT_EQ(json::parse(unadvertise_json({1, 2})), json::parse(R"({"op":"unadvertise","channelIds":[1,2]})"));
  const json status = json::parse(status_json(2, "bad", "x"));
  EXPECT_EQ(status["level"], 2);
  EXPECT_EQ(status["message"], "bad");
  EXPECT_EQ(status["id"], "x");
}

TEST(Protocol, SubscribeWithAndWithoutMaxRateHz) {
  const ClientMessage m = parse_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3,"maxRateHz":60},{"id":2,"channelId":4}]})");
  ASSERT_TRUE(m.error.empty()) << m.error;
  ASSERT_EQ(m.op, ClientMessage::Op::kSubscribe);
  ASSERT_EQ(m.subscriptions.size(), 2u);
  EXPECT_EQ(m.subscriptions[0].id, 1u);
  EXPECT_EQ(m.subscriptions[0].channel_id, 3u);
  EXPECT_DOUBLE_EQ(m.subscriptions[0].max_rate_hz, 60.0);
  EXPECT_DOUBLE_EQ(m.subscriptions[1].max_rate_hz, 0.0);
}

TEST(Protocol, BadClientMessagesAreNamed) {
  EXPECT_EQ(parse_client_message("not json").error, "not a JSON object");
  EXPECT_NE(parse_client_message(R"({"op":"subscribe"})").error, "");
  EXPECT_NE(parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":3}]})").error, "");
  EXPECT_NE(parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3,"maxRateHz":0}]})").error,
            "");
  EXPECT_NE(parse_client_message(R"({"op":"unsubscribe","subscriptionIds":["a"]})").error, "");
  EXPECT_NE(parse_client_message(R"({"op":"advertise","channels":[{"id":1,"topic":"t"}]})").error, "");
  EXPECT_EQ(parse_client_message(R"({"op":"getParameters"})").op, ClientMessage::Op::kOther);
}

TEST(Protocol, UnsubscribeAdvertiseAndUnadvertise) {
  EXPECT_EQ(parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[4,5]})").ids, (std::vector<uint32_t>{4, 5}));
  const ClientMessage a = parse_client_message(
      R"({"op":"advertise","channels":[{"id":7,"topic":"hx/replay/control","encoding":"cdr","schemaName":"hx::ReplayControl"}]})");
  ASSERT_TRUE(a.error.empty()) << a.error;
  ASSERT_EQ(a.channels.size(), 1u);
  EXPECT_EQ(a.channels[0].id, 7u);
  EXPECT_EQ(a.channels[0].schema_name, "hx::ReplayControl");
  const ClientMessage u = parse_client_message(R"({"op":"unadvertise","channelIds":[7]})");
  EXPECT_EQ(u.op, ClientMessage::Op::kUnadvertise);
  EXPECT_EQ(u.ids, std::vector<uint32_t>{7});
}

TEST(Protocol, ClientDataFrame) {
  const uint8_t frame[] = {0x01, 0x07, 0x00, 0x00, 0x00, 0xde, 0xad};
  const auto d = parse_client_data(frame, sizeof(frame));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->channel_id, 7u);
  EXPECT_EQ(d->payload_size, 2u);
  EXPECT_EQ(d->payload[0], 0xde);
  EXPECT_FALSE(parse_client_data(frame, 4));
  const uint8_t other[] = {0x02, 0, 0, 0, 0};
  EXPECT_FALSE(parse_client_data(other, sizeof(other)));
}

TEST(Protocol, MaxRateOption) {
  EXPECT_EQ(parse_max_rate("hx/cable/a/state=60"), (std::pair<std::string, double>{"hx/cable/a/state", 60.0}));
  EXPECT_THROW(parse_max_rate("hx/cable/a/state"), std::invalid_argument);
  EXPECT_THROW(parse_max_rate("hx/cable/a/state=0"), std::invalid_argument);
  EXPECT_THROW(parse_max_rate("hx/cable/a/state=fast"), std::invalid_argument);
  EXPECT_THROW(parse_max_rate("=60"), std::invalid_argument);
}

TEST(ChannelTable, AdvertisedWithTheFirstWriterUnadvertisedAfterTheLast) {
  ChannelTable table;
  const auto a = table.add_writer("hx/cable/a/state", "hx::CableState", "w1");
  ASSERT_EQ(a.change, ChannelTable::Change::kAdvertised);
  EXPECT_EQ(table.add_writer("hx/cable/a/state", "hx::CableState", "w2").change, ChannelTable::Change::kNone);
  EXPECT_EQ(table.advertised().size(), 1u);
  EXPECT_EQ(table.remove_writer("w1").change, ChannelTable::Change::kNone);
  const auto gone = table.remove_writer("w2");
  EXPECT_EQ(gone.change, ChannelTable::Change::kUnadvertised);
  EXPECT_EQ(gone.channel.id, a.channel.id);
  EXPECT_TRUE(table.advertised().empty());
  EXPECT_EQ(table.find(a.channel.id), nullptr);
  // Back with the same type: the same id.
  const auto again = table.add_writer("hx/cable/a/state", "hx::CableState", "w3");
  EXPECT_EQ(again.change, ChannelTable::Change::kAdvertised);
  EXPECT_EQ(again.channel.id, a.channel.id);
  // Another topic: another id; a second type while the first has writers: refused.
  EXPECT_NE(table.add_writer("hx/cable/a/effector", "hx::EffectorState", "w4").channel.id, a.channel.id);
  EXPECT_EQ(table.add_writer("hx/cable/a/state", "hx::EffectorState", "w5").change, ChannelTable::Change::kTypeConflict);
  EXPECT_EQ(table.add_writer("hx/x", "not::Hx", "w6").change, ChannelTable::Change::kNoSchema);
  EXPECT_EQ(table.remove_writer("unknown").change, ChannelTable::Change::kNone);
}

TEST(StaticFiles, PathsStayUnderTheRoot) {
  EXPECT_EQ(resolve_static_path("/w", "/"), "/w/index.html");
  EXPECT_EQ(resolve_static_path("/w/", "/app.js?v=1"), "/w/app.js");
  EXPECT_EQ(resolve_static_path("/w", "/lib/three.module.js"), "/w/lib/three.module.js");
  EXPECT_EQ(resolve_static_path("/w", "/a%20b.css"), "/w/a b.css");
  EXPECT_EQ(resolve_static_path("/w", "/docs/"), "/w/docs/index.html");
  for (const char* bad : {"/../etc/passwd", "/a/../../x", "/%2e%2e/etc/passwd", "/.git/config", "/a\\b", "/%00",
                          "/%zz", "relative", ""})
    EXPECT_FALSE(resolve_static_path("/w", bad)) << bad;
  EXPECT_FALSE(resolve_static_path("", "/"));
}

TEST(StaticFiles, ContentTypes) {
  EXPECT_EQ(content_type_of("/w/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type_of("/w/app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_of("/w/style.css"), "text/css; charset=utf-8");
  EXPECT_EQ(content_type_of("/w/blob"), "application/octet-stream");
}

}  // namespace
}  // namespace hx::bridge
