// A deployment file (config/deploy/*.yaml): which nodes to start, with which
// arguments, from which directory. Read by `hx launch`.
#pragma once

#include <string>
#include <vector>

namespace hx::launch {

struct NodeSpec {
  std::string name;
  std::string command;            // a program next to hx, on PATH, or a path
  std::vector<std::string> args;
  bool required = true;
  double start_delay_s = 0.0;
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
