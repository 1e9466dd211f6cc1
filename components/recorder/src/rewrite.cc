// Rewriting recordings (hx recover, hx cut, hx merge): see rewrite.h.
#include "hx/recorder/rewrite.h"

#include <algorithm>
#include <deque>
#include <map>
#include <memory>
#include <tuple>
#include <unordered_map>

#include "hx/recorder/recording.h"
#include "hx/recorder/replay.h"

namespace hx::recorder {

namespace {

// The same sample recorded by two hosts' recorders.
struct SampleKey {
  uint16_t channel;
  uint32_t size;
  uint64_t publish_time_ns;
  uint64_t payload_hash;
  bool operator==(const SampleKey& o) const {
    return channel == o.channel && size == o.size && publish_time_ns == o.publish_time_ns &&
           payload_hash == o.payload_hash;
  }
};
struct SampleKeyHash {
  std::size_t operator()(const SampleKey& k) const {
    return static_cast<std::size_t>(k.payload_hash ^ (k.publish_time_ns * 0x9E3779B97F4A7C15ull) ^ k.channel);
  }
};

uint64_t fnv1a(const std::vector<uint8_t>& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint8_t b : bytes) h = (h ^ b) * 0x100000001b3ull;
  return h;
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// The recorder's per-writer statistics, computed again for the output's
// channels (the inputs' refer to their own channel ids, and a cut or a merge
// changes what the file holds).
struct OutputChannel {
  std::string topic;
  bool hx_type = false;  // starts with SampleHeader: header.seq is counted
  bool has_header_seq = false;
  SeqStatistics seq;
  SilenceStatistics silence;
};

}  // namespace

std::pair<uint64_t, uint64_t> log_time_span(const std::vector<McapReader*>& inputs) {
  uint64_t first = UINT64_MAX, last = 0;
  for (McapReader* reader : inputs) {
    const McapSummary summary = reader->summary();
    if (summary.message_count == 0) continue;
    first = std::min(first, summary.message_start_time_ns);
    last = std::max(last, summary.message_end_time_ns);
  }
  return first == UINT64_MAX ? std::make_pair(uint64_t{0}, uint64_t{0}) : std::make_pair(first, last);
}

RewriteReport rewrite_recordings(const std::vector<McapReader*>& inputs, const std::vector<std::string>& paths,
                                 McapWriter& out, const RewriteOptions& options,
                                 const std::function<void(uint64_t, uint64_t)>& progress) {
  RewriteReport report;
  report.inputs.resize(inputs.size());
  uint64_t total = 0;

  // Schemas and channels: one output record per distinct input record.
  std::map<std::tuple<std::string, std::string, std::vector<uint8_t>>, uint16_t> schema_ids;
  std::map<std::tuple<std::string, std::string, uint16_t, KeyValueMap>, uint16_t> channel_ids;
  std::vector<OutputChannel> outputs(1);  // by output channel id
  std::vector<std::vector<uint16_t>> channel_map(inputs.size());  // [input][input channel id] -> output id (0: skip)
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    McapReader& reader = *inputs[i];
    RewriteInputReport& in = report.inputs[i];
    in.path = i < paths.size() ? paths[i] : std::string();
    in.indexed = reader.isIndexed();
    total += reader.summary().message_count;
    channel_map[i].assign(65536, 0);
    for (const Channel& c : reader.channels()) {
      if (c.id == 0 && c.topic.empty()) continue;
      if (!topic_selected(c.topic, options.topics) ||
          (!options.exclude.empty() && topic_selected(c.topic, options.exclude)))
        continue;
      uint16_t schema_id = 0;
      if (const Schema* s = c.schema_id ? reader.schema(c.schema_id) : nullptr) {
        auto [it, added] = schema_ids.try_emplace({s->name, s->encoding, s->data}, 0);
        if (added) {
          it->second = out.addSchema(s->name, s->encoding, s->data);
          ++report.schemas;
        }
        schema_id = it->second;
      }
      auto [it, added] = channel_ids.try_emplace({c.topic, c.message_encoding, schema_id, c.metadata}, 0);
      if (added) {
        it->second = out.addChannel(c.topic, c.message_encoding, schema_id, c.metadata);
        ++report.channels;
        if (outputs.size() <= it->second) outputs.resize(it->second + 1u);
        const auto type = c.metadata.find(metadata_key::kType);
        outputs[it->second].topic = c.topic;
        outputs[it->second].hx_type = type != c.metadata.end() && schema_name_of(type->second).rfind("hx::", 0) == 0;
      }
      channel_map[i][c.id] = it->second;
    }
    for (const Metadata& m : reader.readMetadata()) {
      if (m.name == kWriterStatisticsMetadata) continue;  // about the input's channels: computed again below
      out.addMetadata(m.name, m.metadata);
      ++report.metadata;
    }
  }

  // Every input read ahead on a thread of its own, merged by log time (ties: input order).
  std::vector<std::unique_ptr<MessagePrefetcher>> prefetchers;
  std::vector<uint64_t> read_counts(inputs.size(), 0), outside_counts(inputs.size(), 0);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    prefetchers.push_back(std::make_unique<MessagePrefetcher>(
        *inputs[i],
        [&, i](const MessageView& m) {
          ++read_counts[i];  // the reading thread of input i only
          const bool keep = channel_map[i][m.channel->id] != 0 && m.log_time_ns >= options.start_ns &&
                            m.log_time_ns <= options.end_ns;
          outside_counts[i] += !keep;
          return keep;
        },
        4096, std::size_t{64} << 20));
  }
  std::vector<const PrefetchedMessage*> heads(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) heads[i] = prefetchers[i]->next();

  const bool dedupe = options.drop_duplicates && inputs.size() > 1;
  std::unordered_map<SampleKey, std::size_t, SampleKeyHash> seen;  // -> the input that wrote it
  std::deque<std::pair<uint64_t, SampleKey>> seen_order;
  uint64_t done = 0, next_progress = 65536;
  for (;;) {
    std::size_t pick = inputs.size();
    for (std::size_t i = 0; i < inputs.size(); ++i)
      if (heads[i] && (pick == inputs.size() || heads[i]->log_time_ns < heads[pick]->log_time_ns)) pick = i;
    if (pick == inputs.size()) break;
    const PrefetchedMessage& m = *heads[pick];
    const uint16_t channel = channel_map[pick][m.channel_id];
    bool write = true;
    if (dedupe) {
      while (!seen_order.empty() && seen_order.front().first + options.duplicate_window_ns < m.log_time_ns) {
        seen.erase(seen_order.front().second);
        seen_order.pop_front();
      }
      // A repeat within one input is kept (it is what that recorder received).
      const SampleKey key{channel, static_cast<uint32_t>(m.bytes.size()), m.publish_time_ns, fnv1a(m.bytes)};
      const auto [it, added] = seen.try_emplace(key, pick);
      if (added) {
        seen_order.emplace_back(m.log_time_ns, key);
      } else if (it->second == pick) {
        // kept
      } else {
        write = false;
        ++report.inputs[pick].duplicates;
        ++report.duplicates;
      }
    }
    if (write) {
      out.writeMessage(channel, m.sequence, m.log_time_ns, m.publish_time_ns, m.bytes.data(), m.bytes.size());
      if (report.messages == 0) report.first_log_time_ns = m.log_time_ns;
      report.last_log_time_ns = m.log_time_ns;
      ++report.messages;
      ++report.inputs[pick].messages_written;
      OutputChannel& o = outputs[channel];
      uint64_t seq = 0;
      if (o.hx_type && read_header_seq(m.bytes.data(), m.bytes.size(), seq)) {
        o.has_header_seq = true;
        o.seq.add(seq);
      } else {
        ++o.seq.received;
      }
      o.silence.add(static_cast<int64_t>(m.log_time_ns));
    }
    heads[pick] = prefetchers[pick]->next();
    if (progress && ++done >= next_progress) {
      next_progress += 65536;
      progress(done, total);
    }
  }
  prefetchers.clear();  // joined: the counts are final

  KeyValueMap stats;
  for (std::size_t id = 1; id < outputs.size(); ++id) {
    const OutputChannel& o = outputs[id];
    stats["channel " + std::to_string(id)] =
        writer_statistics_text(o.topic, o.seq, o.has_header_seq, o.silence);
  }
  out.addMetadata(kWriterStatisticsMetadata, stats);
  KeyValueMap what{{"command", options.command}, {"inputs", joined(paths, "\n")}};
  if (options.start_ns > 0) what["start_ns"] = std::to_string(options.start_ns);
  if (options.end_ns != UINT64_MAX) what["end_ns"] = std::to_string(options.end_ns);
  if (!options.topics.empty()) what["topics"] = joined(options.topics, " ");
  if (!options.exclude.empty()) what["exclude"] = joined(options.exclude, " ");
  what["messages"] = std::to_string(report.messages);
  what["duplicates_dropped"] = std::to_string(report.duplicates);
  out.addMetadata("hx.rewrite", what);
  out.close();

  for (std::size_t i = 0; i < inputs.size(); ++i) {
    report.inputs[i].messages_read = read_counts[i];
    report.inputs[i].outside = outside_counts[i];
    report.inputs[i].diagnostics = inputs[i]->diagnostics();
  }
  if (progress) progress(done, total);
  return report;
}

}  // namespace hx::recorder
