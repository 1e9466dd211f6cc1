// hx info FILE: what an MCAP recording holds (duration, topics, types, writers,
// message counts, rates, size, compression) and every problem found, each with
// its byte offset. A damaged file is read as far as it can be and reported;
// the exit code is 0 for a complete, valid file, 1 when there were problems
// (the recovered content is still printed), 2 when the file cannot be opened.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "cli.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/recording.h"

namespace hx::cli {

namespace {

using recorder::McapDiagnostic;
using recorder::McapReader;

struct InfoOptions {
  std::string file;
  bool json = false;
  bool fast = false;
};

struct RecordedTopic {
  std::string type;
  std::set<std::string> writers;
  uint64_t messages = 0;
  uint64_t first_ns = 0;
  uint64_t last_ns = 0;
  std::string qos;
  uint64_t seq_gaps = 0;
  uint64_t seq_missing = 0;
  bool seq_known = false;
  uint64_t silences = 0;          // a writer silent for > max(250 ms, 5 periods): a gap in time
  uint64_t longest_silence_ms = 0;
  bool silences_known = false;    // older recordings carry no silence statistics
};

std::string utc_time(uint64_t ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[64];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S", &utc);
  char out[80];
  std::snprintf(out, sizeof(out), "%s.%03u UTC", text, static_cast<unsigned>((ns / 1'000'000) % 1000));
  return out;
}

std::string human_bytes(uint64_t bytes) {
  char text[32];
  if (bytes >= 1'000'000'000) std::snprintf(text, sizeof(text), "%.2f GB", bytes * 1e-9);
  else if (bytes >= 1'000'000) std::snprintf(text, sizeof(text), "%.2f MB", bytes * 1e-6);
  else if (bytes >= 1'000) std::snprintf(text, sizeof(text), "%.1f kB", bytes * 1e-3);
  else std::snprintf(text, sizeof(text), "%llu B", static_cast<unsigned long long>(bytes));
  return text;
}

double rate_hz(const RecordedTopic& t) {
  if (t.messages < 2 || t.last_ns <= t.first_ns) return 0.0;
  return static_cast<double>(t.messages - 1) / ((t.last_ns - t.first_ns) * 1e-9);
}

// "gaps=1 missing=3" from the recorder's per-writer statistics record.
uint64_t field_of(const std::string& text, const std::string& key, bool& found) {
  const std::string needle = " " + key + "=";
  const auto at = text.find(needle);
  if (at == std::string::npos) return 0;
  found = true;
  return std::strtoull(text.c_str() + at + needle.size(), nullptr, 10);
}

// hx info DIR: the recordings in a folder (e.g. the parts of a split
// recording), in the order of their first message, with the gap between one
// file's last message and the next one's first.
int run_info_directory(const InfoOptions& o) {
  struct Entry {
    std::string path;
    uint64_t size = 0;
    recorder::McapSummary summary;
    bool ok = false;
    std::size_t problems = 0;
  };
  std::vector<Entry> entries;
  for (const auto& item : std::filesystem::directory_iterator(o.file)) {
    if (!item.is_regular_file() || item.path().extension() != ".mcap") continue;
    Entry e;
    e.path = item.path().string();
    e.size = item.file_size();
    try {
      McapReader reader = McapReader::openFile(e.path);
      if (!o.fast) reader.validate();
      e.summary = reader.summary();
      e.ok = reader.ok() && reader.isIndexed();
      e.problems = reader.diagnostics().size();
    } catch (const std::exception& ex) {
      std::cerr << "hx info: " << ex.what() << "\n";
    }
    entries.push_back(std::move(e));
  }
  if (entries.empty()) {
    std::cerr << "hx info: no .mcap file in " << o.file << "\n";
    return 2;
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.summary.message_start_time_ns != b.summary.message_start_time_ns
               ? a.summary.message_start_time_ns < b.summary.message_start_time_ns
               : a.path < b.path;
  });
  uint64_t messages = 0, bytes = 0;
  bool all_ok = true;
  for (const Entry& e : entries) {
    messages += e.summary.message_count;
    bytes += e.size;
    all_ok = all_ok && e.ok;
  }
  const uint64_t first = entries.front().summary.message_start_time_ns;
  uint64_t last = 0;
  for (const Entry& e : entries) last = std::max(last, e.summary.message_end_time_ns);
  auto gap_s = [&](std::size_t i) {
    if (i == 0) return 0.0;
    const auto& prev = entries[i - 1].summary;
    const auto& cur = entries[i].summary;
    return cur.message_start_time_ns > prev.message_end_time_ns
               ? (cur.message_start_time_ns - prev.message_end_time_ns) * 1e-9
               : -((prev.message_end_time_ns - cur.message_start_time_ns) * 1e-9);  // overlap
  };
  if (o.json) {
    std::ostringstream out;
    out << "{\"directory\":\"" << json_escape(o.file) << "\",\"ok\":" << (all_ok ? "true" : "false")
        << ",\"messages\":" << messages << ",\"size_bytes\":" << bytes << ",\"start_ns\":" << first
        << ",\"end_ns\":" << last << ",\"files\":[";
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Entry& e = entries[i];
      out << (i ? "," : "") << "{\"file\":\"" << json_escape(e.path) << "\",\"ok\":" << (e.ok ? "true" : "false")
          << ",\"messages\":" << e.summary.message_count << ",\"start_ns\":" << e.summary.message_start_time_ns
          << ",\"end_ns\":" << e.summary.message_end_time_ns << ",\"size_bytes\":" << e.size
          << ",\"gap_before_s\":" << gap_s(i) << ",\"problems\":" << e.problems << "}";
    }
    out << "]}\n";
    std::cout << out.str();
    return all_ok ? 0 : 1;
  }
  std::printf("directory:    %s\n", o.file.c_str());
  std::printf("files:        %zu (%s)\n", entries.size(), human_bytes(bytes).c_str());
  std::printf("messages:     %llu\n", static_cast<unsigned long long>(messages));
  std::printf("span:         %s .. %s (%.3f s)\n\n", utc_time(first).c_str(), utc_time(last).c_str(),
              last > first ? (last - first) * 1e-9 : 0.0);
  std::printf("  %-44s %-10s %-27s %10s %10s %10s %12s\n", "FILE", "STATUS", "START", "DURATION", "MESSAGES", "SIZE",
              "GAP BEFORE");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const auto& m = e.summary;
    char gap[32] = "-";
    if (i > 0) std::snprintf(gap, sizeof(gap), "%.3f s", gap_s(i));
    std::printf("  %-44s %-10s %-27s %8.3f s %10llu %10s %12s\n",
                std::filesystem::path(e.path).filename().string().c_str(),
                e.ok ? "ok" : (e.summary.message_count ? "recovered" : "damaged"),
                m.message_count ? utc_time(m.message_start_time_ns).c_str() : "-",
                m.message_end_time_ns > m.message_start_time_ns ? (m.message_end_time_ns - m.message_start_time_ns) * 1e-9
                                                                : 0.0,
                static_cast<unsigned long long>(m.message_count), human_bytes(e.size).c_str(), gap);
  }
  if (!all_ok) std::printf("\nsome files have problems: hx info FILE for each (hx recover FILE -o FIXED.mcap)\n");
  return all_ok ? 0 : 1;
}

/// The recording's channels grouped by topic, with the recorder's per-writer
/// sequence and silence figures (its hx.recorder.writers metadata).
std::map<std::string, RecordedTopic> collect_topics(McapReader& reader, const recorder::McapSummary& summary,
                                                const std::vector<recorder::Metadata>& metadata) {
  std::map<std::string, RecordedTopic> topics;
  std::map<uint16_t, std::string> topic_of_channel;
  for (const recorder::ChannelSummary& c : summary.channels) {
    RecordedTopic& t = topics[c.topic];
    topic_of_channel[c.channel_id] = c.topic;
    const recorder::Channel* channel = reader.channel(c.channel_id);
    std::string type = c.schema_name;
    if (channel) {
      auto it = channel->metadata.find(recorder::metadata_key::kType);
      if (it != channel->metadata.end()) type = recorder::schema_name_of(it->second);
      auto guid = channel->metadata.find(recorder::metadata_key::kWriterGuid);
      t.writers.insert(guid != channel->metadata.end() ? guid->second : std::to_string(c.channel_id));
      auto rel = channel->metadata.find(recorder::metadata_key::kReliability);
      auto dur = channel->metadata.find(recorder::metadata_key::kDurability);
      if (rel != channel->metadata.end() && dur != channel->metadata.end() && t.qos.empty())
        t.qos = rel->second + "," + dur->second;
    }
    if (t.type.empty()) t.type = type.empty() ? "(" + c.message_encoding + ", no schema)" : type;
    if (c.message_count > 0) {
      t.first_ns = t.messages == 0 ? c.first_log_time_ns : std::min(t.first_ns, c.first_log_time_ns);
      t.last_ns = std::max(t.last_ns, c.last_log_time_ns);
    }
    t.messages += c.message_count;
  }
  for (const recorder::Metadata& m : metadata) {
    if (m.name != "hx.recorder.writers") continue;
    for (const auto& [key, text] : m.metadata) {
      if (key.rfind("channel ", 0) != 0) continue;
      const auto id = static_cast<uint16_t>(std::strtoul(key.c_str() + 8, nullptr, 10));
      auto it = topic_of_channel.find(id);
      if (it == topic_of_channel.end()) continue;
      RecordedTopic& t = topics[it->second];
      bool found = false;
      t.seq_gaps += field_of(text, "gaps", found);
      t.seq_missing += field_of(text, "missing", found);
      t.seq_known = t.seq_known || found;
      bool silence_found = false;
      t.silences += field_of(text, "silences", silence_found);
      t.longest_silence_ms = std::max(t.longest_silence_ms, field_of(text, "longest_silence_ms", silence_found));
      t.silences_known = t.silences_known || silence_found;
    }
  }
  return topics;
}

/// `hx info --json`: one line.
std::string info_json(const std::string& file, long long size_bytes, McapReader& reader,
                      const recorder::McapSummary& summary, const std::map<std::string, RecordedTopic>& topics,
                      const std::string& compressions, double duration_s) {
  const bool ok = reader.ok() && reader.isIndexed();
  const std::vector<McapDiagnostic>& diagnostics = reader.diagnostics();
  std::ostringstream out;
  out << "{\"file\":\"" << json_escape(file) << "\",\"size_bytes\":" << size_bytes << ",\"ok\":" << (ok ? "true" : "false")
      << ",\"indexed\":" << (reader.isIndexed() ? "true" : "false")
      << (reader.isIndexed() ? "" : ",\"hint\":\"hx recover FILE -o FIXED.mcap\"") << ",\"profile\":\"" << json_escape(summary.profile)
      << "\",\"messages\":" << summary.message_count << ",\"chunks\":" << summary.chunk_count
      << ",\"duration_s\":" << duration_s << ",\"start_ns\":" << summary.message_start_time_ns
      << ",\"end_ns\":" << summary.message_end_time_ns << ",\"compression\":\"" << compressions << "\",\"topics\":[";
  bool first = true;
  for (const auto& [name, t] : topics) {
    out << (first ? "" : ",") << "{\"topic\":\"" << json_escape(name) << "\",\"type\":\"" << json_escape(t.type)
        << "\",\"writers\":" << t.writers.size() << ",\"messages\":" << t.messages << ",\"rate_hz\":" << rate_hz(t)
        << ",\"qos\":\"" << t.qos << "\"";
    if (t.seq_known) out << ",\"seq_gaps\":" << t.seq_gaps << ",\"seq_missing\":" << t.seq_missing;
    if (t.silences_known) out << ",\"silences\":" << t.silences << ",\"longest_silence_ms\":" << t.longest_silence_ms;
    out << "}";
    first = false;
  }
  out << "],\"diagnostics\":[";
  first = true;
  for (const McapDiagnostic& d : diagnostics) {
    out << (first ? "" : ",") << "{\"severity\":\""
        << (d.severity == McapDiagnostic::Severity::kError ? "error" : "warning") << "\",\"offset\":" << d.offset
        << ",\"message\":\"" << json_escape(d.message) << "\"}";
    first = false;
  }
  out << "]}\n";
  return out.str();
}

int run_info(const InfoOptions& o) {
  struct stat st {};
  if (stat(o.file.c_str(), &st) != 0) {
    std::cerr << "hx info: cannot open " << o.file << ": " << std::strerror(errno) << "\n";
    return 2;
  }
  if (S_ISDIR(st.st_mode)) return run_info_directory(o);
  std::unique_ptr<McapReader> reader;
  try {
    reader = std::make_unique<McapReader>(McapReader::openFile(o.file));
  } catch (const std::exception& e) {
    std::cerr << "hx info: " << e.what() << "\n";
    return 2;
  }
  if (!o.fast) {
    if (st.st_size > (256 << 20) && !o.json)
      std::cerr << "hx info: checking " << human_bytes(static_cast<uint64_t>(st.st_size))
                << " (every chunk's CRC; --fast skips this)...\n";
    reader->validate();
  }
  const recorder::McapSummary summary = reader->summary();

  const std::vector<recorder::Metadata> metadata = reader->readMetadata();
  const std::map<std::string, RecordedTopic> topics = collect_topics(*reader, summary, metadata);
  std::string compressions;
  for (const std::string& c : summary.compressions) compressions += (compressions.empty() ? "" : ", ") + (c.empty() ? std::string("none") : c);
  const double duration_s = summary.message_end_time_ns > summary.message_start_time_ns
                                ? (summary.message_end_time_ns - summary.message_start_time_ns) * 1e-9
                                : 0.0;
  const std::vector<McapDiagnostic>& diagnostics = reader->diagnostics();
  const bool ok = reader->ok() && reader->isIndexed();
  const char* status = reader->ok() ? (reader->isIndexed() ? "ok" : "recovered (no usable summary: file not closed?)")
                                    : "damaged (see diagnostics)";

  if (o.json) {
    std::cout << info_json(o.file, st.st_size, *reader, summary, topics, compressions, duration_s);
    return ok ? 0 : 1;
  }

  std::printf("file:         %s\n", o.file.c_str());
  std::printf("size:         %s (%lld bytes)\n", human_bytes(static_cast<uint64_t>(st.st_size)).c_str(),
              static_cast<long long>(st.st_size));
  std::printf("status:       %s\n", status);
  std::printf("profile:      %s (library %s)\n", summary.profile.empty() ? "-" : summary.profile.c_str(),
              summary.library.empty() ? "-" : summary.library.c_str());
  std::printf("compression:  %s (%u chunks)\n", compressions.empty() ? "-" : compressions.c_str(), summary.chunk_count);
  if (summary.message_count > 0) {
    std::printf("duration:     %.3f s\n", duration_s);
    std::printf("start:        %s\n", utc_time(summary.message_start_time_ns).c_str());
    std::printf("end:          %s\n", utc_time(summary.message_end_time_ns).c_str());
  } else {
    std::printf("duration:     - (no messages)\n");
  }
  std::printf("messages:     %llu\n", static_cast<unsigned long long>(summary.message_count));
  std::printf("topics:       %zu (%zu channels, %zu metadata records)\n", topics.size(), summary.channels.size(),
              metadata.size());
  if (!topics.empty()) {
    std::printf("\n  %-30s %-24s %7s %9s %10s %-26s %-22s %s\n", "TOPIC", "TYPE", "WRITERS", "MESSAGES", "RATE (Hz)",
                "QOS", "SEQ GAPS", "SILENCES (longest)");
    for (const auto& [name, t] : topics) {
      char gaps[48] = "-";
      if (t.seq_known)
        std::snprintf(gaps, sizeof(gaps), "%llu (%llu missing)", static_cast<unsigned long long>(t.seq_gaps),
                      static_cast<unsigned long long>(t.seq_missing));
      char silences[48] = "-";
      if (t.silences_known && t.silences > 0)
        std::snprintf(silences, sizeof(silences), "%llu (%.2f s)", static_cast<unsigned long long>(t.silences),
                      1e-3 * static_cast<double>(t.longest_silence_ms));
      else if (t.silences_known)
        std::snprintf(silences, sizeof(silences), "0");
      std::printf("  %-30s %-24s %7zu %9llu %10.1f %-26s %-22s %s\n", name.c_str(), t.type.c_str(), t.writers.size(),
                  static_cast<unsigned long long>(t.messages), rate_hz(t), t.qos.empty() ? "-" : t.qos.c_str(), gaps,
                  silences);
    }
  }
  if (!diagnostics.empty()) {
    std::printf("\ndiagnostics (%zu):\n", diagnostics.size());
    for (const McapDiagnostic& d : diagnostics) std::printf("  %s\n", d.toString().c_str());
  }
  if (!reader->isIndexed())
    std::printf("\nno summary: Foxglove's indexed reader will refuse this file. Write a fixed copy, every complete "
                "message kept:\n  hx recover %s -o FIXED.mcap\n", o.file.c_str());
  std::fflush(stdout);
  return ok ? 0 : 1;
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Summarise an MCAP recording (or a folder of them, in order) and report any damage with its byte offset");
  cmd->add_option("file", options->file, "MCAP file, or a folder of them (e.g. the parts of a split recording)")
      ->required();
  cmd->add_flag("--json", options->json, "One JSON object instead of text");
  cmd->add_flag("--fast", options->fast, "Trust the summary: skip the check of every chunk");
  cmd->callback([options] { exit_code() = run_info(*options); });
}

}  // namespace hx::cli
