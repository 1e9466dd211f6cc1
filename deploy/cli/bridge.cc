// hx bridge: serves the live domain to Foxglove (WebSocket protocol
// foxglove.websocket.v1, docs/bridge.md) by running the bridge node
// (hx_bridge, next to hx) in this process's place, so that Ctrl-C and
// SIGTERM reach it directly. Every option after `hx bridge` is the node's.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

#include "cli.h"

namespace hx::cli {

namespace {

int run_bridge(const std::vector<std::string>& node_args) {
  const std::string node = executable_directory() + "/hx_bridge";
  std::vector<std::string> args = {node};
  args.insert(args.end(), node_args.begin(), node_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  std::cerr << "hx bridge: cannot run " << node << ": " << std::strerror(errno) << "\n";
  return 2;
}

}  // namespace

void add_bridge_command(CLI::App& app) {
  auto args = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "bridge",
      "Serve the live topics to Foxglove (WebSocket, foxglove.websocket.v1) on ws://127.0.0.1:8765 and the web "
      "page on http://127.0.0.1:8765/; options: hx bridge --help (runs hx_bridge)");
  // Every argument, --help included, goes to the node: one list of options.
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->allow_extras();
  cmd->callback([cmd, args] {
    *args = cmd->remaining();
    exit_code() = run_bridge(*args);
  });
}

}  // namespace hx::cli
