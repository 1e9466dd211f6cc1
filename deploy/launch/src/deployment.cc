#include "hx/launch/deployment.h"

#include <arpa/inet.h>
#include <unistd.h>

#include <csignal>
#include <optional>
#include <stdexcept>

#include "hx/core/config.h"
#include "hx/core/topic_registry.h"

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

/// The keys a node entry and a device node's settings share: args (replacing
/// any before), start_delay_s, the restart keys and stop_on_exit.
void load_node_settings(const ConfigNode& n, NodeSpec& spec) {
  if (auto args = n.optional_child("args")) {
    if (!args->is_sequence()) args->fail("expected a list of arguments");
    spec.args.clear();
    for (std::size_t a = 0; a < args->size(); ++a) spec.args.push_back((*args)[a].as<std::string>());
  }
  spec.start_delay_s = n.get_in_range_or<double>("start_delay_s", 0.0, 60.0, spec.start_delay_s);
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
  spec.stop_on_exit = n.get_or<bool>("stop_on_exit", n.get_or<bool>("required", spec.stop_on_exit));
}

/// The `host:` of entry `n`, checked against the lab's hosts; `fallback`
/// when it names none (an empty fallback: `missing` is the error).
std::string load_host(const ConfigNode& n, const Deployment& deployment, const std::string& fallback,
                      const std::string& missing) {
  if (!deployment.is_lab()) {
    if (n.has("host")) n.child("host").fail("'host' needs a 'hosts' list at the top of the file");
    return "";
  }
  if (!n.has("host")) {
    if (fallback.empty()) n.fail(missing);
    return fallback;
  }
  const std::string host = n.get<std::string>("host");
  try {
    deployment.host(host);
  } catch (const ConfigError& e) {
    n.child("host").fail(e.what());
  }
  return host;
}

void check_command(const ConfigNode& at, const std::string& command, const std::string& binary_directory) {
  const std::string resolved = resolve_command(command, binary_directory);
  if (resolved.find('/') != std::string::npos && access(resolved.c_str(), X_OK) != 0)
    at.fail("no executable '" + command + "' (looked in " + binary_directory + ")");
}

/// `name` is no other node's; `device`: the device whose node it is.
void check_unique_name(const ConfigNode& at, const Deployment& deployment, const std::string& name,
                       const std::string& device = "") {
  for (const NodeSpec& other : deployment.nodes) {
    if (other.name != name) continue;
    if (device.empty()) at.fail("duplicate node name '" + name + "'");
    at.fail("device '" + device + "' starts node '" + name + "', the name of a node in 'nodes' (drop that node, "
            "or rename the device)");
  }
}

const DeviceSpec* find_device(const Deployment& deployment, const std::string& name) {
  for (const DeviceSpec& d : deployment.devices)
    if (d.name == name) return &d;
  return nullptr;
}

DeviceKind parse_kind(const ConfigNode& n) {
  const std::string kind = n.as<std::string>();
  if (kind == "glove") return DeviceKind::glove;
  if (kind == "platform") return DeviceKind::platform;
  n.fail("unknown kind '" + kind + "' (expected glove or platform)");
}

HandSide parse_side(const ConfigNode& n) {
  const std::string side = n.as<std::string>();
  if (side == "right") return HandSide::right;
  if (side == "left") return HandSide::left;
  n.fail("unknown side '" + side + "' (expected right or left)");
}

/// `devices:` (none: a file of explicit nodes only).
void load_devices(const ConfigNode& root, Deployment& deployment) {
  const auto devices = root.optional_child("devices");
  if (!devices) return;
  if (!devices->is_sequence() || devices->size() == 0)
    devices->fail("expected a non-empty list of devices ({name, kind: glove | platform, side, host, mounted_on})");
  for (std::size_t i = 0; i < devices->size(); ++i) {
    const ConfigNode e = (*devices)[i];
    e.expect_only_keys({"name", "kind", "side", "host", "mounted_on", "nodes", "description"});
    DeviceSpec device;
    device.name = e.get<std::string>("name");
    if (const std::string why = device_name_error(device.name); !why.empty())
      e.child("name").fail("'" + device.name + "' is not a device name: " + why);
    if (const DeviceSpec* other = find_device(deployment, device.name))
      e.child("name").fail("two devices named '" + device.name + "' (the other is a " + to_string(other->kind) +
                           "): a device's name names its topics, frames and nodes");
    device.kind = parse_kind(e.child("kind"));
    if (const auto side = e.optional_child("side")) {
      if (device.kind != DeviceKind::glove)
        side->fail("'side' is a glove's (right or left); '" + device.name + "' is a platform");
      device.side = parse_side(*side);
    }
    if (const auto mount = e.optional_child("mounted_on")) {
      if (device.kind != DeviceKind::glove)
        mount->fail("'mounted_on' is a glove's (the platform whose exoskeleton carries it); '" + device.name +
                    "' is a platform");
      device.mounted_on = mount->as<std::string>();
    }
    device.host = load_host(e, deployment, "",
                            "device '" + device.name + "' has no 'host': in a lab file every device names its host");
    deployment.devices.push_back(device);
  }
  // Mounts, once every platform is known.
  for (std::size_t i = 0; i < devices->size(); ++i) {
    const DeviceSpec& glove = deployment.devices[i];
    if (glove.mounted_on.empty()) continue;
    const ConfigNode at = (*devices)[i].child("mounted_on");
    const DeviceSpec* platform = find_device(deployment, glove.mounted_on);
    if (platform == nullptr || platform->kind != DeviceKind::platform) {
      const std::string platforms = deployment.device_list(DeviceKind::platform);
      at.fail("no platform '" + glove.mounted_on + "' to mount glove '" + glove.name + "' on (" +
              (platforms.empty() ? std::string("the file declares no platform") : "platforms: " + platforms) + ")");
    }
    for (std::size_t j = 0; j < i; ++j)
      if (deployment.devices[j].mounted_on == glove.mounted_on)
        at.fail("platform '" + glove.mounted_on + "' carries glove '" + deployment.devices[j].name +
                "' already (one effector, one hand)");
  }
}

/// The settings of one device node (device_nodes.ROLE or a device's nodes.ROLE).
void apply_device_node_settings(const ConfigNode& s, const Deployment& deployment, NodeSpec& spec) {
  s.expect_only_keys({"command", "args", "host", "start_delay_s", "restart", "max_restarts", "restart_window_s",
                      "stop_on_exit", "required"});
  spec.command = s.get_or<std::string>("command", spec.command);
  load_node_settings(s, spec);
  if (const auto args = s.optional_child("args"))
    for (std::size_t a = 0; a < args->size(); ++a)
      for (const char* own : {"--name", "--glove", "--platform", "--side"}) {
        const std::string arg = spec.args[a];
        if (arg == own || arg.rfind(std::string(own) + "=", 0) == 0)
          (*args)[a].fail(std::string("'") + own +
                          "' is hx launch's: it comes from the device (name, side, mounted_on)");
      }
  spec.host = load_host(s, deployment, spec.host, "");
}

/// `nodes` (device_nodes, or a device's own): only roles of `kind`'s devices
/// (any device's when `kind` is null).
void check_roles(const ConfigNode& nodes, const DeviceKind* kind) {
  if (!nodes.is_map()) nodes.fail("expected a map from a device node (lookup_service, ...) to its settings");
  for (const std::string& key : nodes.keys()) {
    std::string roles;
    bool known = false;
    for (const DeviceNodeRole& r : kDeviceNodes) {
      if (kind && r.kind != *kind) continue;
      roles += (roles.empty() ? "" : ", ") + std::string(r.role);
      known = known || key == r.role;
    }
    if (!known)
      nodes.child(key).fail("'" + key + "' is not a node of a " + (kind ? std::string(to_string(*kind)) : "device") +
                            " (" + roles + ")");
  }
}

/// The arguments hx launch gives a device's node.
std::vector<std::string> device_arguments(const DeviceNodeRole& role, const DeviceSpec& device,
                                          const std::string& name) {
  std::vector<std::string> args = {"--name", name};
  if (device.kind == DeviceKind::platform) {
    args.insert(args.end(), {"--platform", device.name});
    return args;
  }
  args.insert(args.end(), {"--glove", device.name, "--side", to_string(device.side)});
  if (!device.mounted_on.empty()) args.insert(args.end(), {"--platform", device.mounted_on, role.mounted_flag});
  return args;
}

/// The nodes of every device: kDeviceNodes with device_nodes' and the
/// device's own settings.
void add_device_nodes(const ConfigNode& root, Deployment& deployment, const std::string& binary_directory) {
  const auto common = root.optional_child("device_nodes");
  if (common && deployment.devices.empty())
    common->fail("'device_nodes' tunes the nodes of the devices: the file declares no 'devices'");
  if (common) check_roles(*common, nullptr);
  for (std::size_t i = 0; i < deployment.devices.size(); ++i) {
    const DeviceSpec device = deployment.devices[i];
    const ConfigNode entry = root.child("devices")[i];
    const auto own = entry.optional_child("nodes");
    if (own) check_roles(*own, &device.kind);
    for (const DeviceNodeRole& role : kDeviceNodes) {
      if (role.kind != device.kind) continue;
      NodeSpec spec;
      spec.command = role.command;
      spec.host = device.host;
      spec.device = device.name;
      std::optional<ConfigNode> where;
      for (const auto& settings : {common, own})
        if (settings && settings->has(role.role)) {
          where = settings->child(role.role);
          apply_device_node_settings(*where, deployment, spec);
        }
      // As the component names itself (hx::name_after_device).
      const bool default_device = device.name == (device.kind == DeviceKind::glove ? DeviceNames::kDefaultGlove
                                                                                   : DeviceNames::kDefaultPlatform);
      spec.name = default_device ? role.role : std::string(role.role) + "_" + device.name;
      std::vector<std::string> args = device_arguments(role, device, spec.name);
      args.insert(args.end(), spec.args.begin(), spec.args.end());
      spec.args = std::move(args);
      check_unique_name(entry.child("name"), deployment, spec.name, device.name);
      check_command(where ? (where->has("command") ? where->child("command") : *where) : entry, spec.command,
                    binary_directory);
      deployment.nodes.push_back(std::move(spec));
    }
  }
}

/// An explicit node's argument `arg`: "{gloves}" and "{platforms}" replaced by
/// the lists; a --glove / --platform value checked against the devices.
std::string explicit_argument(const ConfigNode& at, std::string arg, const std::string* option_before,
                              const Deployment& deployment) {
  for (const auto& [placeholder, kind] : {std::pair{std::string("{gloves}"), DeviceKind::glove},
                                          std::pair{std::string("{platforms}"), DeviceKind::platform}}) {
    for (std::size_t at_char = arg.find(placeholder); at_char != std::string::npos; at_char = arg.find(placeholder)) {
      const std::string list = deployment.device_list(kind);
      if (list.empty())
        at.fail("'" + placeholder + "' lists the " + to_string(kind) + "s of 'devices', and the file declares none");
      arg.replace(at_char, placeholder.size(), list);
    }
  }
  if (deployment.devices.empty() || option_before == nullptr) return arg;
  for (const DeviceKind kind : {DeviceKind::glove, DeviceKind::platform}) {
    if (*option_before != std::string("--") + to_string(kind)) continue;
    const DeviceSpec* device = find_device(deployment, arg);
    if (device == nullptr || device->kind != kind) {
      const std::string list = deployment.device_list(kind);
      at.fail("no " + std::string(to_string(kind)) + " '" + arg + "' in 'devices' (" +
              (list.empty() ? std::string("none declared") : to_string(kind) + std::string("s: ") + list) + ")");
    }
  }
  return arg;
}

void load_explicit_nodes(const ConfigNode& nodes, Deployment& deployment, const std::string& binary_directory) {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const ConfigNode n = nodes[i];
    n.expect_only_keys({"name", "command", "args", "host", "start_delay_s", "restart", "max_restarts",
                        "restart_window_s", "stop_on_exit", "required"});
    NodeSpec spec;
    spec.name = n.get<std::string>("name");
    spec.command = n.get<std::string>("command");
    spec.host = load_host(n, deployment, "",
                          "node '" + spec.name + "' has no 'host': in a lab file every node names its host");
    load_node_settings(n, spec);
    for (std::size_t a = 0; a < spec.args.size(); ++a)
      spec.args[a] = explicit_argument(n.child("args")[a], spec.args[a], a > 0 ? &spec.args[a - 1] : nullptr,
                                       deployment);
    check_unique_name(n.child("name"), deployment, spec.name);
    check_command(n.child("command"), spec.command, binary_directory);
    deployment.nodes.push_back(std::move(spec));
  }
}

}  // namespace

const char* to_string(DeviceKind kind) { return kind == DeviceKind::glove ? "glove" : "platform"; }
const char* to_string(HandSide side) { return side == HandSide::left ? "left" : "right"; }

std::string Deployment::device_list(DeviceKind kind) const {
  std::string out;
  for (const DeviceSpec& d : devices)
    if (d.kind == kind) out += (out.empty() ? "" : ",") + d.name;
  return out;
}

Deployment load_deployment(const std::string& file, const std::string& binary_directory) {
  const ConfigNode root = load_config(file);
  root.expect_only_keys({"name", "description", "working_directory", "hosts", "discovery", "security", "devices",
                         "device_nodes", "nodes"});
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
  load_devices(root, deployment);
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
  const auto nodes = root.optional_child("nodes");
  if (nodes || deployment.devices.empty()) {
    const ConfigNode list = root.child("nodes");
    if (!list.is_sequence() || (list.size() == 0 && deployment.devices.empty()))
      list.fail("expected a non-empty list of nodes");
    load_explicit_nodes(list, deployment, binary_directory);
  }
  add_device_nodes(root, deployment, binary_directory);
  return deployment;
}

}  // namespace hx::launch
