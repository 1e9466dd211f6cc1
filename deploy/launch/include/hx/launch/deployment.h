// A deployment file (config/deploy/*.yaml): which nodes to start, with which
// arguments, from which directory. Read by `hx launch`.
//
// A lab file is a deployment file that also names its hosts (name and
// address), puts each node on one of them (`host:`) and chooses the
// discovery mode; `hx launch LAB --host NAME` starts that host's part, with
// DDS profiles generated for it (hx/launch/lab_profiles.h). Without `hosts`,
// every node runs on this machine with config/dds/hx_profiles.xml.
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
  /// The lab host it runs on (a lab file's `host:`; empty without hosts).
  std::string host;
  /// Signal that stops it (SIGTERM; SIGINT for fast-discovery-server, which
  /// handles no other).
  int stop_signal = 15;
  /// A Fast DDS discovery server (server mode; added by the loader, first
  /// on its host). It runs with Fast DDS's own defaults, not the hx profiles.
  bool discovery_server = false;
};

struct LabHost {
  std::string name;
  std::string address;  ///< IPv4 address of its lab interface
};

enum class DiscoveryMode { simple, server };

struct Discovery {
  /// simple: SIMPLE discovery with the hosts' addresses as unicast initial
  /// peers (no multicast). server: Fast DDS discovery servers on the hosts
  /// named in `servers` (a server's id is its position), every node a client.
  DiscoveryMode mode = DiscoveryMode::simple;
  std::vector<std::string> servers;  ///< host names, server mode only
  int port = 11811;                  ///< UDP port of every server
};

struct Deployment {
  std::string name;
  std::string file;               // where it was read from
  std::string working_directory;  // absolute or relative to the caller's; the nodes start there
  std::vector<NodeSpec> nodes;
  std::vector<LabHost> hosts;     // empty: one host, this machine
  Discovery discovery;
  /// `security: {directory: DIR}`: DDS Security for every node (docs/security.md);
  /// DIR relative to the working directory. Empty: no security from the file.
  std::string security_directory;
  bool is_lab() const { return !hosts.empty(); }
  /// The host named `name`; throws hx::ConfigError listing the lab's hosts.
  const LabHost& host(const std::string& name) const;
  /// The nodes that run on `host` (every node when this is not a lab).
  std::vector<NodeSpec> nodes_on(const std::string& host) const;
};

/// "simple" or "server"; throws std::invalid_argument otherwise.
DiscoveryMode parse_discovery_mode(const std::string& text);
const char* to_string(DiscoveryMode mode);

/// Where a command is found: a path as given; else next to the hx
/// executable (`binary_directory`) when there; else the bare name (PATH).
std::string resolve_command(const std::string& command, const std::string& binary_directory);

/// Reads a deployment or lab file. Throws hx::ConfigError naming
/// file:line:key for a bad key, a duplicate node or host name, a bad address,
/// a node on no host or an unknown one, a missing working directory or a
/// command that is not an executable next to hx.
Deployment load_deployment(const std::string& file, const std::string& binary_directory);

}  // namespace hx::launch
