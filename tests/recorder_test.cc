// The recorder and replay against real processes (hx_probe demo nodes,
// hx_recorder, the hx command), each case on its own DDS domain (78-87):
// - 10 s of the live demo graph recorded with no seq gap on any writer, the
//   1 kHz best-effort topic included; hx info lists every topic; the file
//   passes the Foxglove TypeScript libraries (tests/mcap_compat/check.mjs);
// - a recorded input replayed into a fresh filter gives the same outputs as
//   the original run, and the replayed payloads equal the recorded ones;
// - kill -9 mid-run: the file opens and holds every message flushed before;
// - truncated / corrupt / foreign files: hx info names the offset and the
//   problem and exits non-zero without crashing;
// - replay send-time error against the recorded spacing (figures printed);
// - hx recover (the killed recorder's file), hx cut and hx merge (domain 87):
//   outputs read by Foxglove's libraries, messages byte for byte;
// - stepping a replay over hx/replay/control (domain 79) and --start/--end;
// - split recordings and hx info DIR (domain 78).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>

#include "hx/cdr_decoder.h"
#include "hx/idl_text.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/recording.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

using recorder::McapReader;
using recorder::MessageView;
using recorder::ReadOrder;

struct WriterInFile {
  std::string topic;
  std::string type;
  std::string guid;
  std::string reliability;
  recorder::SeqStatistics seq;
  bool has_seq = false;
};

// Per channel (= writer): counts and header.seq gaps, read back from the file.
std::map<uint16_t, WriterInFile> writers_in(const std::string& file, uint64_t* total = nullptr) {
  McapReader reader = McapReader::openFile(file);
  std::map<uint16_t, WriterInFile> out;
  for (const recorder::Channel& c : reader.channels()) {
    WriterInFile& w = out[c.id];
    w.topic = c.topic;
    w.type = c.metadata.count("dds_type") ? c.metadata.at("dds_type") : "";
    w.guid = c.metadata.count("writer_guid") ? c.metadata.at("writer_guid") : "";
    w.reliability = c.metadata.count("reliability") ? c.metadata.at("reliability") : "";
  }
  const uint64_t n = reader.readMessages(ReadOrder::kFile, [&](const MessageView& m) {
    WriterInFile& w = out[m.channel->id];
    uint64_t seq = 0;
    if (w.type.rfind("hx::", 0) == 0 && recorder::read_header_seq(m.data, m.size, seq)) {
      w.seq.add(seq);
      w.has_seq = true;
    } else {
      ++w.seq.received;
    }
    return true;
  });
  if (total) *total = n;
  return out;
}

// The ComponentStatus samples one node wrote while the file was recorded
// (log time order; the status topic is transient-local, so the file also
// holds older ones, delivered when the recorder joined: those are skipped).
struct StatusInFile {
  int64_t stamp_ns;  // the node's clock when it wrote the status
  uint64_t cycles;   // its loop cycles so far
};
std::vector<StatusInFile> statuses_of(const std::string& file, const std::string& component) {
  static const IdlTypes types = IdlTypes::parse(all_idl());
  McapReader reader = McapReader::openFile(file);
  const auto start_ns = static_cast<int64_t>(reader.summary().message_start_time_ns);
  std::vector<StatusInFile> out;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (m.channel->topic != "hx/diagnostics/status") return true;
    const Value v = types.decode("hx::ComponentStatus", m.data, m.size);
    if (v.find("name")->text != component || v.find("header.stamp_ns")->integer < start_ns) return true;
    out.push_back({v.find("header.stamp_ns")->integer, v.find("cycles")->unsigned_integer});
    return true;
  });
  return out;
}

// What a node's own clock says it achieved between its first and last
// status in the file: cycles per second.
double achieved_rate_hz(const std::vector<StatusInFile>& s) {
  if (s.size() < 2 || s.back().stamp_ns <= s.front().stamp_ns) return 0.0;
  return static_cast<double>(s.back().cycles - s.front().cycles) / (1e-9 * (s.back().stamp_ns - s.front().stamp_ns));
}

struct SignalValues {
  uint64_t seq;
  std::vector<double> values;  // value, values[0..7]
  std::vector<uint8_t> bytes;
};

std::vector<SignalValues> signals_on(const std::string& file, const std::string& topic) {
  static const IdlTypes types = IdlTypes::parse(all_idl());
  McapReader reader = McapReader::openFile(file);
  std::vector<SignalValues> out;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    if (m.channel->topic != topic) return true;
    const Value v = types.decode("hx::Signal", m.data, m.size);
    SignalValues s;
    s.seq = v.find("header.seq")->unsigned_integer;
    s.values.push_back(v.find("value")->real);
    for (const Value& x : v.find("values")->items) s.values.push_back(x.real);
    s.bytes.assign(m.data, m.data + m.size);
    out.push_back(std::move(s));
    return true;
  });
  std::stable_sort(out.begin(), out.end(), [](const SignalValues& a, const SignalValues& b) { return a.seq < b.seq; });
  return out;
}

// Every message of a file in log-time order: what hx recover, cut and merge
// must keep byte for byte.
struct MessageInFile {
  std::string topic;
  uint64_t log_time_ns;
  uint64_t publish_time_ns;
  std::vector<uint8_t> bytes;
  bool operator==(const MessageInFile& o) const {
    return topic == o.topic && log_time_ns == o.log_time_ns && publish_time_ns == o.publish_time_ns &&
           bytes == o.bytes;
  }
};
std::vector<MessageInFile> messages_in(const std::string& file) {
  McapReader reader = McapReader::openFile(file);
  std::vector<MessageInFile> out;
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    out.push_back({m.channel->topic, m.log_time_ns, m.publish_time_ns, std::vector<uint8_t>(m.data, m.data + m.size)});
    return true;
  });
  return out;
}

std::string node_executable() {
  const char* node = std::getenv("HX_NODE");
  return node && *node ? node : "node";
}

// ---------------------------------------------------------------------------
class RecordLiveDemo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(scratch_dir("recorder_live"));
    file_ = new std::string(*dir_ + "/live.mcap");
    const std::vector<std::string> quiet = {"--log-level", "warn"};
    ChildProcess source("hx_probe", {"publish", "--topic", "hx/demo/signal", "--rate", "1000", "--log-level", "warn"},
                        kDomain, *dir_ + "/source.log");
    ChildProcess filter("hx_probe", {"filter", "--in", "hx/demo/signal", "--out", "hx/demo/filtered", "--rate", "30",
                                     "--log-level", "warn"},
                        kDomain, *dir_ + "/filter.log");
    ChildProcess subscriber("hx_probe", {"subscribe", "--topic", "hx/demo/signal", "--log-level", "warn"}, kDomain,
                            *dir_ + "/subscriber.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    record_code_ = -1;
    record_output_ = new std::string(
        run_capture(hx_command(kDomain, "record --all --duration 10 -o " + *file_ + " 2>&1"), &record_code_));
  }
  static void TearDownTestSuite() {
    delete record_output_;
    delete file_;
    delete dir_;
  }
  static constexpr int kDomain = 80;
  static std::string* dir_;
  static std::string* file_;
  static std::string* record_output_;
  static int record_code_;
};
std::string* RecordLiveDemo::dir_ = nullptr;
std::string* RecordLiveDemo::file_ = nullptr;
std::string* RecordLiveDemo::record_output_ = nullptr;
int RecordLiveDemo::record_code_ = -1;

TEST_F(RecordLiveDemo, TenSecondsWithNoSeqGapOnAnyWriterIncludingTheOneKilohertzTopic) {
  ASSERT_EQ(record_code_, 0) << *record_output_;
  EXPECT_NE(record_output_->find("recording:"), std::string::npos) << "no progress line: " << *record_output_;
  uint64_t total = 0;
  const auto writers = writers_in(*file_, &total);
  std::map<std::string, int> writers_per_topic;
  uint64_t signal_count = 0;
  uint64_t signal_first = 0, signal_last = 0, signal_missing = 0;
  for (const auto& [id, w] : writers) {
    ++writers_per_topic[w.topic];
    std::printf("channel %u %-24s %-20s %-12s received %6lu seq %lu..%lu gaps %lu missing %lu out of order %lu\n", id,
                w.topic.c_str(), w.type.c_str(), w.reliability.c_str(), w.seq.received, w.seq.first_seq,
                w.seq.last_seq, w.seq.gaps, w.seq.missing, w.seq.out_of_order);
    EXPECT_TRUE(w.has_seq) << w.topic;
    EXPECT_EQ(w.seq.gaps, 0u) << w.topic << " " << w.guid;
    EXPECT_EQ(w.seq.out_of_order, 0u) << w.topic;
    if (w.topic == "hx/demo/signal") {
      signal_count += w.seq.received;
      signal_first = w.seq.first_seq;
      signal_last = w.seq.last_seq;
      signal_missing = w.seq.missing;
      EXPECT_EQ(w.reliability, "best_effort");
    }
  }
  std::printf("%lu messages; hx/demo/signal: %lu in 10 s\n", total, signal_count);
  EXPECT_EQ(writers_per_topic["hx/demo/signal"], 1);
  EXPECT_EQ(writers_per_topic["hx/demo/filtered"], 1);
  EXPECT_GE(writers_per_topic["hx/diagnostics/status"], 4);  // 3 probes + the recorder
  // The reference is the publisher's own count: one sample per loop cycle,
  // and its statuses (in the same file) say how many cycles it ran. Every
  // sample written between its first and last recorded status is in the
  // file. (How many that is depends on how well this machine keeps a 1 kHz
  // loop, which is measured by bench/loop_latency.sh, not asserted here.)
  const auto publisher = statuses_of(*file_, "probe_publish");
  ASSERT_GE(publisher.size(), 8u) << "one status a second for 10 s";
  const uint64_t written_from = publisher.front().cycles + 1, written_to = publisher.back().cycles - 1;
  std::printf("the publisher wrote seq %lu..%lu between its first and last recorded status (%.1f Hz)\n", written_from,
              written_to, achieved_rate_hz(publisher));
  EXPECT_LE(signal_first, written_from);
  EXPECT_GE(signal_last, written_to);
  EXPECT_EQ(signal_missing, 0u);
  EXPECT_GE(signal_count, written_to - written_from + 1);
  EXPECT_LE(signal_count, 10100u);  // never more than 10 s at 1 kHz
}

TEST_F(RecordLiveDemo, HxInfoListsEveryTopicWithTypesCountsAndRates) {
  int code = -1;
  const std::string out = run_capture(hx_command(kDomain, "info --json " + *file_), &code);
  ASSERT_EQ(code, 0) << out;
  const YAML::Node info = YAML::Load(out);
  EXPECT_TRUE(info["ok"].as<bool>());
  EXPECT_TRUE(info["indexed"].as<bool>());
  EXPECT_EQ(info["compression"].as<std::string>(), "zstd");
  EXPECT_NEAR(info["duration_s"].as<double>(), 10.0, 1.0);
  std::map<std::string, YAML::Node> topics;
  for (std::size_t i = 0; i < info["topics"].size(); ++i) topics[info["topics"][i]["topic"].as<std::string>()] = info["topics"][i];
  ASSERT_EQ(topics.size(), 3u) << out;
  EXPECT_EQ(topics["hx/demo/signal"]["type"].as<std::string>(), "hx::Signal");
  // Against what each writer's own clock says it achieved (its statuses in
  // the file): a rate from reception times against one from loop counts.
  const double signal_rate = achieved_rate_hz(statuses_of(*file_, "probe_publish"));
  const double filtered_rate = achieved_rate_hz(statuses_of(*file_, "probe_filter"));
  ASSERT_GT(signal_rate, 0.0);
  ASSERT_GT(filtered_rate, 0.0);
  EXPECT_NEAR(topics["hx/demo/signal"]["rate_hz"].as<double>(), signal_rate, 0.05 * signal_rate);
  EXPECT_NEAR(topics["hx/demo/filtered"]["rate_hz"].as<double>(), filtered_rate, 0.1 * filtered_rate);
  EXPECT_LE(signal_rate, 1010.0);
  EXPECT_NEAR(filtered_rate, 30.0, 3.0);
  EXPECT_EQ(topics["hx/diagnostics/status"]["type"].as<std::string>(), "hx::ComponentStatus");
  EXPECT_EQ(topics["hx/demo/signal"]["seq_gaps"].as<uint64_t>(), 0u);
  const std::string table = run_capture(hx_command(kDomain, "info " + *file_), &code);
  EXPECT_EQ(code, 0);
  for (const char* text : {"status:       ok", "hx/demo/signal", "hx/demo/filtered", "hx/diagnostics/status", "zstd"})
    EXPECT_NE(table.find(text), std::string::npos) << text << "\n" << table;
}

TEST_F(RecordLiveDemo, FoxgloveLibrariesReadAndDecodeEveryMessage) {
  int code = -1;
  const std::string out = run_capture(node_executable() + " " + source_dir() + "/tests/mcap_compat/check.mjs " + *file_,
                                      &code);
  ASSERT_EQ(code, 0) << out;
  const YAML::Node report = YAML::Load(out);
  EXPECT_EQ(report["errors"].size(), 0u) << out;
  ASSERT_EQ(report["topics"].size(), 3u) << out;
  for (const auto& topic : report["topics"]) {
    const auto count = topic.second["count"].as<uint64_t>();
    EXPECT_GT(count, 0u) << topic.first.as<std::string>();
    EXPECT_EQ(topic.second["decoded"].as<uint64_t>(), count) << topic.first.as<std::string>();
  }
}

// ---------------------------------------------------------------------------
TEST(Replay, ARecordedInputReplayedIntoAFreshFilterGivesTheSameOutputs) {
  const std::string dir = scratch_dir("recorder_replay_deterministic");
  const std::string original = dir + "/original.mcap", replayed = dir + "/replayed.mcap";
  const std::vector<std::string> topics = {"--topics", "hx/demo/signal", "hx/demo/filtered"};
  constexpr int kCount = 2000;
  {  // The original run.
    const int domain = 81;
    std::vector<std::string> args = {"-o", original, "--log-level", "warn"};
    args.insert(args.end(), topics.begin(), topics.end());
    ChildProcess recorder("hx_recorder", args, domain, dir + "/recorder1.log");
    ChildProcess filter("hx_probe", {"filter", "--per-sample", "--profile", "control_slow", "--in", "hx/demo/signal",
                                     "--out", "hx/demo/filtered", "--log-level", "warn"},
                        domain, dir + "/filter1.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    // Reliable input (like the glove state the lookup service reads): a
    // best-effort stream may lose a sample on replay, and then the outputs
    // cannot be compared.
    ChildProcess source("hx_probe", {"publish", "--topic", "hx/demo/signal", "--profile", "control_slow", "--rate", "1000",
                                     "--count", std::to_string(kCount), "--wait-readers", "2", "--hold", "0.5",
                                     "--log-level", "warn"},
                        domain, dir + "/source1.log");
    ASSERT_EQ(source.wait(std::chrono::seconds(30)), 0) << read_file(dir + "/source1.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    filter.signal(SIGINT);
    recorder.signal(SIGINT);
    ASSERT_EQ(filter.wait(std::chrono::seconds(5)), 0);
    ASSERT_EQ(recorder.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/recorder1.log");
  }
  {  // The replay into a fresh filter, recorded too.
    const int domain = 82;
    std::vector<std::string> args = {"-o", replayed, "--log-level", "warn"};
    args.insert(args.end(), topics.begin(), topics.end());
    ChildProcess recorder("hx_recorder", args, domain, dir + "/recorder2.log");
    ChildProcess filter("hx_probe", {"filter", "--per-sample", "--profile", "control_slow", "--in", "hx/demo/signal",
                                     "--out", "hx/demo/filtered", "--log-level", "warn"},
                        domain, dir + "/filter2.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    int code = -1;
    const std::string out = run_capture(
        hx_command(domain, "replay " + original + " --topics hx/demo/signal --wait-readers 2 --wait-timeout 10 2>&1"),
        &code);
    ASSERT_EQ(code, 0) << out;
    EXPECT_NE(out.find("hx replay: " + std::to_string(kCount) + " messages on 1 topics"), std::string::npos) << out;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    filter.signal(SIGINT);
    recorder.signal(SIGINT);
    ASSERT_EQ(filter.wait(std::chrono::seconds(5)), 0);
    ASSERT_EQ(recorder.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/recorder2.log");
  }
  const auto inputs1 = signals_on(original, "hx/demo/signal");
  const auto inputs2 = signals_on(replayed, "hx/demo/signal");
  const auto outputs1 = signals_on(original, "hx/demo/filtered");
  const auto outputs2 = signals_on(replayed, "hx/demo/filtered");
  std::printf("original: %zu inputs, %zu outputs; replay: %zu inputs, %zu outputs\n", inputs1.size(), outputs1.size(),
              inputs2.size(), outputs2.size());
  ASSERT_EQ(inputs1.size(), static_cast<std::size_t>(kCount));
  ASSERT_EQ(inputs2.size(), inputs1.size());
  for (std::size_t i = 0; i < inputs1.size(); ++i)
    ASSERT_EQ(inputs2[i].bytes, inputs1[i].bytes) << "replayed payload " << i << " differs";
  ASSERT_EQ(outputs1.size(), static_cast<std::size_t>(kCount));
  ASSERT_EQ(outputs2.size(), outputs1.size());
  std::size_t equal = 0;
  for (std::size_t i = 0; i < outputs1.size(); ++i) {
    EXPECT_EQ(outputs2[i].seq, outputs1[i].seq);
    equal += outputs2[i].values == outputs1[i].values;  // bit-exact doubles
  }
  EXPECT_EQ(equal, outputs1.size());
  EXPECT_NE(outputs1.back().values[0], 0.0);
}

// ---------------------------------------------------------------------------
TEST(Recorder, KilledWithSigkillTheFileOpensAndHoldsEverythingFlushedBefore) {
  const std::string dir = scratch_dir("recorder_kill");
  const std::string file = dir + "/killed.mcap";
  const int domain = 83;
  ChildProcess source("hx_probe", {"publish", "--topic", "hx/demo/signal", "--rate", "1000", "--log-level", "warn"},
                      domain, dir + "/source.log");
  ChildProcess recorder("hx_recorder", {"-o", file, "--flush-interval", "1", "--log-level", "debug"}, domain,
                        dir + "/recorder.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(3700));
  const std::string log = read_file(dir + "/recorder.log");
  recorder.signal(SIGKILL);
  ASSERT_EQ(recorder.wait(std::chrono::seconds(5)), 128 + SIGKILL);
  const std::regex flushed("flushed: ([0-9]+) messages in the file");
  uint64_t flushed_before = 0;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), flushed); it != std::sregex_iterator(); ++it)
    flushed_before = std::stoull((*it)[1]);
  ASSERT_GT(flushed_before, 1000u) << log;

  int code = -1;
  const std::string out = run_capture(hx_command(domain, "info --json " + file), &code);
  EXPECT_EQ(code, 1) << out;  // recovered, not closed
  const YAML::Node info = YAML::Load(out);
  EXPECT_FALSE(info["indexed"].as<bool>());
  const auto recovered = info["messages"].as<uint64_t>();
  std::printf("flushed before the kill: %lu messages; recovered: %lu\n", flushed_before, recovered);
  EXPECT_GE(recovered, flushed_before);
  EXPECT_LE(recovered, flushed_before + 2500);  // at most the open chunk (~1 s) and one more flush
  bool topic_listed = false;
  for (std::size_t i = 0; i < info["topics"].size(); ++i)
    topic_listed = topic_listed || info["topics"][i]["topic"].as<std::string>() == "hx/demo/signal";
  EXPECT_TRUE(topic_listed) << out;
  uint64_t total = 0;
  for (const auto& [id, w] : writers_in(file, &total)) EXPECT_EQ(w.seq.gaps, 0u) << w.topic;
  EXPECT_EQ(total, recovered);
  const std::string table = run_capture(hx_command(domain, "info " + file), &code);
  EXPECT_NE(table.find("recovered"), std::string::npos) << table;
  EXPECT_NE(table.find("hx recover " + file + " -o FIXED.mcap"), std::string::npos) << table;

  // hx recover: an indexed file that Foxglove's indexed reader opens, with
  // every recovered message, byte for byte.
  const std::string fixed = dir + "/fixed.mcap";
  const std::string recover_out = run_capture(hx_command(domain, "recover " + file + " -o " + fixed + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << recover_out;
  EXPECT_NE(recover_out.find(std::to_string(recovered) + " messages"), std::string::npos) << recover_out;
  const std::string check = run_capture(node_executable() + " " + source_dir() + "/tests/mcap_compat/check.mjs " +
                                            fixed + " 2>&1",
                                        &code);
  EXPECT_EQ(code, 0) << check;
  const YAML::Node checked = YAML::Load(check);
  EXPECT_EQ(checked["errors"].size(), 0u) << check;
  uint64_t decoded = 0;
  for (const auto& topic : checked["topics"]) decoded += topic.second["decoded"].as<uint64_t>();
  EXPECT_EQ(decoded, recovered) << check;
  const std::string fixed_info = run_capture(hx_command(domain, "info " + fixed), &code);
  EXPECT_EQ(code, 0) << fixed_info;
  EXPECT_NE(fixed_info.find("status:       ok"), std::string::npos) << fixed_info;
  EXPECT_TRUE(messages_in(fixed) == messages_in(file));
  // Never over the input, never over a file without --force.
  EXPECT_NE(run_capture(hx_command(domain, "recover " + file + " -o " + file + " 2>&1"), &code).find("is the input"),
            std::string::npos);
  EXPECT_EQ(code, 2);
  run_capture(hx_command(domain, "recover " + file + " -o " + fixed + " 2>&1"), &code);
  EXPECT_EQ(code, 2);
}

// ---------------------------------------------------------------------------
// hx cut and hx merge on the live demo's recording: a window cut out holds
// exactly the messages of the window; two halves merged give the original
// back; every output passes Foxglove's libraries.
TEST_F(RecordLiveDemo, CutHoldsExactlyTheWindowAndTheHalvesMergeBackIntoTheOriginal) {
  ASSERT_EQ(record_code_, 0) << *record_output_;
  const std::vector<MessageInFile> all = messages_in(*file_);
  ASSERT_GT(all.size(), 5000u);
  const uint64_t t0 = all.front().log_time_ns;
  auto window = [&](double from_s, double to_s, const std::string& topic) {
    std::vector<MessageInFile> out;
    for (const MessageInFile& m : all)
      if (m.log_time_ns >= t0 + static_cast<uint64_t>(from_s * 1e9) &&
          m.log_time_ns <= t0 + static_cast<uint64_t>(to_s * 1e9) && (topic.empty() || m.topic == topic))
        out.push_back(m);
    return out;
  };
  int code = -1;
  const std::string cut = *dir_ + "/cut.mcap";
  std::string out = run_capture(
      hx_command(kDomain, "cut " + *file_ + " --start 2 --end 5.5 --topics hx/demo/signal -o " + cut + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << out;
  const auto expected = window(2, 5.5, "hx/demo/signal");
  // The window spans its 3.5 s of the signal, whatever rate this machine
  // kept (CI saw the 1 kHz writer at 876 Hz, and a run whose mean rate over
  // the file was 13 % below its rate in the window), and is not empty.
  ASSERT_GT(expected.size(), 1000u);
  const double first_s = 1e-9 * static_cast<double>(expected.front().log_time_ns - t0);
  const double last_s = 1e-9 * static_cast<double>(expected.back().log_time_ns - t0);
  std::printf("cut window: %zu messages of the signal from %.3f s to %.3f s\n", expected.size(), first_s, last_s);
  EXPECT_LT(first_s, 2.0 + 0.1);
  EXPECT_GT(last_s, 5.5 - 0.1);
  EXPECT_TRUE(messages_in(cut) == expected) << messages_in(cut).size() << " vs " << expected.size();

  const std::string first = *dir_ + "/first.mcap", second = *dir_ + "/second.mcap", merged = *dir_ + "/merged.mcap";
  out = run_capture(hx_command(kDomain, "cut " + *file_ + " --end 4 -o " + first + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << out;
  // The second half starts just after the first's end (--end is inclusive).
  const uint64_t split_ns = t0 + 4'000'000'000;
  std::size_t in_first = 0;
  for (const MessageInFile& m : all) in_first += m.log_time_ns <= split_ns;
  out = run_capture(hx_command(kDomain, "cut " + *file_ + " --start 4.000000001 -o " + second + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_EQ(messages_in(first).size(), in_first);
  out = run_capture(hx_command(kDomain, "merge " + second + " " + first + " -o " + merged + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_TRUE(messages_in(merged) == all) << messages_in(merged).size() << " vs " << all.size();
  // The file merged with itself: each sample once.
  const std::string twice = *dir_ + "/twice.mcap";
  out = run_capture(hx_command(kDomain, "merge " + *file_ + " " + *file_ + " -o " + twice + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find(std::to_string(all.size()) + " duplicates dropped"), std::string::npos) << out;
  EXPECT_TRUE(messages_in(twice) == all);
  for (const std::string& f : {cut, merged, twice}) {
    const std::string check =
        run_capture(node_executable() + " " + source_dir() + "/tests/mcap_compat/check.mjs " + f + " 2>&1", &code);
    EXPECT_EQ(code, 0) << f << ": " << check;
  }
  // hx info reads the seq statistics written again for the cut's channels.
  out = run_capture(hx_command(kDomain, "info --json " + cut), &code);
  ASSERT_EQ(code, 0) << out;
  const YAML::Node info = YAML::Load(out);
  ASSERT_EQ(info["topics"].size(), 1u) << out;
  EXPECT_EQ(info["topics"][0]["seq_gaps"].as<uint64_t>(), 0u) << out;
}

// ---------------------------------------------------------------------------
// Stepping through time over hx/replay/control (hx replay-control), on the
// live demo's recording, domain 79: pause, step one message and N messages,
// step one period and a given span (counted against the file), seek,
// rate; and --start/--end cut a window of exactly the file's messages.
TEST_F(RecordLiveDemo, ReplayPausesStepsSeeksAndChangesRateOnItsControlTopic) {
  ASSERT_EQ(record_code_, 0) << *record_output_;
  constexpr int kReplayDomain = 79;
  const std::vector<MessageInFile> all = [&] {
    std::vector<MessageInFile> out;
    for (const MessageInFile& m : messages_in(*file_))
      if (m.topic.rfind("hx/replay/", 0) != 0) out.push_back(m);
    return out;
  }();
  const uint64_t t0 = all.front().log_time_ns;
  ChildProcess replay("hx", {"replay", *file_, "--wait-readers", "0", "--no-keys"}, kReplayDomain,
                      *dir_ + "/stepping_replay.log");
  auto control = [&](const std::string& args) {
    int code = -1;
    const std::string out = run_capture(hx_command(kReplayDomain, "replay-control " + args + " --json 2>&1"), &code);
    EXPECT_EQ(code, 0) << args << ": " << out;
    return YAML::Load(out);
  };
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const YAML::Node paused = control("pause");
  ASSERT_TRUE(paused["paused"].as<bool>());
  const uint64_t at = paused["sent"].as<uint64_t>();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(control("state")["sent"].as<uint64_t>(), at) << "nothing sent while paused";
  EXPECT_EQ(control("step")["sent"].as<uint64_t>(), at + 1);
  EXPECT_EQ(control("step 25")["sent"].as<uint64_t>(), at + 26);
  // A span of log time (without a value: the fastest topic's period).
  const YAML::Node before = control("state");
  const double position = before["position_s"].as<double>();
  const YAML::Node after = control("step-period 0.25");
  // In the file: the messages of the 0.25 s of log time from the next one on.
  const uint64_t from = t0 + static_cast<uint64_t>(std::llround(position * 1e9));
  uint64_t next_ns = 0;
  std::size_t in_span = 0;
  for (const MessageInFile& m : all) {
    if (m.log_time_ns <= from) continue;
    if (next_ns == 0) next_ns = m.log_time_ns;
    in_span += m.log_time_ns < next_ns + 250'000'000;
  }
  EXPECT_EQ(after["sent"].as<uint64_t>() - before["sent"].as<uint64_t>(), in_span);
  EXPECT_NEAR(after["position_s"].as<double>(), position + 0.25, 0.01);
  EXPECT_TRUE(after["paused"].as<bool>());
  const YAML::Node sought = control("seek 8.5");
  EXPECT_NEAR(sought["position_s"].as<double>(), 8.5, 1e-6);
  EXPECT_TRUE(sought["paused"].as<bool>());
  EXPECT_DOUBLE_EQ(control("rate 2")["rate"].as<double>(), 2.0);
  const YAML::Node resumed = control("resume");
  EXPECT_FALSE(resumed["paused"].as<bool>());
  // What is left after 8.5 s, at twice the speed: done in about 0.75 s.
  EXPECT_EQ(replay.wait(std::chrono::seconds(10)), 0) << read_file(*dir_ + "/stepping_replay.log");
  std::size_t after_seek = 0;
  for (const MessageInFile& m : all) after_seek += m.log_time_ns >= t0 + 8'500'000'000;
  const std::string log = read_file(*dir_ + "/stepping_replay.log");
  EXPECT_NE(log.find("hx replay: " + std::to_string(at + 26 + in_span + after_seek) + " messages"), std::string::npos)
      << log << " expected " << at + 26 + in_span + after_seek;
  // No replay: a clear error.
  int code = -1;
  const std::string none = run_capture(hx_command(kReplayDomain, "replay-control pause --wait 0.5 2>&1"), &code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(none.find("no hx replay is running on domain 79"), std::string::npos) << none;

  // --start/--end: exactly the file's messages in the window.
  std::size_t window = 0;
  for (const MessageInFile& m : all)
    window += m.log_time_ns >= t0 + 2'000'000'000 && m.log_time_ns <= t0 + 3'000'000'000;
  const std::string cut = run_capture(
      hx_command(kReplayDomain, "replay " + *file_ + " --start 2 --end 3 --wait-readers 0 --no-keys 2>&1"), &code);
  EXPECT_EQ(code, 0) << cut;
  EXPECT_NE(cut.find("hx replay: " + std::to_string(window) + " messages"), std::string::npos) << cut << window;
}

// ---------------------------------------------------------------------------
// hx record --split-duration: the parts follow one another with no sample
// lost between them, hx info DIR lists them in order, and they merge back
// into one file with no seq gap. Domain 78.
TEST(Recorder, ASplitRecordingLosesNothingBetweenItsPartsAndHxInfoListsThemInOrder) {
  const std::string dir = scratch_dir("recorder_split");
  std::filesystem::remove_all(dir + "/parts");
  const int domain = 78;
  {
    ChildProcess source("hx_probe", {"publish", "--topic", "hx/demo/signal", "--profile", "control_slow", "--rate",
                                     "1000", "--log-level", "warn"},
                        domain, dir + "/source.log");
    int code = -1;
    const std::string out = run_capture(
        hx_command(domain, "record --topics hx/demo/signal --split-duration 1 --duration 4.5 -q -o " + dir +
                               "/parts/run.mcap 2>&1"),
        &code);
    ASSERT_EQ(code, 0) << out;
  }
  int code = -1;
  const std::string out = run_capture(hx_command(domain, "info --json " + dir + "/parts"), &code);
  ASSERT_EQ(code, 0) << out;
  const YAML::Node info = YAML::Load(out);
  const YAML::Node files = info["files"];
  ASSERT_GE(files.size(), 4u) << out;
  uint64_t total = 0, last_seq = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string file = files[i]["file"].as<std::string>();
    char expected[32];
    std::snprintf(expected, sizeof(expected), "run-%04zu.mcap", i + 1);
    EXPECT_NE(file.find(expected), std::string::npos) << "in order: " << file;
    total += files[i]["messages"].as<uint64_t>();
    const auto signals = signals_on(file, "hx/demo/signal");
    ASSERT_FALSE(signals.empty()) << file;
    // Reliable: each part starts where the one before ended.
    if (i > 0) {
      EXPECT_EQ(signals.front().seq, last_seq + 1) << file;
    }
    for (std::size_t k = 1; k < signals.size(); ++k) EXPECT_EQ(signals[k].seq, signals[k - 1].seq + 1) << file;
    last_seq = signals.back().seq;
  }
  EXPECT_EQ(info["messages"].as<uint64_t>(), total);
  // Merged back: one file, no seq gap.
  std::string parts;
  for (const auto& f : files) parts += " " + f["file"].as<std::string>();
  const std::string merged = dir + "/merged.mcap";
  std::filesystem::remove(merged);
  const std::string merge_out = run_capture(hx_command(domain, "merge" + parts + " -o " + merged + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << merge_out;
  const YAML::Node merged_info = YAML::Load(run_capture(hx_command(domain, "info --json " + merged), &code));
  ASSERT_EQ(code, 0);
  EXPECT_EQ(merged_info["messages"].as<uint64_t>(), total);
  EXPECT_EQ(merged_info["topics"][0]["seq_gaps"].as<uint64_t>(), 0u);
  // A folder with none: a clear error.
  std::filesystem::create_directories(dir + "/empty");
  EXPECT_NE(run_capture(hx_command(domain, "info " + dir + "/empty 2>&1"), &code).find("no .mcap file"),
            std::string::npos);
  EXPECT_EQ(code, 2);
}

// ---------------------------------------------------------------------------
// Two recorders of one lab (as on two hosts), overlapping in time: hx merge
// gives one file with every sample either of them holds, each once, in order.
TEST(Merge, TwoOverlappingRecordersOfOneLabMergeIntoOneFileWithEverySampleOnce) {
  const std::string dir = scratch_dir("recorder_merge");
  const std::string a = dir + "/host_a.mcap", b = dir + "/host_b.mcap", merged = dir + "/merged.mcap";
  const int domain = 87;
  {
    ChildProcess source("hx_probe", {"publish", "--topic", "hx/demo/signal", "--rate", "1000", "--log-level", "warn"},
                        domain, dir + "/source.log");
    ChildProcess recorder_a("hx_recorder", {"-o", a, "--topics", "hx/demo/signal", "--log-level", "warn"}, domain,
                            dir + "/recorder_a.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    ChildProcess recorder_b("hx_recorder", {"-o", b, "--topics", "hx/demo/signal", "--log-level", "warn"}, domain,
                            dir + "/recorder_b.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    recorder_a.signal(SIGINT);
    ASSERT_EQ(recorder_a.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/recorder_a.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    recorder_b.signal(SIGINT);
    ASSERT_EQ(recorder_b.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/recorder_b.log");
  }
  int code = -1;
  const std::string out = run_capture(hx_command(domain, "merge " + a + " " + b + " -o " + merged + " 2>&1"), &code);
  ASSERT_EQ(code, 0) << out;
  std::printf("%s", out.c_str());
  std::set<uint64_t> expected;
  for (const std::string& f : {a, b})
    for (const SignalValues& s : signals_on(f, "hx/demo/signal")) expected.insert(s.seq);
  const auto got = signals_on(merged, "hx/demo/signal");
  std::vector<uint64_t> seqs;
  for (const SignalValues& s : got) seqs.push_back(s.seq);
  EXPECT_EQ(std::set<uint64_t>(seqs.begin(), seqs.end()).size(), seqs.size()) << "a sample written twice";
  EXPECT_TRUE(std::set<uint64_t>(seqs.begin(), seqs.end()) == expected);
  const std::size_t overlap = signals_on(a, "hx/demo/signal").size() + signals_on(b, "hx/demo/signal").size() -
                              expected.size();
  EXPECT_GT(overlap, 1000u) << "the recorders overlapped by ~2 s at 1 kHz";
  EXPECT_NE(out.find(std::to_string(overlap) + " duplicates dropped"), std::string::npos) << out;
  // Log-time order, and the libraries read it.
  const auto merged_messages = messages_in(merged);
  EXPECT_TRUE(std::is_sorted(merged_messages.begin(), merged_messages.end(),
                             [](const MessageInFile& x, const MessageInFile& y) { return x.log_time_ns < y.log_time_ns; }));
  const std::string check =
      run_capture(node_executable() + " " + source_dir() + "/tests/mcap_compat/check.mjs " + merged + " 2>&1", &code);
  EXPECT_EQ(code, 0) << check;
}

// ---------------------------------------------------------------------------
TEST(Recorder, HxInfoReportsTheOffsetAndProblemOfDamagedFilesWithoutCrashing) {
  const std::string dir = scratch_dir("recorder_damaged");
  const std::string good = dir + "/good.mcap";
  const int domain = 84;
  {
    ChildProcess source("hx_probe", {"publish", "--topic", "hx/demo/signal", "--rate", "1000", "--log-level", "warn"},
                        domain, dir + "/source.log");
    ChildProcess recorder("hx_recorder", {"-o", good, "--duration", "2.5", "--chunk-size", "16384", "--log-level", "warn"},
                          domain, dir + "/recorder.log");
    ASSERT_EQ(recorder.wait(std::chrono::seconds(20)), 0) << read_file(dir + "/recorder.log");
  }
  const std::string bytes = read_file(good);
  ASSERT_GT(bytes.size(), 40000u);
  int code = -1;
  run_capture(hx_command(domain, "info " + good), &code);
  ASSERT_EQ(code, 0);

  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir + "/" + name, std::ios::binary) << content;
    return dir + "/" + name;
  };
  const std::regex at_byte("(error|warning) at byte [0-9]+: ");
  // Truncated in the middle of a chunk.
  {
    const std::string file = write("truncated.mcap", bytes.substr(0, bytes.size() / 2 + 7));
    const std::string out = run_capture(hx_command(domain, "info " + file + " 2>&1"), &code);
    EXPECT_EQ(code, 1) << out;
    EXPECT_TRUE(std::regex_search(out, at_byte)) << out;
    EXPECT_NE(out.find("runs past end of file"), std::string::npos) << out;
    EXPECT_NE(out.find("hx/demo/signal"), std::string::npos) << out;  // what it recovered
  }
  // Bytes flipped inside a chunk (the third): reported at that chunk's offset.
  {
    uint64_t chunk_offset = 0, chunk_length = 0;
    int chunks_seen = 0;
    for (uint64_t at = 8; at + 9 <= bytes.size();) {  // an independent record walk
      uint64_t length = 0;
      std::memcpy(&length, bytes.data() + at + 1, 8);
      if (bytes[at] == 0x06 && ++chunks_seen == 3) {
        chunk_offset = at;
        chunk_length = length;
        break;
      }
      at += 9 + length;
    }
    ASSERT_GT(chunk_length, 200u);
    std::string damaged = bytes;
    std::mt19937 rng(17);
    for (int i = 0; i < 8; ++i)
      damaged[chunk_offset + chunk_length - 1 - rng() % (chunk_length / 2)] ^= static_cast<char>(0x5a);
    const std::string file = write("flipped.mcap", damaged);
    const std::string out = run_capture(hx_command(domain, "info --json " + file + " 2>&1"), &code);
    EXPECT_EQ(code, 1) << out;
    const YAML::Node info = YAML::Load(out);
    ASSERT_GT(info["diagnostics"].size(), 0u) << out;
    EXPECT_EQ(info["diagnostics"][0]["offset"].as<uint64_t>(), chunk_offset) << out;
    EXPECT_GT(info["messages"].as<uint64_t>(), 0u);
  }
  // Not an MCAP file at all, an empty file, and a missing one.
  for (const auto& [name, content] : std::vector<std::pair<std::string, std::string>>{
           {"garbage.mcap", std::string(5000, '\x42')}, {"empty.mcap", ""}}) {
    const std::string out = run_capture(hx_command(domain, "info " + write(name, content) + " 2>&1"), &code);
    EXPECT_EQ(code, 1) << name << ": " << out;
    EXPECT_NE(out.find("at byte 0"), std::string::npos) << name << ": " << out;
  }
  const std::string out = run_capture(hx_command(domain, "info " + dir + "/missing.mcap 2>&1"), &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("cannot open"), std::string::npos) << out;
}

// ---------------------------------------------------------------------------
TEST(Replay, SendTimesFollowTheRecordedSpacing) {
  const std::string dir = scratch_dir("recorder_replay_timing");
  const std::string file = dir + "/stream.mcap";
  {
    const int domain = 85;
    ChildProcess recorder("hx_recorder", {"-o", file, "--topics", "hx/demo/signal", "--log-level", "warn"}, domain,
                          dir + "/recorder.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    ChildProcess source("hx_probe", {"publish", "--topic", "hx/demo/signal", "--rate", "1000", "--count", "4000",
                                     "--wait-readers", "1", "--log-level", "warn"},
                        domain, dir + "/source.log");
    ASSERT_EQ(source.wait(std::chrono::seconds(30)), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    recorder.signal(SIGINT);
    ASSERT_EQ(recorder.wait(std::chrono::seconds(5)), 0);
  }
  int code = -1;
  const std::string out = run_capture(
      hx_command(86, "replay " + file + " --wait-readers 0 -q --timing-report " + dir + "/timing.json 2>&1"), &code);
  ASSERT_EQ(code, 0) << out;
  const YAML::Node t = YAML::LoadFile(dir + "/timing.json");
  std::printf("replay of a 1 kHz stream (%lu messages): send-time error p50 %.1f us, p99 %.1f us, max %.1f us\n",
              t["count"].as<uint64_t>(), t["p50_us"].as<double>(), t["p99_us"].as<double>(), t["max_us"].as<double>());
  EXPECT_EQ(t["sent"].as<uint64_t>(), 4000u);
  // The replay lasts as long as the recording (4 s at 1 kHz if the source
  // kept its rate; longer if this machine made it skip cycles).
  McapReader reader = McapReader::openFile(file);
  const auto& summary = reader.summary();
  const double recorded_s = 1e-9 * static_cast<double>(summary.message_end_time_ns - summary.message_start_time_ns);
  std::printf("recorded span %.3f s, replay elapsed %.3f s\n", recorded_s, t["elapsed_s"].as<double>());
  EXPECT_GE(recorded_s, 3.99);
  EXPECT_NEAR(t["elapsed_s"].as<double>(), recorded_s, 0.5);
  // The median send is on time; p99 depends on how loaded the machine is (see
  // docs/recording.md, "Performance", for the figures on a quiet machine).
  EXPECT_LE(t["p50_us"].as<double>(), 50.0);
  EXPECT_LE(t["p99_us"].as<double>(), 20000.0);
}

}  // namespace
}  // namespace hx::test
