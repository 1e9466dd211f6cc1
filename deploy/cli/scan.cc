#include "scan.h"

#include <iomanip>
#include <sstream>

namespace hx::cli {

void apply_discovery(const std::vector<EndpointInfo>& events, const std::string& own_prefix,
                     std::map<std::string, TopicSeen>& topics) {
  for (const EndpointInfo& e : events) {
    if (e.participant_guid_prefix == own_prefix) continue;
    TopicSeen& t = topics[e.topic];
    t.type = e.type;
    auto& set = e.is_writer ? t.writers : t.readers;
    if (e.alive) {
      set.insert(e.guid);
      if (e.is_writer) {
        t.any_reliable_writer = t.any_reliable_writer || e.reliable;
        t.any_transient_local_writer = t.any_transient_local_writer || e.transient_local;
      }
    } else {
      set.erase(e.guid);
    }
  }
}

std::string own_guid_prefix(Participant& participant) {
  std::ostringstream out;
  out << std::hex << std::setfill('0');
  for (auto b : participant.dds().guid().guidPrefix.value) out << std::setw(2) << static_cast<int>(b);
  return out.str();
}

}  // namespace hx::cli
