// hx_loop_latency RECORDING.mcap — the loops' hop latencies from a recording
// of the running lab, by the seq echoes, timed by the recorder's reception
// times (log_time): what a third observer on the same host sees.
//
//   platform  state k → the solver's command answering k (cable_state_seq)
//             that command → the gateway cycle that takes it (the next state)
//             state k → a command answering k with the scene's wrench for k
//               (wrench_fresh: the haptic chain)
//             effector k → the environment's wrench answering it (effector_seq)
//   glove     state k → the command answering it (glove_state_seq)
// and how many states were answered at all. Which output answers which input,
// and by which field, is the topic registry's (hx/core/topic_registry.h).
// Prints a table (or --json).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "hx/core/topics.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/recording.h"

namespace {

namespace topics = hx::topics;
using hx::recorder::MessageView;

template <class PubSubType>
bool decode(const MessageView& m, typename PubSubType::type& out) {
  static PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.size));
  std::copy(m.data, m.data + m.size, payload.data);
  payload.length = static_cast<uint32_t>(m.size);
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {
    return false;
  }
}

struct Hop {
  explicit Hop(std::string n) : name(std::move(n)) {}
  std::string name;
  std::vector<double> us;
  uint64_t of = 0;  // how many could have been answered
};

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1)];
}

// An output answering an input by its seq echo (the topic registry's hx::SeqEcho).
struct Answer {
  uint64_t time;  // log time
  uint64_t echo;  // the input's header.seq
};

// The recording's messages, by what answers what: those of the default
// devices (the glove "right", the platform "a").
class Hops {
  const std::string kState = topics::kCableState.of({});
  const std::string kCommand = topics::kCableCommand.of({});
  const std::string kWrench = topics::kWrenchRequest.of({});
  const std::string kGloveCommand = topics::kGloveCommand.of({});

 public:
  explicit Hops(uint64_t skip_ns) : skip_ns_(skip_ns) {}

  bool add(const MessageView& m) {
    if (first_ns_ == 0) first_ns_ = m.log_time_ns;
    if (m.log_time_ns < first_ns_ + skip_ns_) return true;
    const std::string& topic = m.channel->topic;
    uint64_t seq = 0, echo = 0;
    if (hx::recorder::read_header_seq(m.data, m.size, seq) && answered_.count(topic)) {
      logged_[topic][seq] = m.log_time_ns;
      if (topic == kState) state_times_.emplace_back(m.log_time_ns, seq);
    }
    const hx::TopicInfo* info = hx::find_topic(topic);
    if (!info || !info->answers.answers_an_input() ||
        !hx::recorder::read_echo_seq(m.data, m.size, info->answers.word_after_header, echo))
      return true;
    if (topic == kCommand) {
      if (decode<hx::CableCommandPubSubType>(m, command_)) commands_.push_back({{m.log_time_ns, echo}, command_.wrench_fresh()});
    } else if (Hop* hop = topic == kWrench ? &wrench
                          : topic == kGloveCommand ? &glove
                                                                : nullptr) {
      // As it came: an input logged after its answer is not counted.
      const auto& inputs = logged_[hx::answered_topic(*info, topic)];
      auto it = inputs.find(echo);
      if (it != inputs.end()) hop->us.push_back((m.log_time_ns - it->second) * 1e-3);
    }
    return true;
  }

  /// The hops of the platform's commands (once every message is in).
  std::vector<Hop*> finish() {
    answer.of = haptic.of = state_times_.size();
    wrench.of = logged_[topics::kCableEffector.of({})].size();
    const auto& state_time = logged_[kState];
    std::size_t next_state = 0;
    for (const Command& c : commands_) {
      auto it = state_time.find(c.answer.echo);
      if (it == state_time.end()) continue;
      const double us = (c.answer.time - it->second) * 1e-3;
      answer.us.push_back(us);
      if (c.fresh) haptic.us.push_back(us);
      while (next_state < state_times_.size() && state_times_[next_state].first <= c.answer.time) ++next_state;
      if (next_state < state_times_.size()) taken.us.push_back((state_times_[next_state].first - c.answer.time) * 1e-3);
    }
    taken.of = commands_.size();
    return {&answer, &taken, &haptic, &wrench, &glove};
  }

 private:
  struct Command {
    Answer answer;
    bool fresh;
  };
  // The inputs some output answers (the registry says which).
  static std::set<std::string> answered_inputs() {
    std::set<std::string> out;
    for (const hx::TopicInfo& t : hx::topic_registry())
      if (t.answers.answers_an_input()) out.emplace(hx::topic_for(t.answers.input_topic, {}));
    return out;
  }

  Hop answer{"cable state k -> command answering k"}, taken{"that command -> the gateway cycle taking it"},
      haptic{"cable state k -> command with the scene's wrench for k"}, wrench{"effector k -> wrench answering k"},
      glove{"glove state k -> command answering k"};
  const uint64_t skip_ns_;
  uint64_t first_ns_ = 0;
  const std::set<std::string> answered_ = answered_inputs();
  std::map<std::string, std::unordered_map<uint64_t, uint64_t>> logged_;  // input topic -> header.seq -> log time
  std::vector<std::pair<uint64_t, uint64_t>> state_times_;                // cable states (log time, seq), in order
  std::vector<Command> commands_;
  hx::CableCommand command_;
};

void print_json(const std::vector<Hop*>& hops) {
  std::printf("{");
  for (std::size_t i = 0; i < hops.size(); ++i) {
    Hop& h = *hops[i];
    const std::size_t n = h.us.size();
    std::printf("%s\"%s\":{\"count\":%zu,\"p50_us\":%.1f,\"p90_us\":%.1f,\"p99_us\":%.1f}", i ? "," : "",
                h.name.c_str(), n, percentile(h.us, 0.5), percentile(h.us, 0.9), percentile(h.us, 0.99));
  }
  std::printf("}\n");
}

void print_table(const std::vector<Hop*>& hops, const std::string& file, double skip_s) {
  std::printf("%s (reception times at the recorder; first %.0f s left out)\n", file.c_str(), skip_s);
  std::printf("| hop | count | p50 | p90 | p99 |\n|---|---|---|---|---|\n");
  for (Hop* h : hops) {
    const std::size_t n = h->us.size();
    const double p50 = percentile(h->us, 0.5), p90 = percentile(h->us, 0.9), p99 = percentile(h->us, 0.99);
    std::printf("| %s | %zu", h->name.c_str(), n);
    if (h->of > 0) std::printf(" of %llu", static_cast<unsigned long long>(h->of));
    std::printf(" | %.0f us | %.0f us | %.0f us |\n", p50, p90, p99);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hx_loop_latency: hop latencies of the glove and platform loops in a recording (seq echoes, "
               "recorder reception times)"};
  std::string file;
  double skip_s = 3.0;
  bool json = false;
  app.add_option("file", file, "MCAP recording (hx record, hx launch --record)")->required()->check(CLI::ExistingFile);
  app.add_option("--skip", skip_s, "Leave out the first S seconds (start-up)")->capture_default_str();
  app.add_flag("--json", json, "One JSON object instead of the table");
  CLI11_PARSE(app, argc, argv);

  hx::recorder::McapReader reader = hx::recorder::McapReader::openFile(file);
  Hops hops(static_cast<uint64_t>(skip_s * 1e9));
  reader.readMessages(hx::recorder::ReadOrder::kLogTime, [&](const MessageView& m) { return hops.add(m); });
  if (json)
    print_json(hops.finish());
  else
    print_table(hops.finish(), file, skip_s);
  return 0;
}
