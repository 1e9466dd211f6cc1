// Lab files (hx/launch/deployment.h) and the per-host DDS profiles generated
// from them (hx/launch/lab_profiles.h). The profiles are checked by Fast
// DDS's own XML parser: what a node gets from the profile is what the lab
// file says (transports, peers, servers, roles).
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

#include "hx/core/config.h"
#include "hx/launch/deployment.h"
#include "hx/launch/lab_profiles.h"

namespace hx::launch {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;

std::string source_dir() {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  return dir ? dir : ".";
}

std::string scratch(const std::string& name) {
  const std::string dir = std::string(std::getenv("HX_BINARY_DIR") ? std::getenv("HX_BINARY_DIR") : "/tmp") +
                          "/test-scratch/lab_test";
  std::system(("mkdir -p '" + dir + "'").c_str());
  return dir + "/" + name;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string file = scratch(name);
  std::ofstream(file) << text;
  return file;
}

const char* kHosts =
    "name: lab\nworking_directory: .\nhosts:\n"
    "  - {name: devices, address: 10.88.0.11}\n"
    "  - {name: compute, address: 10.88.0.12}\n";

/// Loading `text` fails with a message containing `expected`.
void expect_error(const std::string& text, const std::string& expected) {
  const std::string file = write("bad.yaml", text);
  try {
    load_deployment(file, "/nonexistent");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(LabFile, TheShippedThreeHostLab) {
  const Deployment lab = load_deployment(source_dir() + "/config/deploy/three_hosts.yaml", "/nonexistent");
  ASSERT_TRUE(lab.is_lab());
  ASSERT_EQ(lab.hosts.size(), 3u);
  EXPECT_EQ(lab.discovery.mode, DiscoveryMode::simple);
  std::set<std::string> devices, compute, workstation;
  for (const NodeSpec& n : lab.nodes_on("devices")) devices.insert(n.name);
  for (const NodeSpec& n : lab.nodes_on("compute")) compute.insert(n.name);
  for (const NodeSpec& n : lab.nodes_on("workstation")) workstation.insert(n.name);
  EXPECT_EQ(devices, (std::set<std::string>{"cable_gateway", "dexmo_gateway"}));
  EXPECT_EQ(compute, (std::set<std::string>{"frames", "scene_service", "tension_solver", "lookup_service"}));
  EXPECT_EQ(workstation, (std::set<std::string>{"recorder"}));
  EXPECT_THROW(lab.host("laptop"), ConfigError);
}

TEST(LabFile, MistakesNameTheLineAndTheValue) {
  expect_error(std::string(kHosts) + "nodes:\n  - {name: a, command: sleep}\n",
               "bad.yaml:7: nodes[0]: node 'a' has no 'host'");
  expect_error(std::string(kHosts) + "nodes:\n  - {name: a, command: sleep, host: laptop}\n",
               "bad.yaml:7: nodes[0].host:");
  expect_error(std::string(kHosts) + "  - {name: x, address: 10.88.0.12}\nnodes:\n  - {name: a, command: sleep, host: x}\n",
               "address 10.88.0.12 is also host 'compute'");
  expect_error("name: lab\nworking_directory: .\nhosts:\n  - {name: a, address: 10.88.0.300}\nnodes: []\n",
               "bad.yaml:4: hosts[0].address: '10.88.0.300' is not an IPv4 address");
  expect_error("name: lab\nworking_directory: .\nhosts:\n  - {name: a, address: 127.0.0.1}\nnodes: []\n",
               "is a loopback address");
  expect_error(std::string(kHosts) + "discovery: {mode: server, servers: [compute, laptop]}\n"
                                     "nodes:\n  - {name: a, command: sleep, host: compute}\n",
               "bad.yaml:6: discovery.servers[1]: no host 'laptop' (hosts: devices, compute)");
  expect_error(std::string(kHosts) + "discovery: {mode: mesh}\nnodes:\n  - {name: a, command: sleep, host: compute}\n",
               "unknown discovery mode 'mesh' (expected simple or server)");
  expect_error(std::string(kHosts) + "discovery: {mode: server}\nnodes:\n  - {name: a, command: sleep, host: compute}\n",
               "mode: server needs 'servers'");
  expect_error("name: one\nworking_directory: .\nnodes:\n  - {name: a, command: sleep, host: compute}\n",
               "'host' needs a 'hosts' list");
}

TEST(LabFile, SecurityIsADirectoryBesideTheWorkingDirectoryAndNeverWithDiscoveryServers) {
  const Deployment lab = load_deployment(
      write("secure.yaml", std::string(kHosts) + "security: {directory: lab-security}\n"
                                                 "nodes:\n  - {name: a, command: sleep, host: compute}\n"),
      "/nonexistent");
  EXPECT_EQ(lab.security_directory, lab.working_directory + "/lab-security");
  EXPECT_EQ(load_deployment(write("absolute.yaml", "name: one\nsecurity: {directory: /etc/hx/security}\n"
                                                   "nodes:\n  - {name: a, command: sleep}\n"),
                            "/nonexistent")
                .security_directory,
            "/etc/hx/security");
  EXPECT_TRUE(load_deployment(source_dir() + "/config/deploy/three_hosts.yaml", "/nonexistent").security_directory.empty());
  // Fast DDS 2.9 aborts with both: refused where the file says it.
  expect_error(std::string(kHosts) + "discovery: {mode: server, servers: [compute]}\n"
                                     "security: {directory: lab-security}\n"
                                     "nodes:\n  - {name: a, command: sleep, host: compute}\n",
               "bad.yaml:7: security: DDS Security with discovery: mode: server aborts inside Fast DDS 2.9");
  expect_error(std::string(kHosts) + "security: lab-security\nnodes:\n  - {name: a, command: sleep, host: compute}\n",
               "bad.yaml:6: security: expected 'security: {directory: DIR}'");
  expect_error(std::string(kHosts) + "security: {dir: x}\nnodes:\n  - {name: a, command: sleep, host: compute}\n",
               "bad.yaml:6: security");
}

TEST(LabFile, ServerModeStartsAServerFirstOnEachServerHost) {
  const std::string file = write("server.yaml", std::string(kHosts) +
                                                    "discovery: {mode: server, servers: [compute, devices], port: 12000}\n"
                                                    "nodes:\n  - {name: a, command: sleep, host: compute}\n");
  const Deployment lab = load_deployment(file, "/nonexistent");
  const std::vector<NodeSpec> compute = lab.nodes_on("compute");
  ASSERT_EQ(compute.size(), 2u);
  EXPECT_TRUE(compute[0].discovery_server);
  EXPECT_EQ(compute[0].name, "discovery_server_0");
  EXPECT_EQ(compute[0].args, (std::vector<std::string>{"-i", "0", "-l", "10.88.0.12", "-p", "12000"}));
  EXPECT_EQ(compute[0].stop_signal, 2);  // SIGINT: 2.9.1's server handles no other
  EXPECT_EQ(compute[0].restart.mode, RestartMode::always);
  const std::vector<NodeSpec> devices = lab.nodes_on("devices");
  ASSERT_EQ(devices.size(), 1u);
  EXPECT_EQ(devices[0].args[1], "1");
}

const NodeSpec& node_named(const Deployment& d, const std::string& name) {
  for (const NodeSpec& n : d.nodes)
    if (n.name == name) return n;
  throw std::runtime_error("no node " + name);
}

std::vector<std::string> node_names(const Deployment& d) {
  std::vector<std::string> out;
  for (const NodeSpec& n : d.nodes) out.push_back(n.name);
  return out;
}

TEST(LabDevices, EachDeviceStartsItsNodesNamedAfterItWithItsFlags) {
  const Deployment lab = load_deployment(
      write("devices.yaml",
            "name: lab\n"
            "devices:\n"
            "  - {name: a, kind: platform}\n"
            "  - {name: right, kind: glove, mounted_on: a}\n"
            "  - {name: left, kind: glove, side: left}\n"
            "  - {name: b, kind: platform}\n"
            "nodes:\n"
            "  - {name: scene_service, command: hx_scene_service, args: [--gloves, '{gloves}', --platforms, '{platforms}']}\n"),
      "/nonexistent");
  ASSERT_EQ(lab.devices.size(), 4u);
  EXPECT_EQ(lab.device_list(DeviceKind::glove), "right,left");
  EXPECT_EQ(lab.device_list(DeviceKind::platform), "a,b");
  // The explicit nodes first, then each device's in the devices' order;
  // the default devices (right, a) keep the plain names.
  EXPECT_EQ(node_names(lab),
            (std::vector<std::string>{"scene_service", "tension_solver", "cable_gateway", "lookup_service",
                                      "dexmo_gateway", "lookup_service_left", "dexmo_gateway_left",
                                      "tension_solver_b", "cable_gateway_b"}));
  EXPECT_EQ(node_named(lab, "scene_service").args,
            (std::vector<std::string>{"--gloves", "right,left", "--platforms", "a,b"}));
  EXPECT_TRUE(node_named(lab, "scene_service").device.empty());
  EXPECT_EQ(node_named(lab, "tension_solver_b").args, (std::vector<std::string>{"--name", "tension_solver_b", "--platform", "b"}));
  EXPECT_EQ(node_named(lab, "tension_solver_b").command, "hx_tension_solver");
  EXPECT_EQ(node_named(lab, "tension_solver_b").device, "b");
  EXPECT_EQ(node_named(lab, "cable_gateway").args, (std::vector<std::string>{"--name", "cable_gateway", "--platform", "a"}));
  // Mounted on a: the lookup places the hand with a's effector, the
  // gateway's wearer is a's simulated hand.
  EXPECT_EQ(node_named(lab, "lookup_service").args,
            (std::vector<std::string>{"--name", "lookup_service", "--glove", "right", "--side", "right", "--platform",
                                      "a", "--platform-pose"}));
  EXPECT_EQ(node_named(lab, "dexmo_gateway").args,
            (std::vector<std::string>{"--name", "dexmo_gateway", "--glove", "right", "--side", "right", "--platform",
                                      "a", "--hand-from-platform"}));
  EXPECT_EQ(node_named(lab, "dexmo_gateway_left").args,
            (std::vector<std::string>{"--name", "dexmo_gateway_left", "--glove", "left", "--side", "left"}));
  EXPECT_EQ(node_named(lab, "dexmo_gateway_left").restart.mode, RestartMode::on_failure);
}

TEST(LabDevices, DeviceNodesTuneEveryDeviceAndADevicesNodesTuneOne) {
  const Deployment lab = load_deployment(
      write("tuned.yaml", std::string(kHosts) +
                              "devices:\n"
                              "  - {name: right, kind: glove, host: devices}\n"
                              "  - name: left\n"
                              "    kind: glove\n"
                              "    side: left\n"
                              "    host: devices\n"
                              "    nodes:\n"
                              "      lookup_service: {args: [--config, left.yaml]}\n"
                              "device_nodes:\n"
                              "  lookup_service: {args: [--config, both.yaml], host: compute, restart: always}\n"
                              "  dexmo_gateway: {start_delay_s: 3.0, command: my_glove_gateway}\n"),
      "/nonexistent");
  EXPECT_EQ(node_named(lab, "lookup_service").args,
            (std::vector<std::string>{"--name", "lookup_service", "--glove", "right", "--side", "right", "--config", "both.yaml"}));
  EXPECT_EQ(node_named(lab, "lookup_service_left").args,
            (std::vector<std::string>{"--name", "lookup_service_left", "--glove", "left", "--side", "left", "--config", "left.yaml"}));
  // Key by key: the device's args replace device_nodes' args, the rest stays.
  EXPECT_EQ(node_named(lab, "lookup_service_left").host, "compute");
  EXPECT_EQ(node_named(lab, "lookup_service_left").restart.mode, RestartMode::always);
  EXPECT_EQ(node_named(lab, "dexmo_gateway_left").host, "devices");
  EXPECT_EQ(node_named(lab, "dexmo_gateway_left").start_delay_s, 3.0);
  EXPECT_EQ(node_named(lab, "dexmo_gateway_left").command, "my_glove_gateway");
  std::set<std::string> compute;
  for (const NodeSpec& n : lab.nodes_on("compute")) compute.insert(n.name);
  EXPECT_EQ(compute, (std::set<std::string>{"lookup_service", "lookup_service_left"}));
}

TEST(LabDevices, MistakesNameTheLineAndTheValue) {
  const std::string head = "name: lab\ndevices:\n";  // devices[0] is on line 3
  expect_error(head + "  - {name: a, kind: platform}\n  - {name: a, kind: glove}\n",
               "bad.yaml:4: devices[1].name: two devices named 'a' (the other is a platform)");
  expect_error(head + "  - {name: Left, kind: glove}\n",
               "bad.yaml:3: devices[0].name: 'Left' is not a device name: a device name starts with a lower-case letter");
  expect_error(head + "  - {name: left-hand, kind: glove}\n", "bad.yaml:3: devices[0].name: 'left-hand' is not a device name");
  expect_error(head + "  - {name: a, kind: glvoe}\n",
               "bad.yaml:3: devices[0].kind: unknown kind 'glvoe' (expected glove or platform)");
  expect_error(head + "  - {name: l, kind: glove, side: middle}\n",
               "bad.yaml:3: devices[0].side: unknown side 'middle' (expected right or left)");
  expect_error(head + "  - {name: a, kind: platform, side: left}\n", "bad.yaml:3: devices[0].side: 'side' is a glove's");
  expect_error(head + "  - {name: a, kind: platform}\n  - {name: right, kind: glove, mounted_on: b}\n",
               "bad.yaml:4: devices[1].mounted_on: no platform 'b' to mount glove 'right' on (platforms: a)");
  expect_error(head + "  - {name: right, kind: glove, mounted_on: left}\n  - {name: left, kind: glove}\n",
               "bad.yaml:3: devices[0].mounted_on: no platform 'left' to mount glove 'right' on (the file declares no platform)");
  expect_error(head + "  - {name: a, kind: platform}\n  - {name: right, kind: glove, mounted_on: a}\n"
                      "  - {name: left, kind: glove, mounted_on: a}\n",
               "bad.yaml:5: devices[2].mounted_on: platform 'a' carries glove 'right' already");
  expect_error(head + "  - {name: a, kind: platform, mounted_on: a}\n", "'mounted_on' is a glove's");
  expect_error(head + "  - {name: a, kind: platform, colour: red}\n", "bad.yaml:3: devices[0]");
  expect_error("name: lab\ndevices: []\n", "bad.yaml:2: devices: expected a non-empty list of devices");
  // Hosts: a device of a lab names one of its hosts; without hosts it names none.
  expect_error(std::string(kHosts) + "devices:\n  - {name: a, kind: platform, host: laptop}\n",
               "bad.yaml:7: devices[0].host:");
  expect_error(std::string(kHosts) + "devices:\n  - {name: a, kind: platform, host: laptop}\n", "no host 'laptop' (hosts: devices, compute)");
  expect_error(std::string(kHosts) + "devices:\n  - {name: a, kind: platform}\n",
               "bad.yaml:7: devices[0]: device 'a' has no 'host'");
  expect_error(head + "  - {name: a, kind: platform, host: devices}\n",
               "bad.yaml:3: devices[0].host: 'host' needs a 'hosts' list");
  expect_error(std::string(kHosts) + "devices:\n  - {name: a, kind: platform, host: devices}\n"
                                     "device_nodes:\n  tension_solver: {host: laptop}\n",
               "bad.yaml:9: device_nodes.tension_solver.host:");
  // The nodes' settings: known nodes of the kind, no argument hx launch gives.
  expect_error(head + "  - {name: a, kind: platform}\ndevice_nodes:\n  solver: {}\n",
               "bad.yaml:5: device_nodes.solver: 'solver' is not a node of a device (tension_solver, cable_gateway, "
               "lookup_service, dexmo_gateway)");
  expect_error(head + "  - {name: a, kind: platform, nodes: {lookup_service: {}}}\n",
               "bad.yaml:3: devices[0].nodes.lookup_service: 'lookup_service' is not a node of a platform "
               "(tension_solver, cable_gateway)");
  expect_error(head + "  - {name: a, kind: platform}\ndevice_nodes:\n  tension_solver: {args: [--rate, '5', --platform, b]}\n",
               "bad.yaml:5: device_nodes.tension_solver.args[2]: '--platform' is hx launch's");
  expect_error(head + "  - {name: a, kind: platform}\ndevice_nodes:\n  tension_solver: {name: x}\n",
               "bad.yaml:5: device_nodes.tension_solver");
  expect_error("name: lab\ndevice_nodes:\n  tension_solver: {}\nnodes:\n  - {name: a, command: sleep}\n",
               "bad.yaml:3: device_nodes: 'device_nodes' tunes the nodes of the devices");
  // Explicit nodes: a --glove / --platform is a declared device; a list needs devices of its kind.
  expect_error(head + "  - {name: right, kind: glove}\nnodes:\n"
                      "  - {name: lookup_x, command: hx_lookup_service, args: [--glove, x]}\n",
               "bad.yaml:5: nodes[0].args[1]: no glove 'x' in 'devices' (gloves: right)");
  expect_error(head + "  - {name: right, kind: glove}\nnodes:\n"
                      "  - {name: solver, command: hx_tension_solver, args: [--platform, right]}\n",
               "bad.yaml:5: nodes[0].args[1]: no platform 'right' in 'devices' (none declared)");
  expect_error(head + "  - {name: right, kind: glove}\nnodes:\n"
                      "  - {name: scene, command: hx_scene_service, args: [--platforms, '{platforms}']}\n",
               "bad.yaml:5: nodes[0].args[1]: '{platforms}' lists the platforms of 'devices', and the file declares none");
  expect_error(head + "  - {name: a, kind: platform}\nnodes:\n  - {name: tension_solver, command: sleep}\n",
               "bad.yaml:3: devices[0].name: device 'a' starts node 'tension_solver', the name of a node in 'nodes'");
}

TEST(LabDevices, FilesWithoutDevicesAreUnchanged) {
  // No devices: no check of --glove / --platform, no placeholder, and
  // every shipped single-device file loads as before.
  const Deployment one = load_deployment(
      write("one.yaml", "name: one\nnodes:\n  - {name: g, command: hx_dexmo_gateway, args: [--glove, left]}\n"),
      "/nonexistent");
  EXPECT_EQ(one.nodes.size(), 1u);
  EXPECT_TRUE(one.devices.empty());
  for (const char* file : {"sim_lab", "glove_on_platform", "platform_demo", "demo", "demo_recorded", "view"}) {
    const Deployment d = load_deployment(source_dir() + "/config/deploy/" + file + ".yaml", "/nonexistent");
    EXPECT_TRUE(d.devices.empty()) << file;
    for (const NodeSpec& n : d.nodes) EXPECT_TRUE(n.device.empty()) << file << " " << n.name;
  }
}

TEST(LabDevices, TheShippedTwoHandsAndTwoPlatformsLabs) {
  const Deployment hands = load_deployment(source_dir() + "/config/deploy/two_hands.yaml", "/nonexistent");
  EXPECT_EQ(hands.device_list(DeviceKind::glove), "right,left");
  EXPECT_EQ(node_named(hands, "lookup_service_left").device, "left");
  EXPECT_EQ(node_named(hands, "dexmo_gateway_left").args[5], "left");  // --side left
  const Deployment platforms = load_deployment(source_dir() + "/config/deploy/two_platforms.yaml", "/nonexistent");
  EXPECT_EQ(platforms.device_list(DeviceKind::platform), "a,b");
  EXPECT_EQ(node_named(platforms, "tension_solver_b").device, "b");
  EXPECT_EQ(node_named(platforms, "cable_gateway_b").device, "b");
}

TEST(LabDevices, TheShippedTwoPeopleLabPutsEachGatewayOnItsDeviceHost) {
  const Deployment lab = load_deployment(source_dir() + "/config/deploy/two_people.yaml", "/nonexistent");
  auto names_on = [&](const std::string& host) {
    std::vector<std::string> names;
    for (const NodeSpec& n : lab.nodes_on(host)) names.push_back(n.name);
    return names;
  };
  EXPECT_EQ(names_on("device-a"), std::vector<std::string>{"cable_gateway"});
  EXPECT_EQ(names_on("device-b"), std::vector<std::string>{"cable_gateway_b"});
  EXPECT_EQ(names_on("compute"), (std::vector<std::string>{"frames", "demo_environment", "demo_environment_b",
                                                           "tension_solver", "tension_solver_b"}));
  EXPECT_EQ(names_on("workstation"), std::vector<std::string>{"recorder"});
  EXPECT_EQ(node_named(lab, "cable_gateway_b").args,
            (std::vector<std::string>{"--name", "cable_gateway_b", "--platform", "b", "--trajectory",
                                      "config/cable/trajectories/wall_push.yaml"}));
}

/// Loads generated profiles into Fast DDS and returns a participant profile's
/// QoS. Fast DDS keeps what it loaded and refuses a second profile of the
/// same name, so each file is loaded once per process: the tests that load
/// one run it in a child (EXPECT_EXIT).
fdds::DomainParticipantQos profile_qos(const std::string& xml, const std::string& profile) {
  static std::string loaded;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (loaded.empty()) {
    loaded = write("profiles_" + std::to_string(getpid()) + ".xml", xml);
    EXPECT_EQ(factory->load_XML_profiles_file(loaded), ReturnCode_t::RETCODE_OK) << xml;
  }
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(factory->get_participant_qos_from_profile(profile, qos), ReturnCode_t::RETCODE_OK) << profile;
  return qos;
}

/// Runs `checks` in a child process; its failures fail the test.
template <class Checks>
void in_child(Checks checks) {
  EXPECT_EXIT(
      {
        checks();
        std::exit(::testing::Test::HasFailure() ? 1 : 0);
      },
      ::testing::ExitedWithCode(0), "");
}

template <class Locators>
std::set<std::string> addresses(const Locators& l) {
  std::set<std::string> out;
  for (const auto& locator : l) out.insert(IPLocator::toIPv4string(locator));
  return out;
}

TEST(LabProfiles, SimpleDiscoveryPeersAreTheHostsAndUdpIsTheLabAddressOnly) {
  const Deployment lab = load_deployment(source_dir() + "/config/deploy/three_hosts.yaml", "/nonexistent");
  const std::string xml = lab_profiles_xml(lab, "compute", source_dir() + "/config/dds/hx_profiles.xml");
  // Every endpoint profile of the base file is there, once.
  for (const char* p : {"control_fast", "control_slow", "latched", "diagnostics"}) {
    const std::string tag = std::string("<data_writer profile_name=\"") + p + "\"";
    EXPECT_NE(xml.find(tag), std::string::npos) << p;
    EXPECT_EQ(xml.find(tag), xml.rfind(tag)) << p;
  }
  EXPECT_EQ(xml.find("127.0.0.1"), std::string::npos) << "no loopback address in a lab host's profiles";
  in_child([&] {
  for (const char* profile : {"hx_lab", "hx_lab_observer"}) {
    const fdds::DomainParticipantQos qos = profile_qos(xml, profile);
    const auto& builtin = qos.wire_protocol().builtin;
    EXPECT_EQ(builtin.discovery_config.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE);
    EXPECT_EQ(addresses(builtin.initialPeersList), (std::set<std::string>{"10.88.0.11", "10.88.0.12", "10.88.0.13"}));
    EXPECT_EQ(addresses(builtin.metatrafficUnicastLocatorList), (std::set<std::string>{"10.88.0.12"}));
    EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
    EXPECT_FALSE(qos.transport().use_builtin_transports);
    bool udp_on_lab_address = false;
    for (const auto& t : qos.transport().user_transports)
      if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t))
        udp_on_lab_address = udp->interfaceWhiteList == std::vector<std::string>{"10.88.0.12"} &&
                             udp->receiveBufferSize == static_cast<uint32_t>(hx::launch::kLabUdpReceiveBufferBytes);
    EXPECT_TRUE(udp_on_lab_address) << profile;
  }
  });
}

TEST(LabProfiles, ServerModeClientsObserversAndTheHostsServer) {
  const std::string file =
      write("server_lab.yaml", std::string(kHosts) + "  - {name: workstation, address: 10.88.0.13}\n"
                                                     "discovery: {mode: server, servers: [compute, workstation]}\n"
                                                     "nodes:\n  - {name: a, command: sleep, host: compute}\n");
  const Deployment lab = load_deployment(file, "/nonexistent");
  const std::string xml = lab_profiles_xml(lab, "workstation", source_dir() + "/config/dds/hx_profiles.xml");
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  in_child([&] {
  const fdds::DomainParticipantQos client = profile_qos(xml, "hx_lab");
  EXPECT_EQ(client.wire_protocol().builtin.discovery_config.discoveryProtocol, DiscoveryProtocol_t::CLIENT);
  const auto& servers = client.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
  ASSERT_EQ(servers.size(), 2u);
  std::ostringstream prefix0, prefix1;
  prefix0 << servers.front().guidPrefix;
  prefix1 << servers.back().guidPrefix;
  EXPECT_EQ(prefix0.str(), "44.53.00.5f.45.50.52.4f.53.49.4d.41");
  EXPECT_EQ(prefix1.str(), "44.53.01.5f.45.50.52.4f.53.49.4d.41");
  EXPECT_EQ(addresses(servers.front().metatrafficUnicastLocatorList), (std::set<std::string>{"10.88.0.12"}));
  EXPECT_EQ(servers.front().metatrafficUnicastLocatorList.begin()->port, 11811u);
  EXPECT_EQ(profile_qos(xml, "hx_lab_observer").wire_protocol().builtin.discovery_config.discoveryProtocol,
            DiscoveryProtocol_t::SUPER_CLIENT);
  // The workstation runs server 1.
  const fdds::DomainParticipantQos server = profile_qos(xml, "hx_lab_server");
  EXPECT_EQ(server.wire_protocol().builtin.discovery_config.discoveryProtocol, DiscoveryProtocol_t::SERVER);
  EXPECT_EQ(addresses(server.wire_protocol().builtin.metatrafficUnicastLocatorList),
            (std::set<std::string>{"10.88.0.13"}));
  });
  // The devices host runs none.
  EXPECT_EQ(lab_profiles_xml(lab, "devices", source_dir() + "/config/dds/hx_profiles.xml")
                .find("profile_name=\"hx_lab_server\""),
            std::string::npos);
}

TEST(LabProfiles, FirewallPortsFollowTheRtpsFormula) {
  EXPECT_EQ(rtps_ports_text(0, 8).substr(0, 13), "UDP 7410-7425");
  EXPECT_EQ(rtps_ports_text(2, 1).substr(0, 13), "UDP 7910-7911");
}

}  // namespace
}  // namespace hx::launch
