#include "hx/recorder/topic_tables.h"

#include <map>
#include <set>
#include <stdexcept>

#include "hx/idl_text.h"

namespace hx::recorder {

namespace {

// The IDL types of each schema, parsed once per schema id; the built-in
// ones when a schema is not omgidl or does not parse.
class SchemaTypes {
 public:
  const IdlTypes& of(const Schema* schema) {
    if (!schema) return builtin();
    auto it = parsed_.find(schema->id);
    if (it != parsed_.end()) return it->second ? *it->second : builtin();
    std::unique_ptr<IdlTypes> types;
    if (schema->encoding == "omgidl") {
      try {
        auto parsed = std::make_unique<IdlTypes>(
            IdlTypes::parse(std::string(schema->data.begin(), schema->data.end())));
        if (parsed->has(schema->name)) types = std::move(parsed);
      } catch (const IdlError&) {
      }
    }
    const IdlTypes* result = types.get();
    parsed_[schema->id] = std::move(types);
    return result ? *result : builtin();
  }

 private:
  const IdlTypes& builtin() {
    if (!builtin_) builtin_ = std::make_unique<IdlTypes>(IdlTypes::parse(all_idl()));
    return *builtin_;
  }
  std::map<uint16_t, std::unique_ptr<IdlTypes>> parsed_;
  std::unique_ptr<IdlTypes> builtin_;
};

}  // namespace

std::vector<TopicTable> read_topic_tables(McapReader& reader, const std::vector<std::string>& topics) {
  const McapSummary summary = reader.summary();
  std::set<std::string> recorded;
  std::map<std::string, uint64_t> counts;
  for (const ChannelSummary& c : summary.channels) {
    recorded.insert(c.topic);
    counts[c.topic] += c.message_count;
  }
  std::set<std::string> wanted(topics.begin(), topics.end());
  for (const std::string& t : wanted) {
    if (recorded.count(t)) continue;
    std::string list;
    for (const std::string& r : recorded) list += (list.empty() ? "" : ", ") + r;
    throw std::invalid_argument("the recording has no topic '" + t + "' (it has: " + list + ")");
  }
  SchemaTypes schema_types;
  std::vector<TopicTable> tables;
  std::map<std::string, std::size_t> table_of_topic;
  constexpr std::size_t kNotWanted = ~std::size_t{0};
  std::map<uint16_t, std::size_t> table_of_channel;  // index into tables, or kNotWanted
  reader.readMessages(ReadOrder::kLogTime, [&](const MessageView& m) {
    auto found = table_of_channel.find(m.channel->id);
    if (found == table_of_channel.end()) {
      std::size_t index = kNotWanted;
      if (wanted.empty() || wanted.count(m.channel->topic)) {
        auto [at, added] = table_of_topic.emplace(m.channel->topic, tables.size());
        if (added) {
          TopicTable t;
          t.topic = m.channel->topic;
          t.type = m.schema ? m.schema->name : "";
          if (m.schema && m.channel->message_encoding == "cdr") {
            try {
              t.table = std::make_unique<CdrTable>(schema_types.of(m.schema), m.schema->name);
              t.table->reserve(counts[t.topic]);
              t.log_time_ns.reserve(counts[t.topic]);
            } catch (const IdlError& e) {
              t.first_error = e.what();
            }
          }
          tables.push_back(std::move(t));
        }
        index = at->second;
      }
      found = table_of_channel.emplace(m.channel->id, index).first;
    }
    if (found->second == kNotWanted) return true;
    TopicTable* table = &tables[found->second];
    if (!table->table) {
      ++table->undecoded;
      return true;
    }
    try {
      table->table->append(m.data, m.size);
      table->log_time_ns.push_back(m.log_time_ns);
    } catch (const IdlError& e) {
      if (table->undecoded++ == 0) table->first_error = e.what();
    }
    return true;
  });
  return tables;
}

}  // namespace hx::recorder
