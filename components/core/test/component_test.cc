// The component base (hx/core/component.h), in one process over real DDS:
// inputs call their handlers in order and one at a time per strand, timers
// fire once at (never before) their deadline and can be re-armed or
// cancelled, watchdogs fire once per silence and re-arm when fed, nothing
// runs after shutdown(), every port is recorded and checked against its
// role, and the topic registry agrees with the types.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <chrono>
#include <thread>
#include <vector>
#include <random>

#include "hx/core/component.h"
#include "hx/core/topics.h"

namespace hx {
namespace {

constexpr int64_t kMs = 1'000'000;

NodeOptions options(int domain) {
  NodeOptions o;
  o.name = "component_test";
  o.domain.domain_id = domain;
  o.log_level = "warn";
  return o;
}

bool wait_until(const std::function<bool()>& condition, double seconds = 5.0) {
  const int64_t end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
  while (monotonic_ns() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return condition();
}

/// Two inputs on one strand, a timer and a watchdog.
class Probe : public Component {
 public:
  explicit Probe(NodeRuntime& node)
      : Component(node),
        deadline_timer(timer([this](int64_t now) { timer_fired_ns.push_back(now); })),
        state_watchdog(watchdog("state", 20 * kMs, [this](int64_t now) { watchdog_fired_ns.push_back(now); })) {
    reliable.emplace(node.participant().reader_qos("control_slow"));
    reliable->history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
    InputOptions in_order;
    in_order.qos = reliable;
    state_in = &input(topics::kCableState, [this](const CableState& s, const Received& r) { on_sample(s.header().seq(), r); },
                      in_order);
    command_in = &input(topics::kCableCommand,
                        [this](const CableCommand& c, const Received& r) { on_sample(1'000'000 + c.header().seq(), r); },
                        in_order);
  }
  void on_sample(uint64_t id, const Received& r) {
    if (inside.exchange(true)) overlapped = true;  // another handler of this strand is running
    seen.push_back(id);
    last_receive_ns = r.receive_ns;
    state_watchdog.feed(r.receive_ns);
    std::this_thread::sleep_for(std::chrono::microseconds(50));  // widen the window for an overlap
    inside = false;
  }

  std::optional<eprosima::fastdds::dds::DataReaderQos> reliable;
  Input<CableStatePubSubType>* state_in = nullptr;
  Input<CableCommandPubSubType>* command_in = nullptr;
  Timer& deadline_timer;
  Watchdog& state_watchdog;
  std::vector<uint64_t> seen;           // guarded by the strand
  std::vector<int64_t> timer_fired_ns;  // guarded by the strand
  std::vector<int64_t> watchdog_fired_ns;
  std::atomic<bool> inside{false}, overlapped{false};
  int64_t last_receive_ns = 0;
};

/// A writer of the same topics in another participant (another "process").
struct Sender {
  explicit Sender(int domain)
      : participant(ParticipantOptions{domain, "", "hx_loopback", "sender"}),
        state_out(participant, "hx/cable/a/state", reliable_keep_all(participant), "sender"),
        command_out(participant, "hx/cable/a/command", reliable_keep_all(participant), "sender") {}
  static eprosima::fastdds::dds::DataWriterQos reliable_keep_all(Participant& p) {
    auto qos = p.writer_qos("control_slow");
    qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
    return qos;
  }
  Participant participant;
  Writer<CableStatePubSubType> state_out;
  Writer<CableCommandPubSubType> command_out;
};

TEST(Component, InputsCallTheirHandlersInOrderOneAtATimePerStrand) {
  NodeRuntime node(options(42));
  Probe probe(node);
  Sender sender(42);
  ASSERT_TRUE(wait_until([&] {
    return sender.state_out.matched_readers() > 0 && sender.command_out.matched_readers() > 0 &&
           probe.state_in->matched_writers() > 0 && probe.command_in->matched_writers() > 0;
  }));
  CableState state;
  CableCommand command;
  for (int k = 0; k < 200; ++k) {  // both topics at once: two middleware threads deliver
    sender.state_out.write(state);
    sender.command_out.write(command);
  }
  ASSERT_TRUE(wait_until([&] { return probe.state_in->received() == 200 && probe.command_in->received() == 200; }));
  probe.shutdown();
  EXPECT_FALSE(probe.overlapped.load());
  ASSERT_EQ(probe.seen.size(), 400u);
  uint64_t last_state = 0, last_command = 1'000'000;
  for (uint64_t id : probe.seen) {
    if (id < 1'000'000) {
      EXPECT_EQ(id, last_state + 1);
      last_state = id;
    } else {
      EXPECT_EQ(id, last_command + 1);
      last_command = id;
    }
  }
}

TEST(Component, NothingRunsAfterShutdown) {
  NodeRuntime node(options(43));
  Probe probe(node);
  Sender sender(43);
  ASSERT_TRUE(wait_until([&] { return sender.state_out.matched_readers() > 0 && probe.state_in->matched_writers() > 0; }));
  CableState state;
  sender.state_out.write(state);
  ASSERT_TRUE(wait_until([&] { return probe.state_in->received() == 1; }));
  probe.deadline_timer.arm(monotonic_ns() + 30 * kMs);
  probe.shutdown();
  for (int k = 0; k < 20; ++k) sender.state_out.write(state);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(probe.seen.size(), 1u);
  EXPECT_TRUE(probe.timer_fired_ns.empty());
}

TEST(Component, TimerFiresOnceNeverBeforeItsDeadlineAndCanBeRearmedOrCancelled) {
  NodeRuntime node(options(44));
  Probe probe(node);
  Strand& strand = probe.default_strand();
  int64_t first_deadline = 0;
  {
    std::lock_guard<std::mutex> lock(strand.mutex());
    first_deadline = monotonic_ns() + 5 * kMs;
    probe.deadline_timer.arm(first_deadline);
  }
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> lock(strand.mutex());
    return !probe.timer_fired_ns.empty();
  }));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  {
    std::lock_guard<std::mutex> lock(strand.mutex());
    ASSERT_EQ(probe.timer_fired_ns.size(), 1u);
    EXPECT_GE(probe.timer_fired_ns[0], first_deadline);
    EXPECT_FALSE(probe.deadline_timer.armed());
    // Re-armed later before it fires: it fires once, at the later deadline.
    probe.deadline_timer.arm(monotonic_ns() + 5 * kMs);
    first_deadline = monotonic_ns() + 15 * kMs;
    probe.deadline_timer.arm(first_deadline);
  }
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> lock(strand.mutex());
    return probe.timer_fired_ns.size() >= 2;
  }));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  {
    std::lock_guard<std::mutex> lock(strand.mutex());
    ASSERT_EQ(probe.timer_fired_ns.size(), 2u);
    EXPECT_GE(probe.timer_fired_ns[1], first_deadline);
    probe.deadline_timer.arm(monotonic_ns() + 5 * kMs);
    probe.deadline_timer.cancel();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  std::lock_guard<std::mutex> lock(strand.mutex());
  EXPECT_EQ(probe.timer_fired_ns.size(), 2u);
}

TEST(Component, WatchdogFiresOncePerSilenceAndRearmsWhenFed) {
  NodeRuntime node(options(45));
  Probe probe(node);
  Strand& strand = probe.default_strand();
  std::this_thread::sleep_for(std::chrono::milliseconds(40));  // never fed: never fires
  EXPECT_EQ(probe.state_watchdog.timeouts(), 0u);
  int64_t fed_ns = 0;
  {
    std::lock_guard<std::mutex> lock(strand.mutex());
    fed_ns = monotonic_ns();
    probe.state_watchdog.feed(fed_ns);
  }
  ASSERT_TRUE(wait_until([&] { return probe.state_watchdog.timeouts() == 1; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(60));  // still silent: no second expiry
  EXPECT_EQ(probe.state_watchdog.timeouts(), 1u);
  EXPECT_TRUE(probe.state_watchdog.expired());
  {
    std::lock_guard<std::mutex> lock(strand.mutex());
    ASSERT_EQ(probe.watchdog_fired_ns.size(), 1u);
    EXPECT_GE(probe.watchdog_fired_ns[0] - fed_ns, 20 * kMs);
    probe.state_watchdog.feed(monotonic_ns());
    EXPECT_FALSE(probe.state_watchdog.expired());
  }
  ASSERT_TRUE(wait_until([&] { return probe.state_watchdog.timeouts() == 2; }));
}

TEST(Component, RecordsEveryDeclaredPortAfterItsStatus) {
  NodeRuntime node(options(46));
  Probe probe(node);
  const std::vector<DeclaredPort>& ports = probe.ports();
  ASSERT_EQ(ports.size(), 3u);
  EXPECT_EQ(ports[0].topic, "hx/diagnostics/status");
  EXPECT_TRUE(ports[0].writes);
  EXPECT_EQ(ports[1].topic, "hx/cable/a/state");
  EXPECT_FALSE(ports[1].writes);
  EXPECT_EQ(ports[2].topic, "hx/cable/a/command");
  EXPECT_FALSE(ports[2].writes);
}

TEST(Component, PortsItsRoleDoesNotGrantAreNamedAndRefused) {
  const std::vector<DeclaredPort> gateway = {
      {"hx/diagnostics/status", true}, {"hx/cable/a/state", true}, {"hx/cable/a/command", false}};
  EXPECT_TRUE(ungranted_ports("cable_gateway", gateway).empty());
  EXPECT_NO_THROW(check_ports_granted("cable_gateway", gateway));
  // The same ports under the solver's role: it may not write the state nor read the command.
  EXPECT_EQ(ungranted_ports("tension_solver", gateway),
            (std::vector<std::string>{"writes hx/cable/a/state", "reads hx/cable/a/command"}));
  try {
    check_ports_granted("tension_solver", gateway);
    FAIL() << "accepted";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("writes hx/cable/a/state, reads hx/cable/a/command"), std::string::npos) << what;
    EXPECT_NE(what.find("'tension_solver'"), std::string::npos) << what;
  }
  EXPECT_THROW(ungranted_ports("no_such_role", gateway), std::invalid_argument);
  // Patterns grant too: the recorder reads every hx topic.
  EXPECT_TRUE(ungranted_ports("recorder", {{"hx/diagnostics/status", true}, {"hx/glove/right/state", false}}).empty());
}

/// One reader of a device's topic (one-writer by default) and of a
/// world-wide one (any number of writers).
class Follower : public Component {
 public:
  explicit Follower(NodeRuntime& node) : Component(node) {
    InputOptions in_order;
    reliable.emplace(node.participant().reader_qos("control_slow"));
    reliable->history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
    in_order.qos = reliable;
    state_in = &input(topics::kCableState, [this](const CableState& s, const Received&) {
      sources.push_back(s.header().source().to_string());
    }, in_order);
  }
  std::optional<eprosima::fastdds::dds::DataReaderQos> reliable;
  Input<CableStatePubSubType>* state_in = nullptr;
  std::vector<std::string> sources;  // guarded by the strand
};

TEST(Component, ADevicesTopicFollowsOneWriterAndNamesASecondOne) {
  NodeOptions o = options(48);
  NodeRuntime node(o);
  Follower follower(node);
  Sender first(48);
  ASSERT_TRUE(wait_until([&] { return follower.state_in->matched_writers() == 1 && first.state_out.matched_readers() == 1; }));
  CableState state;
  for (int k = 0; k < 5; ++k) first.state_out.write(state);
  ASSERT_TRUE(wait_until([&] { return follower.state_in->received() == 5; }));
  // A second writer of hx/cable/a/state while the first one sends: dropped, counted, named.
  Participant other_participant(ParticipantOptions{48, "", "hx_loopback", "second"});
  Writer<CableStatePubSubType> second(other_participant, "hx/cable/a/state", Sender::reliable_keep_all(other_participant),
                                      "second_gateway");
  ASSERT_TRUE(wait_until([&] { return second.matched_readers() == 1; }));
  for (int k = 0; k < 20; ++k) {
    second.write(state);
    first.state_out.write(state);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(wait_until([&] { return follower.state_in->received() == 25; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the second's samples are in too
  EXPECT_EQ(follower.state_in->received(), 25u);
  // The first writer goes silent: after WriterPolicy::kTakeoverNs the second is followed.
  std::this_thread::sleep_for(std::chrono::nanoseconds(WriterPolicy::kTakeoverNs + 50 * kMs));
  for (int k = 0; k < 3; ++k) second.write(state);
  ASSERT_TRUE(wait_until([&] { return follower.state_in->received() == 28; }));
  follower.shutdown();
  ASSERT_EQ(follower.sources.size(), 28u);
  for (std::size_t i = 0; i < 25; ++i) EXPECT_EQ(follower.sources[i], "sender") << i;
  for (std::size_t i = 25; i < 28; ++i) EXPECT_EQ(follower.sources[i], "second_gateway") << i;
}

TEST(TopicNames, ADevicesTopicIsItsPatternWithTheDevicesName) {
  EXPECT_EQ(topics::kGloveState.of({}), "hx/glove/right/state");
  EXPECT_EQ(topics::kCableCommand.of({}), "hx/cable/a/command");
  EXPECT_EQ(topics::kCurveHits.of(DeviceNames{"left", "b"}), "hx/scene/left/curve_hits");
  EXPECT_EQ(topics::kEffectorContact.of(DeviceNames{"left", "b"}), "hx/scene/b/effector_contact");
  EXPECT_EQ(topics::kSceneInfo.of(DeviceNames{"left", "b"}), "hx/scene/info");
  EXPECT_TRUE(topics::kGloveState.per_device());
  EXPECT_FALSE(topics::kStatus.per_device());
  EXPECT_EQ(find_topic("hx/glove/left/state"), find_topic(topics::kGloveState.name));
  EXPECT_EQ(find_topic("hx/glove/left/state/x"), nullptr);
  EXPECT_EQ(find_topic("hx/glove/Left/state"), nullptr);  // not a device name
  EXPECT_EQ(find_topic("hx/glove//state"), nullptr);
  EXPECT_EQ(answered_topic(*find_topic("hx/cable/b/command"), "hx/cable/b/command"), "hx/cable/b/state");
  EXPECT_EQ(answered_topic(*find_topic("hx/scene/left/curve_hits"), "hx/scene/left/curve_hits"),
            "hx/lookup/left/frames");
  EXPECT_EQ(answered_topic(*find_topic("hx/scene/info"), "hx/scene/info"), "");
  EXPECT_EQ(device_name_error("left_glove2"), "");
  for (const char* bad : {"", "Left", "2nd", "a/b", "a*", "a-b", "abcdefghijklmnopqrstu"})
    EXPECT_NE(device_name_error(bad), "") << bad;
}

TEST(TopicNames, EveryInstanceOfEveryPatternIsFoundAsItAndNamesItsDevices) {
  std::mt19937 rng(23);
  const std::string letters = "abcdefghijklmnopqrstuvwxyz0123456789_";
  const auto random_name = [&] {
    std::string n(1, static_cast<char>('a' + rng() % 26));
    const std::size_t more = rng() % 20;  // up to 20 characters
    for (std::size_t i = 0; i < more; ++i) n += letters[rng() % letters.size()];
    return n;
  };
  for (int trial = 0; trial < 2000; ++trial) {
    const DeviceNames devices{random_name(), random_name()};
    for (const TopicInfo& t : topic_registry()) {
      const std::string name = topic_for(t.name, devices);
      EXPECT_EQ(find_topic(name), &t) << name;
      DeviceNames found;
      ASSERT_TRUE(topic_matches(t.name, name, &found)) << name;
      if (t.name.find("{glove}") != std::string_view::npos) {
        EXPECT_EQ(found.glove, devices.glove) << name;
      }
      if (t.name.find("{platform}") != std::string_view::npos) {
        EXPECT_EQ(found.platform, devices.platform) << name;
      }
      if (t.answers.answers_an_input()) {
        EXPECT_EQ(answered_topic(t, name), topic_for(t.answers.input_topic, devices));
      }
    }
  }
}

TEST(TopicRegistry, EveryEntryNamesItsTypeAndAKnownProfile) {
  EXPECT_EQ(topic_registry().size(), 23u);
  auto check = [](const auto& spec) {
    using P = typename std::decay_t<decltype(spec)>::PubSubType;
    const TopicInfo* info = find_topic(spec.name);
    ASSERT_NE(info, nullptr) << spec.name;
    EXPECT_EQ(info->type_name, P().getName()) << spec.name;
    EXPECT_EQ(info->qos_profile, spec.qos_profile) << spec.name;
    bool known = false;
    for (const char* p : kQosProfiles) known = known || spec.qos_profile == p;
    EXPECT_TRUE(known) << spec.name;
  };
  check(topics::kGloveState);
  check(topics::kWorldObjects);
  check(topics::kWorldLastState);
  check(topics::kObjectWrench);
  check(topics::kGloveCommand);
  check(topics::kLookupTables);
  check(topics::kCurveFrames);
  check(topics::kCurveHits);
  check(topics::kGloveGrasp);
  check(topics::kSceneInfo);
  check(topics::kCableState);
  check(topics::kCableEffector);
  check(topics::kFramesStatic);
  check(topics::kWrenchRequest);
  check(topics::kCableCommand);
  check(topics::kEffectorContact);
  check(topics::kCableSimTruth);
  check(topics::kStatus);
  check(topics::kViewScene);
  check(topics::kViewLive);
  check(topics::kViewTransforms);
  check(topics::kReplayControl);
  check(topics::kReplayState);
  EXPECT_EQ(find_topic("hx/no/such"), nullptr);
}

/// Splits "a, b (note), c" into {"a", "b", "c"}.
std::vector<std::string> cell_items(std::string cell) {
  std::vector<std::string> out;
  std::string item;
  int depth = 0;
  for (char c : cell + ",") {
    if (c == '(') ++depth;
    if (c == ')') { --depth; continue; }
    if (depth > 0) continue;
    if (c == ',') {
      const auto b = item.find_first_not_of(" `"), e = item.find_last_not_of(" `");
      if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
      item.clear();
    } else {
      item += c;
    }
  }
  return out;
}

TEST(TopicRegistry, ReadmeTopicTableAgreesWithTheRegistry) {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  std::ifstream readme(std::string(dir ? dir : ".") + "/README.md");
  ASSERT_TRUE(readme) << "README.md not found (HX_SOURCE_DIR)";
  std::set<std::string> listed;
  std::string line;
  while (std::getline(readme, line)) {
    if (line.rfind("| hx/", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    std::string cell;
    while (std::getline(row, cell, '|')) cells.push_back(cell);
    ASSERT_GE(cells.size(), 3u) << line;
    const std::vector<std::string> names = cell_items(cells[0]), types = cell_items(cells[1]);
    const std::vector<std::string> profile = cell_items(cells[2]);
    ASSERT_EQ(names.size(), types.size()) << line;
    ASSERT_EQ(profile.size(), 1u) << line;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const TopicInfo* info = find_topic(names[i]);
      ASSERT_NE(info, nullptr) << "README lists " << names[i] << ", which is not in the registry";
      // hx types by their short name, others scoped (foxglove::SceneUpdate).
      const std::string type = types[i].find("::") == std::string::npos ? "hx::" + types[i] : types[i];
      EXPECT_EQ(std::string(info->type_name), type) << names[i];
      EXPECT_EQ(std::string(info->qos_profile), profile[0]) << names[i];
      listed.insert(names[i]);
    }
  }
  for (const TopicInfo& t : topic_registry())
    EXPECT_EQ(listed.count(std::string(t.name)), 1u) << "README's topic table lacks " << t.name;
}

}  // namespace
}  // namespace hx
