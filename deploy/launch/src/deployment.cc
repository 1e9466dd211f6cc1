#include "hx/launch/deployment.h"

#include <unistd.h>

#include "hx/core/config.h"

namespace hx::launch {

std::string resolve_command(const std::string& command, const std::string& binary_directory) {
  if (command.find('/') != std::string::npos) return command;
  const std::string sibling = binary_directory + "/" + command;
  if (access(sibling.c_str(), X_OK) == 0) return sibling;
  return command;  // execvp searches PATH
}

Deployment load_deployment(const std::string& file, const std::string& binary_directory) {
  const ConfigNode root = load_config(file);
  root.expect_only_keys({"name", "description", "working_directory", "nodes"});
  Deployment deployment;
  deployment.name = root.get_or<std::string>("name", file);
  // Relative to the deployment file; the nodes' relative paths start there.
  std::string& working_directory = deployment.working_directory;
  working_directory = root.get_or<std::string>("working_directory", ".");
  if (working_directory.empty()) root.child("working_directory").fail("empty directory");
  if (working_directory[0] != '/') {
    const std::size_t slash = file.rfind('/');
    working_directory = (slash == std::string::npos ? std::string(".") : file.substr(0, slash)) + "/" + working_directory;
  }
  if (access(working_directory.c_str(), X_OK) != 0)
    root.child("working_directory").fail("no directory '" + working_directory + "'");
  const ConfigNode nodes = root.child("nodes");
  if (!nodes.is_sequence() || nodes.size() == 0) nodes.fail("expected a non-empty list of nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const ConfigNode n = nodes[i];
    n.expect_only_keys({"name", "command", "args", "start_delay_s", "restart", "max_restarts", "restart_window_s",
                        "stop_on_exit", "required"});
    NodeSpec spec;
    spec.name = n.get<std::string>("name");
    spec.command = n.get<std::string>("command");
    if (auto args = n.optional_child("args")) {
      if (!args->is_sequence()) args->fail("expected a list of arguments");
      for (std::size_t a = 0; a < args->size(); ++a) spec.args.push_back((*args)[a].as<std::string>());
    }
    spec.start_delay_s = n.get_in_range_or<double>("start_delay_s", 0.0, 60.0, 0.0);
    if (auto restart = n.optional_child("restart")) {
      try {
        spec.restart.mode = parse_restart_mode(restart->as<std::string>());
      } catch (const std::invalid_argument& e) {
        restart->fail(e.what());
      }
    }
    spec.restart.max_restarts = n.get_in_range_or<int>("max_restarts", 0, 1000, spec.restart.max_restarts);
    spec.restart.window_s = n.get_in_range_or<double>("restart_window_s", 1.0, 86400.0, spec.restart.window_s);
    if (n.optional_child("stop_on_exit") && n.optional_child("required"))
      n.child("required").fail("'required' is the older name of 'stop_on_exit': give one of them");
    spec.stop_on_exit = n.get_or<bool>("stop_on_exit", n.get_or<bool>("required", false));
    for (const NodeSpec& other : deployment.nodes)
      if (other.name == spec.name) n.child("name").fail("duplicate node name '" + spec.name + "'");
    const std::string resolved = resolve_command(spec.command, binary_directory);
    if (resolved.find('/') != std::string::npos && access(resolved.c_str(), X_OK) != 0)
      n.child("command").fail("no executable '" + spec.command + "' (looked in " + binary_directory + ")");
    deployment.nodes.push_back(std::move(spec));
  }
  return deployment;
}

}  // namespace hx::launch
