// hx_recorder — records every topic of the domain into an MCAP file.
//
// Reads:  every topic that has a writer (discovered at run time through the
//         participant listener, including topics that appear later), any type,
//         as raw CDR. One reader per (topic, reliability, durability) of the
//         writers, so that best-effort 1 kHz topics and transient-local topics
//         are matched as offered. A --topics name of the contract (no glob)
//         has its reader from the start, so that a device's first samples
//         are in the file.
// Writes: FILE (MCAP: see hx/recorder/recording.h), and ComponentStatus on
//         hx/diagnostics/status (values: messages, mbytes, topics, channels,
//         dropped, seq_missing, in_file).
//
//   hx_recorder [-o FILE | --output-dir DIR] [--topics T ...] [--exclude T ...]
//               [--compression zstd|lz4|none] [--chunk-size BYTES]
//               [--flush-interval S] [--duration S] [--progress]
//               [--split-size MB] [--split-duration S]
//
// The node thread sleeps on a Wakeup that the readers' listeners signal, takes
// every sample, and hands it to RecordingSession. Chunks are written as they
// fill and at least every --flush-interval, so a kill -9 loses at most that.
#include <malloc.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/command_line.h"
#include "hx/core/config.h"
#include "hx/core/node.h"
#include "hx/core/observer.h"
#include "hx/core/stop.h"
#include "hx/core/topic_registry.h"
#include "hx/recorder/mcap_writer.h"
#include "hx/recorder/recorded_qos.h"
#include "hx/recorder/recording.h"
#include "hx/recorder/replay.h"

namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using hx::recorder::RecordingSession;
using hx::recorder::WriterDescription;

struct RecorderOptions {
  std::string output;
  std::string output_dir;
  std::vector<std::string> topics;   // empty: all
  std::vector<std::string> exclude;
  std::string compression = "zstd";
  std::size_t chunk_size_bytes = 1024 * 1024;
  double flush_interval_s = 1.0;
  bool progress = false;
  // SCHED_FIFO of the middleware's receive threads (hx/core/observer.h):
  // below the control loops' 20, so that they preempt it, above everything
  // else. Under normal scheduling, beside two 1 kHz platforms and two
  // compilers on 2 cores, the recorder lost thousands of samples in 4 s
  // (full shared-memory ports), the thread that compresses and writes
  // runs under normal scheduling still (see main()).
  int receive_priority = 15;
  uint64_t split_size_bytes = 0;  // 0: one file
  double split_duration_s = 0.0;  // 0: one file
  std::string split_stem;         // files are STEM-0001.mcap, STEM-0002.mcap, ...
  bool all = false;               // --all: overrides --topics
  double split_size_mb = 0.0;     // --split-size
  hx::recorder::McapWriterOptions mcap;
  hx::recorder::KeyValueMap metadata;  // "hx.recording", in every file
};

/// The name of part `n` (1, 2, ...) of a split recording: sorts in order.
std::string part_name(const std::string& stem, uint32_t n) {
  char suffix[16];
  std::snprintf(suffix, sizeof(suffix), "-%04u.mcap", n);
  return stem + suffix;
}

/// DIR/hx-YYYYmmdd-HHMMSS.mcap, or -2, -3, ... before .mcap when that file
/// exists (a recorder restarted by hx launch within the same second must
/// not overwrite the recording of the one that died).
std::string default_file_name(const std::string& dir) {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char name[64];
  std::strftime(name, sizeof(name), "hx-%Y%m%d-%H%M%S", &local);
  const std::string stem = (dir.empty() ? "" : dir + "/") + name;
  std::string path = stem + ".mcap";
  for (int n = 2; std::filesystem::exists(path); ++n) path = stem + "-" + std::to_string(n) + ".mcap";
  return path;
}

class Recorder {
 public:
  Recorder(hx::NodeRuntime& node, const RecorderOptions& options, RecordingSession& session)
      : node_(node),
        options_(options),
        session_(session),
        // A participant of its own (hx/core/observer.h): every writer of the
        // domain, with the recorder's identity when secure.
        observer_(node.options().domain, node.name() + "_rx", 0, options.receive_priority),
        messages_(node.counter("messages")),
        mbytes_(node.gauge("mbytes")),
        topics_(node.gauge("topics")),
        channels_(node.gauge("channels")),
        dropped_(node.counter("dropped")),
        seq_missing_(node.counter("seq_missing")),
        in_file_(node.gauge("in_file")) {}

  void run() {
    open_contract_topics();
    node_.set_state(hx::NodeState::kRunning);
    int64_t next_progress_ns = hx::monotonic_ns() + 1'000'000'000;
    uint32_t chunks_logged = 0;
    while (!node_.stop_requested()) {
      observer_.wait_for(std::chrono::milliseconds(20));
      apply_discovery();
      drain();
      if (split_due()) rotate();
      if (session_.flush_if_due(hx::realtime_ns()) || session_.statistics().chunks != chunks_logged) {
        chunks_logged = session_.statistics().chunks;
        spdlog::debug("flushed: {} messages in the file, {} bytes", session_.statistics().messages_in_file,
                      session_.statistics().file_bytes);
      }
      const int64_t now = hx::monotonic_ns();
      if (now >= next_progress_ns) {
        next_progress_ns += 1'000'000'000;
        publish_metrics();
        if (options_.progress) print_progress(false);
      }
    }
    apply_discovery();
    drain();
    publish_metrics();
    if (options_.progress) print_progress(true);
  }

  uint64_t dropped() const { return observer_.samples_lost(); }

 private:
  bool selected(const std::string& topic) const {
    return hx::recorder::topic_selected(topic, options_.topics) &&
           (options_.exclude.empty() || !hx::recorder::topic_selected(topic, options_.exclude));
  }

  // The readers of the --topics that name a topic of the contract (no glob),
  // opened before any writer is discovered, with the QoS its writers offer:
  // a reader opened on discovery matches the writer some milliseconds after
  // it began, and a 1 kHz device's first states were lost (115-226 of
  // them with two platforms on 2 cores), so that a replay from the
  // recording could not be exact. Other topics are opened on discovery.
  void open_contract_topics() {
    for (const std::string& topic : options_.topics) {
      if (topic.find_first_of("*?[") != std::string::npos || !selected(topic)) continue;
      const hx::TopicInfo* info = hx::find_topic(topic);
      if (!info || hx::is_topic_pattern(topic)) continue;
      const auto qos = observer_.participant().writer_qos(std::string(info->qos_profile));
      const bool reliable = qos.reliability().kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
      const bool transient_local = qos.durability().kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
      reader_for(topic, std::string(info->type_name), reliable, transient_local);
    }
  }

  void apply_discovery() {
    for (const hx::EndpointInfo& e : observer_.writer_events()) {
      if (!selected(e.topic)) continue;
      if (!e.alive) continue;  // its channel stays; a restarted writer has a new GUID
      known_writers_[e.guid] = hx::recorder::describe(e);  // its QoS: hx/recorder/recorded_qos.h
      const hx::ObservedReader* reader = reader_for(e.topic, e.type, e.reliable, e.transient_local);
      if (!reader) continue;
      const WriterDescription& w = known_writers_[e.guid];
      // The channel is created now, before any sample (also when no sample comes).
      attach(*reader, w);
    }
  }

  // The observer's reader of (topic, reliability, durability): every writer
  // with that QoS. nullptr when DDS refuses it (reported once).
  const hx::ObservedReader* reader_for(const std::string& topic, const std::string& type, bool reliable,
                                       bool transient_local) {
    const std::size_t readers_before = observer_.reader_count();
    try {
      const hx::ObservedReader& reader = observer_.open(topic, type, reliable, transient_local);
      if (observer_.reader_count() > readers_before)
        spdlog::info("recording {} ({}, {}, {})", topic, type, reliable ? "reliable" : "best effort",
                     transient_local ? "transient local" : "volatile");
      return &reader;
    } catch (const std::exception& e) {
      // E.g. a second type on the same topic name.
      if (failed_topics_.insert(topic + "|" + type).second)
        node_.report_error("cannot record '" + topic + "' (" + type + "): " + e.what());
      return nullptr;
    }
  }

  RecordingSession::WriterId attach(const hx::ObservedReader& reader, const WriterDescription& w) {
    const RecordingSession::WriterId id = session_.add_writer(w);
    rtps::GUID_t guid = guid_from_string(w.guid);
    auto& writers = writers_of_reader_[reader.id];
    for (auto& [g, existing] : writers)
      if (g == guid) return existing;
    writers.emplace_back(guid, id);
    return id;
  }

  static rtps::GUID_t guid_from_string(const std::string& text) {
    rtps::GUID_t guid;
    // "prefix(24 hex)|entity(8 hex)"
    auto hex = [](char c) -> uint8_t {
      if (c >= '0' && c <= '9') return static_cast<uint8_t>(c - '0');
      return static_cast<uint8_t>(10 + (c | 0x20) - 'a');
    };
    if (text.size() != 33) return guid;
    for (int i = 0; i < 12; ++i) guid.guidPrefix.value[i] = static_cast<rtps::octet>(hex(text[2 * i]) << 4 | hex(text[2 * i + 1]));
    for (int i = 0; i < 4; ++i)
      guid.entityId.value[i] = static_cast<rtps::octet>(hex(text[25 + 2 * i]) << 4 | hex(text[26 + 2 * i]));
    return guid;
  }

  // The channel of the sample's writer; -1 when another reader records it.
  int64_t writer_of(const hx::ObservedReader& reader, const rtps::GUID_t& guid) {
    for (const auto& [g, id] : writers_of_reader_[reader.id])
      if (g == guid) return id == kOtherReader ? -1 : int64_t{id};
    const std::string text = hx::guid_to_string(guid);
    auto it = known_writers_.find(text);
    if (it == known_writers_.end()) {
      apply_discovery();  // the discovery event may still be queued
      it = known_writers_.find(text);
    }
    if (it != known_writers_.end() && it->second.topic == reader.topic) {
      if (it->second.reliable != reader.reliable || it->second.transient_local != reader.transient_local) {
        writers_of_reader_[reader.id].emplace_back(guid, kOtherReader);
        return -1;
      }
      return attach(reader, it->second);
    }
    // Not announced (yet): record it with what this reader knows.
    WriterDescription w;
    w.topic = reader.topic;
    w.type = reader.type;
    w.guid = text;
    w.reliable = reader.reliable;
    w.transient_local = reader.transient_local;
    known_writers_[text] = w;
    return attach(reader, w);
  }

  void drain() {
    observer_.take([this](const hx::ObservedReader& reader, const hx::ObservedSample& s) {
      const int64_t id = writer_of(reader, s.writer);
      if (id < 0) return true;
      try {
        session_.record(static_cast<RecordingSession::WriterId>(id), s.payload.bytes.data(), s.payload.bytes.size(),
                        s.receive_ns, s.source_ns);
      } catch (const std::exception& e) {
        node_.report_error(std::string("cannot write the recording: ") + e.what());
        node_.set_state(hx::NodeState::kFailed);
        hx::request_stop();
        return false;
      }
      return true;
    });
  }

  // Split recordings: a new file once this one holds --split-size bytes or
  // --split-duration seconds. Nothing is lost in between: the same thread
  // closes one file and opens the next between two takes.
  bool split_due() const {
    if (options_.split_size_bytes > 0 && session_.statistics().file_bytes >= options_.split_size_bytes) return true;
    return options_.split_duration_s > 0 &&
           hx::monotonic_ns() - file_started_ns_ >= static_cast<int64_t>(options_.split_duration_s * 1e9);
  }
  void rotate() {
    const std::string next = part_name(options_.split_stem, session_.files() + 1);
    try {
      session_.rotate(hx::recorder::McapWriter::openFile(next, options_.mcap));
      hx::recorder::KeyValueMap metadata = options_.metadata;
      metadata["part"] = std::to_string(session_.files());
      session_.mcap().addMetadata("hx.recording", metadata);
    } catch (const std::exception& e) {
      node_.report_error("cannot start " + next + ": " + e.what());
      node_.set_state(hx::NodeState::kFailed);
      hx::request_stop();
      return;
    }
    file_started_ns_ = hx::monotonic_ns();
    spdlog::info("recording to {} (part {})", next, session_.files());
    if (options_.progress) std::fprintf(stderr, "%srecording: now %s\n", isatty(2) ? "\n" : "", next.c_str());
  }

  void publish_metrics() {
    const auto& s = session_.statistics();
    messages_.set(s.messages);
    mbytes_.set(static_cast<double>(s.file_bytes) * 1e-6);
    topics_.set(s.topics);
    channels_.set(s.channels);
    dropped_.set(dropped());
    uint64_t missing = 0;
    for (const auto& w : session_.writers()) missing += w.seq.missing;
    seq_missing_.set(missing);
    in_file_.set(static_cast<double>(s.messages_in_file));
  }

  void print_progress(bool final_line) {
    const auto& s = session_.statistics();
    const bool tty = isatty(2);
    std::fprintf(stderr, "%srecording: %llu messages, %.2f MB, %u topics (%u writers), %llu dropped%s",
                 tty ? "\r" : "", static_cast<unsigned long long>(s.messages), s.file_bytes * 1e-6, s.topics,
                 s.channels, static_cast<unsigned long long>(dropped()), tty && !final_line ? "   " : "\n");
    std::fflush(stderr);
  }

  // Marks a writer that another reader (its own QoS) records.
  static constexpr RecordingSession::WriterId kOtherReader = 0xffffffffu;

  hx::NodeRuntime& node_;
  const RecorderOptions& options_;
  RecordingSession& session_;
  hx::Observer observer_;
  // Per reader (ObservedReader::id): the writers it records (a best-effort
  // reader also matches reliable writers; those belong to the reliable reader).
  std::map<uint32_t, std::vector<std::pair<rtps::GUID_t, RecordingSession::WriterId>>> writers_of_reader_;
  std::map<std::string, WriterDescription> known_writers_;
  std::set<std::string> failed_topics_;
  hx::Counter& messages_;
  hx::Gauge& mbytes_;
  hx::Gauge& topics_;
  hx::Gauge& channels_;
  hx::Counter& dropped_;
  hx::Counter& seq_missing_;
  hx::Gauge& in_file_;
  int64_t file_started_ns_ = hx::monotonic_ns();
};

void add_recorder_options(hx::CommandLine& app, RecorderOptions& o) {
  app.add_option("-o,--output", o.output, "MCAP file (default: hx-YYYYmmdd-HHMMSS.mcap in --output-dir)");
  app.add_option("--output-dir", o.output_dir, "Directory of the default file name, created if missing (default: current directory)");
  app.add_option("--topics", o.topics, "Topics to record (names or shell globs; default: all)");
  app.add_flag("--all", o.all, "Record every topic (the default; overrides --topics)");
  app.add_option("--exclude", o.exclude, "Topics not to record (names or shell globs)");
  app.add_option("--compression", o.compression, "Chunk compression: zstd, lz4 or none")->capture_default_str();
  app.add_option("--chunk-size", o.chunk_size_bytes, "Uncompressed bytes that close a chunk")
      ->capture_default_str()
      ->range(std::size_t{1024}, std::size_t{256} << 20);
  app.add_option("--flush-interval", o.flush_interval_s, "Seconds between chunk flushes (at most this much is lost on a crash)")
      ->capture_default_str()
      ->range(0.01, 60.0);
  app.add_flag("--progress", o.progress, "A progress line on stderr every second");
  app.add_option("--receive-priority", o.receive_priority,
                 "SCHED_FIFO priority of the threads that take samples off DDS (0: normal scheduling; the file's "
                 "thread keeps --priority)")
      ->capture_default_str()
      ->range(0, 99);
  app.add_option("--split-size", o.split_size_mb,
                 "Start a new file once this one holds this many MB (files NAME-0001.mcap, -0002, ...; 0: one file)")
      ->non_negative();
  app.add_option("--split-duration", o.split_duration_s, "Start a new file every this many seconds (0: one file)")
      ->non_negative();
}

/// What the options ask for, before DDS starts: the file names (and their
/// directories, made here) and the recording options. A bad value throws
/// ConfigError.
hx::recorder::RecordingOptions configure(RecorderOptions& o) {
  if (o.all) o.topics.clear();
  o.split_size_bytes = static_cast<uint64_t>(o.split_size_mb * 1e6);
  hx::recorder::RecordingOptions recording;
  const auto compression = hx::recorder::parseCompression(o.compression);
  if (!compression) throw hx::ConfigError("--compression: expected zstd, lz4 or none, got '" + o.compression + "'");
  recording.mcap.compression = *compression;
  recording.mcap.chunk_size_bytes = o.chunk_size_bytes;
  recording.flush_interval_ns = static_cast<int64_t>(o.flush_interval_s * 1e9);
  if (!o.output_dir.empty()) std::filesystem::create_directories(o.output_dir);
  if (o.output.empty()) o.output = default_file_name(o.output_dir);
  if (o.split_size_bytes > 0 || o.split_duration_s > 0) {
    o.split_stem = o.output.size() > 5 && o.output.substr(o.output.size() - 5) == ".mcap"
                       ? o.output.substr(0, o.output.size() - 5)
                       : o.output;
    o.output = part_name(o.split_stem, 1);
  }
  o.mcap = recording.mcap;
  if (const auto parent = std::filesystem::path(o.output).parent_path(); !parent.empty())
    std::filesystem::create_directories(parent);  // -o DIR/NAME.mcap: DIR is made as --output-dir is
  return recording;
}

/// The "hx.recording" metadata of every file of this recording.
hx::recorder::KeyValueMap recording_metadata(const hx::NodeRuntime& node, const RecorderOptions& o) {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  std::string patterns;
  for (const auto& t : o.topics) patterns += (patterns.empty() ? "" : " ") + t;
  return {{"recorder", node.name()},
          {"host", host},
          {"pid", std::to_string(getpid())},
          {"domain_id", std::to_string(node.options().domain.domain_id)},
          {"start_time_ns", std::to_string(hx::realtime_ns())},
          {"topics", patterns.empty() ? "*" : patterns}};
}

void print_summary(const RecorderOptions& o, const RecordingSession& session, uint64_t dropped) {
  const auto& s = session.statistics();
  spdlog::info("wrote {}: {} messages on {} topics ({} writers), {:.2f} MB, {} dropped by DDS", o.output, s.messages,
               s.topics, s.channels, s.file_bytes * 1e-6, dropped);
  if (session.files() > 1)
    std::fprintf(stderr, "hx_recorder: wrote %u files %s to %s: %llu messages on %u topics\n", session.files(),
                 part_name(o.split_stem, 1).c_str(), part_name(o.split_stem, session.files()).c_str(),
                 static_cast<unsigned long long>(s.messages), s.topics);
  else
    std::fprintf(stderr, "hx_recorder: wrote %s: %llu messages on %u topics, %.2f MB\n", o.output.c_str(),
                 static_cast<unsigned long long>(s.messages), s.topics, s.file_bytes * 1e-6);
  if (dropped > 0)
    std::fprintf(stderr,
                 "hx_recorder: %llu samples were lost before the recorder took them (best-effort writers; the "
                 "file's seq gaps show where: hx info)\n",
                 static_cast<unsigned long long>(dropped));
}

/// Records until SIGINT, SIGTERM or --duration.
int record(const hx::NodeOptions& node_options, RecorderOptions& o) {
  const hx::recorder::RecordingOptions recording = configure(o);
  hx::NodeRuntime node(node_options);
  RecordingSession session(hx::recorder::McapWriter::openFile(o.output, recording.mcap), recording);
  o.metadata = recording_metadata(node, o);
  hx::recorder::KeyValueMap first = o.metadata;
  if (!o.split_stem.empty()) first["part"] = "1";
  session.mcap().addMetadata("hx.recording", first);
  spdlog::info("recording to {} ({}, chunks of {} bytes, flushed every {} s)", o.output, o.compression,
               o.chunk_size_bytes, o.flush_interval_s);
  Recorder recorder(node, o, session);  // destroyed first: its readers before the file and the node
  recorder.run();
  session.close();
  print_summary(o, session, recorder.dropped());
  return 0;
}

// Keep what the recording path frees (chunk and compression buffers of a
// few MiB, the middleware's sample buffers): by default glibc returns
// blocks above a dynamic threshold to the system and takes them again on
// the next chunk, so the resident size swung by ~2 MB in a soak and each
// swing cost page faults in the path that takes the samples.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
}

}  // namespace

// Exit codes (run_node_main): 0 recorded; 2 a bad option value (e.g.
// --compression), before DDS starts; 1 cannot record (the output file or
// directory, DDS); 3 the shutdown overran its budget (NodeRuntime).
int main(int argc, char** argv) {
  hx::CommandLine app{"hx_recorder: records every topic of the domain (any type, raw CDR) into an MCAP file"};
  hx::NodeOptions node_options;
  node_options.name = "recorder";
  // Normal scheduling: with SCHED_FIFO 10 (its zstd compression and file
  // writes then preempt everything under normal scheduling, kernel workers
  // included) the platform's command timeouts rose from 5 to 323 in 36 s of
  // the simulated lab on 2 cores (docs/performance.md). --priority raises it.
  node_options.priority = 0;
  RecorderOptions o;
  hx::add_node_options(app, node_options);
  add_recorder_options(app, o);
  if (const std::optional<int> exit_code = app.parse(argc, argv)) return *exit_code;
  keep_freed_memory();
  hx::run_node_main("hx_recorder", [&] { return record(node_options, o); });
}
