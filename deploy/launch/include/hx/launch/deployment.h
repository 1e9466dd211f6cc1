// A deployment file (config/deploy/*.yaml): which nodes to start, with which
// arguments, from which directory. Read by `hx launch`.
#pragma once

#include <string>
#include <vector>

#include "hx/launch/restart.h"

namespace hx::launch {

struct NodeSpec {
  std::string name;
  std::string command;            // a program next to hx, on PATH, or a path
  std::vector<std::string> args;
  double start_delay_s = 0.0;
  /// What the supervisor does when the process ends (keys restart,
  /// max_restarts, restart_window_s).
  RestartPolicy restart;
  /// When the node stops for good (not restarted, or given up), stop the
  /// whole deployment. Off by default: the device gateways hold their safe
  /// outputs while a peer is down, so the rest goes on. (`required` is the
  /// older name of this key.)
  bool stop_on_exit = false;
};

struct Deployment {
  std::string name;
  std::string working_directory;  // absolute or relative to the caller's; the nodes start there
  std::vector<NodeSpec> nodes;
};

/// Where a command is found: a path as given; else next to the hx
/// executable (`binary_directory`) when there; else the bare name (PATH).
std::string resolve_command(const std::string& command, const std::string& binary_directory);

/// Reads a deployment file. Throws hx::ConfigError naming file:line:key for
/// a bad key, a duplicate node name, a missing working directory or a
/// command that is not an executable next to hx.
Deployment load_deployment(const std::string& file, const std::string& binary_directory);

}  // namespace hx::launch
