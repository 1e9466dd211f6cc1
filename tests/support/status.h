// `hx status --json` of a domain, by component name, for the integration
// tests that judge a lab by its components' figures (supervisor_test,
// two_platforms_test).
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>

#include "support/child_process.h"

namespace hx::test {

/// Every component's status on `domain`, by its name; empty when hx status failed.
inline std::map<std::string, YAML::Node> status_by_name(int domain) {
  std::map<std::string, YAML::Node> out;
  int code = -1;
  const std::string text = run_capture(hx_command(domain, "status --json --timeout 1.5 2>/dev/null"), &code);
  if (code != 0) return out;
  const YAML::Node all = YAML::Load(text);
  for (std::size_t i = 0; i < all.size(); ++i) out[all[i]["component"].as<std::string>()] = all[i];
  return out;
}

/// A figure of a component's status (0 when it reports none).
inline double value_of(const YAML::Node& component, const std::string& name) {
  const YAML::Node v = component["values"][name];
  return v ? v.as<double>() : 0.0;
}

}  // namespace hx::test
