// The simulated cable gateway's configuration for the tests that judge the
// closed loop between real processes (cable_scenario_test,
// two_platforms_test, two_people_test): config/cable/gateway.yaml on the
// lockstep clock. Why lockstep: cable_scenario_test's write_gateway_config.
#pragma once

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "support/child_process.h"

namespace hx::test {

/// config/cable/gateway.yaml with the platform path made absolute (the copy
/// is written elsewhere) and gateway.clock: lockstep.
inline YAML::Node lockstep_gateway_config() {
  YAML::Node root = YAML::LoadFile(source_dir() + "/config/cable/gateway.yaml");
  root["gateway"]["platform"] = source_dir() + "/config/cable/platform.yaml";
  root["gateway"]["clock"] = "lockstep";
  return root;
}

/// The tension solver of a lockstep loop: it waits for the environment's
/// wrench answering each state (not 500 us), and a stalled environment is
/// not taken for a gone one (free space) before 1 s. Logs to DIR/solver.log.
inline std::unique_ptr<ChildProcess> lockstep_solver(int domain, const std::string& dir) {
  return std::make_unique<ChildProcess>(
      "hx_tension_solver",
      std::vector<std::string>{"--wrench-budget-us", "50000", "--wrench-timeout-ms", "1000", "--log-level", "warn"},
      domain, dir + "/solver.log");
}

/// Writes `node` to `path`; returns the path.
inline std::string write_yaml(const YAML::Node& node, const std::string& path) {
  YAML::Emitter out;
  out << node;
  std::ofstream(path) << out.c_str() << "\n";
  return path;
}

}  // namespace hx::test
