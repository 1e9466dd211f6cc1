// A deployment file (config/deploy/*.yaml): which nodes to start, with which
// arguments, from which directory. Read by `hx launch`.
//
// A lab file is a deployment file that also names its hosts (name and
// address), puts each node on one of them (`host:`) and chooses the
// discovery mode; `hx launch LAB --host NAME` starts that host's part, with
// DDS profiles generated for it (hx/launch/lab_profiles.h). Without `hosts`,
// every node runs on this machine with config/dds/hx_profiles.xml.
//
// Devices (docs/deployment.md, "Devices"): a file declares its devices once,
//   devices:
//     - {name: right, kind: glove}                          # side: right (default)
//     - {name: left, kind: glove, side: left, mounted_on: a}
//     - {name: a, kind: platform}
// and hx launch starts the nodes of each device (kDeviceNodes: a glove's
// lookup_service and dexmo_gateway, a platform's tension_solver and
// cable_gateway), named after it as its components name themselves
// (lookup_service_left; the default devices right and a keep the plain
// name), with --glove / --platform, a glove's --side and, mounted on a
// platform, --platform P and the component's mounting flag. `device_nodes:`
// tunes a node for every device of its kind (command, args, host,
// start_delay_s, restart keys), a device's own `nodes:` for that device
// (each key replacing device_nodes'). In the explicit `nodes:`, "{gloves}"
// and "{platforms}" in an argument are the lists ("right,left"), and a
// --glove / --platform must name a declared device.
#pragma once

#include <string>
#include <vector>

#include "hx/launch/restart.h"

namespace hx::launch {

enum class DeviceKind { glove, platform };
enum class HandSide { right, left };

/// A device of the lab (`devices:`), named as its topics are
/// (hx/core/topic_registry.h: hx/glove/NAME/..., hx/cable/NAME/...).
struct DeviceSpec {
  std::string name;
  DeviceKind kind = DeviceKind::glove;
  HandSide side = HandSide::right;  ///< gloves: a left glove's components load the mirrored hand model
  std::string host;                 ///< lab files: the host its nodes run on (device_nodes may move one)
  std::string mounted_on;           ///< a glove on this platform's exoskeleton; empty: not mounted
};

/// A node that hx launch starts for each device of a kind.
struct DeviceNodeRole {
  const char* role;          ///< its name for the default device, and its key in device_nodes / nodes
  DeviceKind kind;
  const char* command;
  const char* mounted_flag;  ///< a glove mounted on platform P: --platform P and this flag
};
/// In start order for one device.
inline constexpr DeviceNodeRole kDeviceNodes[] = {
    {"tension_solver", DeviceKind::platform, "hx_tension_solver", nullptr},
    {"cable_gateway", DeviceKind::platform, "hx_cable_gateway", nullptr},
    {"lookup_service", DeviceKind::glove, "hx_lookup_service", "--platform-pose"},
    {"dexmo_gateway", DeviceKind::glove, "hx_dexmo_gateway", "--hand-from-platform"},
};

const char* to_string(DeviceKind kind);
const char* to_string(HandSide side);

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
  /// The device it serves when it is a device's node (kDeviceNodes), else empty.
  std::string device;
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
  std::vector<NodeSpec> nodes;    // the explicit nodes, then each device's, in the devices' order
  std::vector<DeviceSpec> devices;
  std::vector<LabHost> hosts;     // empty: one host, this machine
  Discovery discovery;
  /// `security: {directory: DIR}`: DDS Security for every node (docs/security.md);
  /// DIR relative to the working directory. Empty: no security from the file.
  std::string security_directory;
  bool is_lab() const { return !hosts.empty(); }
  /// The names of the devices of `kind`, comma-separated in file order ("right,left").
  std::string device_list(DeviceKind kind) const;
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
/// file:line:key and the value for a bad key, a duplicate node, host or
/// device name, a bad address or device name, an unknown kind or side, a
/// glove mounted on a missing platform, a --glove / --platform naming no
/// declared device, a node or device on no host or an unknown one, a missing
/// working directory or a command that is not an executable next to hx.
Deployment load_deployment(const std::string& file, const std::string& binary_directory);

}  // namespace hx::launch
