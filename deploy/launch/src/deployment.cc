#include "hx/launch/deployment.h"

#include <arpa/inet.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>

#include "hx/core/config.h"

namespace hx::launch {

std::string resolve_command(const std::string& command, const std::string& binary_directory) {
  if (command.find('/') != std::string::npos) return command;
  const std::string sibling = binary_directory + "/" + command;
  if (access(sibling.c_str(), X_OK) == 0) return sibling;
  return command;  // execvp searches PATH
}

DiscoveryMode parse_discovery_mode(const std::string& text) {
  if (text == "simple") return DiscoveryMode::simple;
  if (text == "server") return DiscoveryMode::server;
  throw std::invalid_argument("unknown discovery mode '" + text + "' (expected simple or server)");
}

const char* to_string(DiscoveryMode mode) { return mode == DiscoveryMode::server ? "server" : "simple"; }

const LabHost& Deployment::host(const std::string& name) const {
  for (const LabHost& h : hosts)
    if (h.name == name) return h;
  std::string known;
  for (const LabHost& h : hosts) known += (known.empty() ? "" : ", ") + h.name;
  throw ConfigError(file + ": no host '" + name + "'" +
                    (hosts.empty() ? std::string(" (the file names no hosts: it runs on one machine)")
                                   : " (hosts: " + known + ")"));
}

std::vector<NodeSpec> Deployment::nodes_on(const std::string& host_name) const {
  if (!is_lab()) return nodes;
  std::vector<NodeSpec> out;
  for (const NodeSpec& n : nodes)
    if (n.host == host_name) out.push_back(n);
  return out;
}

namespace {

void load_hosts(const ConfigNode& root, Deployment& deployment) {
  const auto hosts = root.optional_child("hosts");
  if (!hosts) return;
  if (!hosts->is_sequence() || hosts->size() == 0) hosts->fail("expected a non-empty list of hosts (name, address)");
  for (std::size_t i = 0; i < hosts->size(); ++i) {
    const ConfigNode h = (*hosts)[i];
    h.expect_only_keys({"name", "address", "description"});
    LabHost host{h.get<std::string>("name"), h.get<std::string>("address")};
    if (host.name.empty() || host.name.find_first_of(" /\t") != std::string::npos)
      h.child("name").fail("a host name is one word without '/'");
    in_addr parsed{};
    if (inet_pton(AF_INET, host.address.c_str(), &parsed) != 1)
      h.child("address").fail("'" + host.address + "' is not an IPv4 address (a.b.c.d)");
    if (host.address.rfind("127.", 0) == 0)
      h.child("address").fail("'" + host.address + "' is a loopback address: give the host's lab interface");
    for (const LabHost& other : deployment.hosts) {
      if (other.name == host.name) h.child("name").fail("duplicate host name '" + host.name + "'");
      if (other.address == host.address)
        h.child("address").fail("address " + host.address + " is also host '" + other.name + "'");
    }
    deployment.hosts.push_back(host);
  }
}

void load_discovery(const ConfigNode& root, Deployment& deployment) {
  const auto d = root.optional_child("discovery");
  if (!d) return;
  if (!deployment.is_lab()) d->fail("'discovery' needs 'hosts': a file without hosts runs on this machine only");
  d->expect_only_keys({"mode", "servers", "port"});
  if (const auto mode = d->optional_child("mode")) {
    try {
      deployment.discovery.mode = parse_discovery_mode(mode->as<std::string>());
    } catch (const std::invalid_argument& e) {
      mode->fail(e.what());
    }
  }
  deployment.discovery.port = d->get_in_range_or<int>("port", 1024, 65535, deployment.discovery.port);
  const auto servers = d->optional_child("servers");
  if (deployment.discovery.mode == DiscoveryMode::simple) {
    if (servers) servers->fail("'servers' is for mode: server (simple discovery has none)");
    return;
  }
  if (!servers || !servers->is_sequence() || servers->size() == 0)
    (servers ? *servers : *d).fail("mode: server needs 'servers': the hosts that run a discovery server, in id order");
  for (std::size_t i = 0; i < servers->size(); ++i) {
    const ConfigNode s = (*servers)[i];
    const std::string name = s.as<std::string>();
    try {
      deployment.host(name);
    } catch (const ConfigError&) {
      std::string known;
      for (const LabHost& h : deployment.hosts) known += (known.empty() ? "" : ", ") + h.name;
      s.fail("no host '" + name + "' (hosts: " + known + ")");
    }
    for (const std::string& other : deployment.discovery.servers)
      if (other == name) s.fail("host '" + name + "' is listed twice (one server per host)");
    deployment.discovery.servers.push_back(name);
  }
}

void load_security(const ConfigNode& root, Deployment& deployment) {
  const auto s = root.optional_child("security");
  if (!s) return;
  if (!s->is_map()) s->fail("expected 'security: {directory: DIR}' (DIR made by hx security init)");
  s->expect_only_keys({"directory"});
  std::string dir = s->get<std::string>("directory");
  if (dir.empty()) s->child("directory").fail("empty directory");
  // Fast DDS 2.9 aborts (an assertion in its SecurityManager) when a secure
  // participant uses a discovery server; fixed in 2.10.
  if (deployment.discovery.mode == DiscoveryMode::server)
    s->fail("DDS Security with discovery: mode: server aborts inside Fast DDS 2.9 (fixed upstream in 2.10); a secure "
            "lab uses mode: simple (unicast initial peers)");
  if (dir[0] != '/') dir = deployment.working_directory + "/" + dir;
  deployment.security_directory = dir;
}

}  // namespace

Deployment load_deployment(const std::string& file, const std::string& binary_directory) {
  const ConfigNode root = load_config(file);
  root.expect_only_keys({"name", "description", "working_directory", "hosts", "discovery", "security", "nodes"});
  Deployment deployment;
  deployment.file = file;
  deployment.name = root.get_or<std::string>("name", file);
  // Relative to the deployment file; the nodes' relative paths start there.
  std::string& working_directory = deployment.working_directory;
  working_directory = root.get_or<std::string>("working_directory", ".");
  if (working_directory.empty()) root.child("working_directory").fail("empty directory");
  working_directory = resolve_relative_to(file, working_directory);
  if (access(working_directory.c_str(), X_OK) != 0)
    root.child("working_directory").fail("no directory '" + working_directory + "'");
  load_hosts(root, deployment);
  load_discovery(root, deployment);
  load_security(root, deployment);
  // Server mode: each server host starts its discovery server first.
  for (std::size_t id = 0; id < deployment.discovery.servers.size(); ++id) {
    NodeSpec server;
    server.name = "discovery_server_" + std::to_string(id);
    server.command = "fast-discovery-server";  // Debian's fastdds-tools
    server.host = deployment.discovery.servers[id];
    server.args = {"-i", std::to_string(id), "-l", deployment.host(server.host).address, "-p",
                   std::to_string(deployment.discovery.port)};
    server.restart.mode = RestartMode::always;
    server.stop_signal = SIGINT;  // 2.9.1 handles no other signal
    server.discovery_server = true;
    deployment.nodes.push_back(server);
  }
  const ConfigNode nodes = root.child("nodes");
  if (!nodes.is_sequence() || nodes.size() == 0) nodes.fail("expected a non-empty list of nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const ConfigNode n = nodes[i];
    n.expect_only_keys({"name", "command", "args", "host", "start_delay_s", "restart", "max_restarts",
                        "restart_window_s", "stop_on_exit", "required"});
    NodeSpec spec;
    spec.name = n.get<std::string>("name");
    spec.command = n.get<std::string>("command");
    if (auto args = n.optional_child("args")) {
      if (!args->is_sequence()) args->fail("expected a list of arguments");
      for (std::size_t a = 0; a < args->size(); ++a) spec.args.push_back((*args)[a].as<std::string>());
    }
    if (deployment.is_lab()) {
      if (!n.has("host")) n.fail("node '" + spec.name + "' has no 'host': in a lab file every node names its host");
      spec.host = n.get<std::string>("host");
      try {
        deployment.host(spec.host);
      } catch (const ConfigError& e) {
        n.child("host").fail(e.what());
      }
    } else if (n.has("host")) {
      n.child("host").fail("'host' needs a 'hosts' list at the top of the file");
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
