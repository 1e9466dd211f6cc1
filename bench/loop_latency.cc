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
// and how many states were answered at all. Prints a table (or --json).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/glovePubSubTypes.h"
#include "hx/recorder/mcap_reader.h"

namespace {

template <class PubSubType>
bool decode(const hx::recorder::MessageView& m, typename PubSubType::type& out) {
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
  std::unordered_map<uint64_t, uint64_t> state_time, effector_time, glove_state_time;
  std::vector<std::pair<uint64_t, uint64_t>> state_times;  // (log time, seq), in order
  struct CommandSeen {
    uint64_t time, state_seq;
    bool fresh;
  };
  std::vector<CommandSeen> commands;
  Hop answer{"cable state k -> command answering k"}, taken{"that command -> the gateway cycle taking it"},
      haptic{"cable state k -> command with the scene's wrench for k"}, wrench{"effector k -> wrench answering k"},
      glove{"glove state k -> command answering k"};
  hx::CableState state;
  hx::CableCommand command;
  hx::EffectorState effector;
  hx::WrenchRequest request;
  hx::GloveState glove_state;
  hx::GloveCommand glove_command;
  uint64_t first_ns = 0;
  reader.readMessages(hx::recorder::ReadOrder::kLogTime, [&](const hx::recorder::MessageView& m) {
    if (first_ns == 0) first_ns = m.log_time_ns;
    if (m.log_time_ns < first_ns + static_cast<uint64_t>(skip_s * 1e9)) return true;
    const std::string& topic = m.channel->topic;
    if (topic == "hx/cable/state" && decode<hx::CableStatePubSubType>(m, state)) {
      state_time[state.header().seq()] = m.log_time_ns;
      state_times.emplace_back(m.log_time_ns, state.header().seq());
    } else if (topic == "hx/cable/command" && decode<hx::CableCommandPubSubType>(m, command)) {
      commands.push_back({m.log_time_ns, command.cable_state_seq(), command.wrench_fresh()});
    } else if (topic == "hx/cable/effector" && decode<hx::EffectorStatePubSubType>(m, effector)) {
      effector_time[effector.header().seq()] = m.log_time_ns;
    } else if (topic == "hx/cable/wrench_request" && decode<hx::WrenchRequestPubSubType>(m, request)) {
      auto it = effector_time.find(request.effector_seq());
      if (it != effector_time.end()) wrench.us.push_back((m.log_time_ns - it->second) * 1e-3);
    } else if (topic == "hx/glove/state" && decode<hx::GloveStatePubSubType>(m, glove_state)) {
      glove_state_time[glove_state.header().seq()] = m.log_time_ns;
    } else if (topic == "hx/glove/command" && decode<hx::GloveCommandPubSubType>(m, glove_command)) {
      auto it = glove_state_time.find(glove_command.glove_state_seq());
      if (it != glove_state_time.end()) glove.us.push_back((m.log_time_ns - it->second) * 1e-3);
    }
    return true;
  });
  answer.of = haptic.of = state_times.size();
  wrench.of = effector_time.size();
  std::size_t next_state = 0;
  for (const CommandSeen& c : commands) {
    auto it = state_time.find(c.state_seq);
    if (it == state_time.end()) continue;
    const double us = (c.time - it->second) * 1e-3;
    answer.us.push_back(us);
    if (c.fresh) haptic.us.push_back(us);
    while (next_state < state_times.size() && state_times[next_state].first <= c.time) ++next_state;
    if (next_state < state_times.size()) taken.us.push_back((state_times[next_state].first - c.time) * 1e-3);
  }
  taken.of = commands.size();
  std::vector<Hop*> hops = {&answer, &taken, &haptic, &wrench, &glove};
  if (json) {
    std::printf("{");
    for (std::size_t i = 0; i < hops.size(); ++i) {
      Hop& h = *hops[i];
      const std::size_t n = h.us.size();
      std::printf("%s\"%s\":{\"count\":%zu,\"p50_us\":%.1f,\"p90_us\":%.1f,\"p99_us\":%.1f}", i ? "," : "",
                  h.name.c_str(), n, percentile(h.us, 0.5), percentile(h.us, 0.9), percentile(h.us, 0.99));
    }
    std::printf("}\n");
    return 0;
  }
  std::printf("%s (reception times at the recorder; first %.0f s left out)\n", file.c_str(), skip_s);
  std::printf("| hop | count | p50 | p90 | p99 |\n|---|---|---|---|---|\n");
  for (Hop* h : hops) {
    const std::size_t n = h->us.size();
    const double p50 = percentile(h->us, 0.5), p90 = percentile(h->us, 0.9), p99 = percentile(h->us, 0.99);
    std::printf("| %s | %zu", h->name.c_str(), n);
    if (h->of > 0) std::printf(" of %llu", static_cast<unsigned long long>(h->of));
    std::printf(" | %.0f us | %.0f us | %.0f us |\n", p50, p90, p99);
  }
  return 0;
}
