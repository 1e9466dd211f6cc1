// Discovery bookkeeping shared by hx topics / echo (and the recorder).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "hx/core/raw.h"

namespace hx::cli {

struct TopicSeen {
  std::string type;
  std::set<std::string> writers;   // GUIDs of live writers
  std::set<std::string> readers;   // GUIDs of live readers
  bool any_reliable_writer = false;
  bool any_transient_local_writer = false;
};

/// Applies discovery events, ignoring the endpoints of `own_prefix`.
void apply_discovery(const std::vector<EndpointInfo>& events, const std::string& own_prefix,
                     std::map<std::string, TopicSeen>& topics);

std::string own_guid_prefix(Participant& participant);

}  // namespace hx::cli
