// The latest ComponentStatus of each node, as integration tests keep them
// (hx/diagnostics/status), and one named value of one node's.
#pragma once

#include <cmath>
#include <map>
#include <string>

#include "hx/diagnosticsPubSubTypes.h"

namespace hx::test {

/// Latest ComponentStatus per node name.
using LatestStatus = std::map<std::string, hx::ComponentStatus>;

/// The value `name` of `node`'s latest status (NaN when either is absent).
inline double status_value(const LatestStatus& status, const std::string& node, const std::string& name) {
  const auto it = status.find(node);
  if (it == status.end()) return std::nan("");
  for (const hx::NamedValue& v : it->second.values())
    if (v.name().to_string() == name) return v.value();
  return std::nan("");
}

}  // namespace hx::test
