// Which hx topics hx bridge advertises, and under which channel id: a topic
// is advertised when its first writer is discovered and unadvertised when
// its last writer goes. A topic that comes back with the same type keeps its
// id (the protocol allows it: same topic, encoding, schema name and schema).
// Only types with an hx IDL (omgidl schema) are advertised. No DDS here.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hx/bridge/protocol.h"

namespace hx::bridge {

/// The channel of `topic` carrying `dds_type` ("hx::CableState"), with the
/// omgidl schema the MCAP recordings carry; nullopt when hx has no IDL for it.
std::optional<Channel> make_channel(uint32_t id, const std::string& topic, const std::string& dds_type);

class ChannelTable {
 public:
  enum class Change { kNone, kAdvertised, kUnadvertised, kNoSchema, kTypeConflict };
  struct Result {
    Change change = Change::kNone;
    Channel channel;  // kAdvertised, kUnadvertised: the channel
  };

  /// A writer of `topic` appeared: kAdvertised for the topic's first writer.
  Result add_writer(const std::string& topic, const std::string& dds_type, const std::string& writer_guid);
  /// A writer went: kUnadvertised when it was the topic's last one.
  Result remove_writer(const std::string& writer_guid);

  /// The advertised channels, by id.
  std::vector<Channel> advertised() const;
  const Channel* find(uint32_t channel_id) const;
  const Channel* find_topic(const std::string& topic) const;
  std::string type_of(uint32_t channel_id) const;

 private:
  struct Entry {
    Channel channel;
    std::string dds_type;
    std::set<std::string> writers;
  };
  std::map<std::string, Entry> by_topic_;                 // every topic seen (advertised while it has writers)
  std::map<std::string, std::string> topic_of_writer_;    // writer guid -> topic
  uint32_t next_id_ = 1;
};

}  // namespace hx::bridge
