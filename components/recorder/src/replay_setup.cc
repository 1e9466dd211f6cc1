// What hx replay sends and compares: see replay_setup.h.
#include "hx/recorder/replay_setup.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "hx/core/security.h"
#include "hx/idl_text.h"
#include "hx/recorder/lockstep.h"
#include "hx/recorder/replay.h"

namespace hx::recorder {

namespace {

bool is_tool_role(const security::Role& role) { return role.name == "recorder" || role.name == "observer"; }

// --inputs-of NODE: what the node's role reads (components/core/src/topics.cc),
// of the devices named (--glove, --platform; none: of every instance).
std::vector<std::string> inputs_of(const std::string& node, const std::string& glove, const std::string& platform) {
  const security::Role* role = security::find_role(node_role_name(node));
  if (!role || role->subscribes.empty() || is_tool_role(*role)) {
    std::string known;
    for (const security::Role& r : security::roles())
      if (!r.subscribes.empty() && !is_tool_role(r) && r.name != "probe") known += (known.empty() ? "" : ", ") + r.name;
    throw ReplaySetupError(2, "--inputs-of '" + node + "': not a component that reads topics (known: " + known + ")");
  }
  return security::for_devices(*role, glove, platform).subscribes;
}

void check_options(const ReplaySelection& o) {
  if (o.lockstep && o.compare.empty())
    throw ReplaySetupError(2, "--lockstep needs --compare TOPICS: the outputs that answer each input");
  if (o.from_first_answer && !o.lockstep)
    throw ReplaySetupError(2, "--from-first-answer needs --lockstep (it skips inputs by their recorded answers)");
  if (!o.compare.empty() && o.loop) throw ReplaySetupError(2, "--compare and --loop: a comparison is one pass");
  for (const std::string& c : o.compare)
    if (topic_selected(c, o.topics) && !o.topics.empty())
      throw ReplaySetupError(2, c + " is both replayed (--topics) and compared (--compare)");
}

// The recorded writer of a channel; false (said in `log`) when it cannot be replayed.
bool channel_writer(McapReader& reader, const ChannelSummary& c, std::ostream& log, WriterDescription& w) {
  const Channel* channel = reader.channel(c.channel_id);
  if (!channel) return false;
  if (c.message_encoding != "cdr") {
    log << "hx replay: skipping " << c.topic << ": message encoding '" << c.message_encoding << "' is not cdr\n";
    return false;
  }
  try {
    w = writer_from_channel(c.topic, channel->metadata);
  } catch (const std::invalid_argument& e) {
    if (c.schema_name.empty()) {
      log << "hx replay: skipping " << c.topic << ": " << e.what() << " and no schema names the type\n";
      return false;
    }
    // Not written by hx_recorder: the type from the schema, default QoS.
    log << "hx replay: " << e.what() << "; replaying " << c.topic << " as " << c.schema_name
        << " with best-effort volatile QoS\n";
    w = WriterDescription{};
    w.topic = c.topic;
    w.type = c.schema_name;
  }
  return true;
}

std::string schema_of(const McapSummary& summary, const std::string& topic) {
  std::string type;
  for (const ChannelSummary& c : summary.channels)
    if (c.topic == topic && !c.schema_name.empty()) type = c.schema_name;
  return type;
}

// In --lockstep into a component that answers one of its outputs' answers
// (GuidedInput): the comparisons that guide it.
void find_guided_input(ComparisonSetup& setup, const std::map<std::string, OutputComparison*>& by_topic,
                       const ReplaySelection& o) {
  if (!o.lockstep) return;
  for (const GuidedInput& pattern : guided_inputs()) {
    if (pattern.node != node_role_name(o.inputs_of)) continue;
    for (const auto& [topic, comparison] : by_topic) {
      if (!topic_matches(pattern.guide_topic, topic)) continue;
      const GuidedInput g = pattern.for_guide(topic);
      const std::string ack_topic = g.ack_topic();
      if (!by_topic.count(ack_topic))
        throw ReplaySetupError(2, "--lockstep into " + g.node + ": compare " + ack_topic + " too (" + g.topic +
                                      " answers it)");
      setup.guided = std::make_shared<const GuidedInput>(g);
      setup.guide = comparison;
      setup.ack = by_topic.at(ack_topic);
    }
  }
}

}  // namespace

std::string node_role_name(std::string node) {
  if (node.rfind("hx_", 0) == 0) node = node.substr(3);
  return node;
}

std::vector<std::string> ReplayPlan::topics() const {
  std::vector<std::string> out;
  for (std::size_t id = 0; id < writers.size(); ++id)
    if (replays(static_cast<uint16_t>(id))) out.push_back(writers[id].topic);
  return out;
}

ReplayPlan plan_replay(McapReader& reader, const McapSummary& summary, const ReplaySelection& o, std::ostream& log) {
  const std::vector<std::string> selection =
      o.inputs_of.empty() ? o.topics : inputs_of(o.inputs_of, o.glove, o.platform);
  check_options(o);
  std::vector<std::string> exclude = o.exclude;
  exclude.insert(exclude.end(), o.compare.begin(), o.compare.end());  // outputs are never replayed
  exclude.push_back("hx/replay/*");  // a recorded replay's controls would drive this one

  ReplayPlan plan;
  plan.writers.resize(summary.channels.size() + 1);
  plan.replayed.assign(65536, false);
  plan.first_ns = UINT64_MAX;
  for (const ChannelSummary& c : summary.channels) {
    if (!topic_selected(c.topic, selection) || (!exclude.empty() && topic_selected(c.topic, exclude))) continue;
    WriterDescription w;
    if (!channel_writer(reader, c, log, w)) continue;
    if (c.channel_id >= plan.writers.size()) plan.writers.resize(c.channel_id + 1);
    plan.writers[c.channel_id] = w;
    plan.replayed[c.channel_id] = true;
    ++plan.channel_count;
    if (c.message_count > 0) {
      plan.first_ns = std::min(plan.first_ns, c.first_log_time_ns);
      plan.last_ns = std::max(plan.last_ns, c.last_log_time_ns);
      plan.total_messages += c.message_count;
    }
    if (c.message_count > 1 && c.last_log_time_ns > c.first_log_time_ns) {
      const double interval =
          (c.last_log_time_ns - c.first_log_time_ns) * 1e-9 / static_cast<double>(c.message_count - 1);
      plan.fastest_period_s = plan.fastest_period_s == 0.0 ? interval : std::min(plan.fastest_period_s, interval);
    }
  }
  if (plan.channel_count == 0 || plan.total_messages == 0)
    throw ReplaySetupError(1, "nothing to replay in " + o.file + (selection.empty() ? "" : " for the selected topics"));
  plan.start_log_ns = plan.first_ns + static_cast<uint64_t>(o.start_s * 1e9);
  if (plan.start_log_ns > plan.last_ns) {
    std::ostringstream m;
    m << "--start " << o.start_s << " s is past the end of the recording (" << (plan.last_ns - plan.first_ns) * 1e-9
      << " s)";
    throw ReplaySetupError(1, m.str());
  }
  if (o.end_s >= 0 && o.end_s < o.start_s) {
    std::ostringstream m;
    m << "--end " << o.end_s << " s is before --start " << o.start_s << " s";
    throw ReplaySetupError(2, m.str());
  }
  plan.end_log_ns =
      o.end_s >= 0 ? std::min(plan.last_ns, plan.first_ns + static_cast<uint64_t>(o.end_s * 1e9)) : plan.last_ns;
  return plan;
}

std::unique_ptr<ComparisonSetup> set_up_comparison(McapReader& reader, const McapSummary& summary,
                                                   const ReplayPlan& plan, const ReplaySelection& o) {
  if (o.compare.empty()) return nullptr;
  auto setup = std::make_unique<ComparisonSetup>();
  setup->types = std::make_shared<const IdlTypes>(IdlTypes::parse(all_idl()));
  std::vector<ToleranceRule> rules;
  try {
    for (const std::string& t : o.tolerances) rules.push_back(parse_tolerance_rule(t));
  } catch (const std::invalid_argument& e) {
    throw ReplaySetupError(2, std::string("--tolerance ") + e.what());
  }
  std::map<std::string, OutputComparison*> by_topic;
  for (const std::string& topic : o.compare) {
    const std::string type = schema_of(summary, topic);
    if (type.empty())
      throw ReplaySetupError(2, "--compare " + topic + ": not in " + o.file + " (or recorded without a schema)");
    try {
      setup->comparisons.push_back(std::make_unique<OutputComparison>(*setup->types, topic, type, rules));
    } catch (const std::invalid_argument& e) {
      throw ReplaySetupError(2, std::string("--compare ") + e.what());
    }
    setup->types_by_comparison.push_back(type);
    by_topic[topic] = setup->comparisons.back().get();
    const TopicInfo* info = find_topic(topic);  // the input of this very instance
    const std::string trigger = info && info->answers.answers_an_input() ? answered_topic(*info, topic)
                                                                         : output_contract(type)->echoed_topic;
    if (!setup->trigger.empty() && trigger != setup->trigger)
      throw ReplaySetupError(2, "--compare " + topic + " answers " + trigger + ", the others " + setup->trigger +
                                    ": compare the outputs of one input at a time");
    setup->trigger = trigger;
  }
  std::set<uint64_t> triggers;  // the inputs the recording holds
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    auto it = by_topic.find(m.channel->topic);
    if (it != by_topic.end()) it->second->add_recorded(m.data, m.size);
    uint64_t seq = 0;
    if (m.channel->topic == setup->trigger && read_header_seq(m.data, m.size, seq)) triggers.insert(seq);
    return true;
  });
  for (const auto& c : setup->comparisons) c->exclude_unless_input_in(triggers);
  const std::vector<std::string> replayed = plan.topics();
  if (o.lockstep && std::find(replayed.begin(), replayed.end(), setup->trigger) == replayed.end())
    throw ReplaySetupError(2, "--lockstep: the compared outputs answer " + setup->trigger +
                                  ", which is not replayed (select it with --topics or --inputs-of)");
  find_guided_input(*setup, by_topic, o);
  return setup;
}

}  // namespace hx::recorder
