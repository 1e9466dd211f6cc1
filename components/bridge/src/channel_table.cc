#include "hx/bridge/channel_table.h"

#include "hx/idl_text.h"
#include "hx/recorder/recording.h"

namespace hx::bridge {

std::optional<Channel> make_channel(uint32_t id, const std::string& topic, const std::string& dds_type) {
  Channel c;
  c.id = id;
  c.topic = topic;
  c.schema_name = recorder::schema_name_of(dds_type);
  c.schema = self_contained_idl(c.schema_name);
  if (c.schema.empty()) return std::nullopt;
  return c;
}

ChannelTable::Result ChannelTable::add_writer(const std::string& topic, const std::string& dds_type,
                                              const std::string& writer_guid) {
  Result r;
  auto it = by_topic_.find(topic);
  if (it == by_topic_.end()) {
    auto channel = make_channel(next_id_, topic, dds_type);
    if (!channel) {
      r.change = Change::kNoSchema;
      return r;
    }
    ++next_id_;
    it = by_topic_.emplace(topic, Entry{*channel, dds_type, {}}).first;
  } else if (it->second.dds_type != dds_type) {
    if (!it->second.writers.empty()) {
      r.change = Change::kTypeConflict;
      r.channel = it->second.channel;
      return r;
    }
    // The topic came back with another type: a new channel id.
    auto channel = make_channel(next_id_, topic, dds_type);
    if (!channel) {
      r.change = Change::kNoSchema;
      return r;
    }
    ++next_id_;
    it->second = Entry{*channel, dds_type, {}};
  }
  const bool first = it->second.writers.empty();
  if (!it->second.writers.insert(writer_guid).second) return r;
  topic_of_writer_[writer_guid] = topic;
  if (first) {
    r.change = Change::kAdvertised;
    r.channel = it->second.channel;
  }
  return r;
}

ChannelTable::Result ChannelTable::remove_writer(const std::string& writer_guid) {
  Result r;
  const auto w = topic_of_writer_.find(writer_guid);
  if (w == topic_of_writer_.end()) return r;
  Entry& e = by_topic_.at(w->second);
  topic_of_writer_.erase(w);
  e.writers.erase(writer_guid);
  if (e.writers.empty()) {
    r.change = Change::kUnadvertised;
    r.channel = e.channel;
  }
  return r;
}

std::vector<Channel> ChannelTable::advertised() const {
  std::vector<Channel> out;
  for (const auto& [topic, e] : by_topic_)
    if (!e.writers.empty()) out.push_back(e.channel);
  return out;
}

const Channel* ChannelTable::find(uint32_t channel_id) const {
  for (const auto& [topic, e] : by_topic_)
    if (e.channel.id == channel_id && !e.writers.empty()) return &e.channel;
  return nullptr;
}

const Channel* ChannelTable::find_topic(const std::string& topic) const {
  const auto it = by_topic_.find(topic);
  return it == by_topic_.end() || it->second.writers.empty() ? nullptr : &it->second.channel;
}

std::string ChannelTable::type_of(uint32_t channel_id) const {
  for (const auto& [topic, e] : by_topic_)
    if (e.channel.id == channel_id) return e.dds_type;
  return "";
}

}  // namespace hx::bridge
