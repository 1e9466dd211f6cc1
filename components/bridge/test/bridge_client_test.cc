// hx bridge against Foxglove's own client, over real processes and real DDS
// (domain 119, loopback): hx_cable_gateway (sim, 1 kHz) and
// hx_tension_solver run the platform loop, hx_bridge serves it, and
// tests/bridge_client/check.mjs (@foxglove/ws-protocol,
// @foxglove/omgidl-serialization) lists, subscribes, decodes and measures:
//  - hx/cable/a/state at >= 950 Hz without downsampling, 60 Hz +- 10 % with
//    maxRateHz 60, seq increasing and tensions finite;
//  - hx/frames/static (hx_frames started after the client listed the
//    topics) advertised as it appears, its latched sample delivered;
//  - a client that stops reading loses messages (counted in the bridge's
//    status and told to that client) while the other gets the full rate;
//  - --allow-publish: a bad payload refused, a good one written to DDS
//    (read back here with hx echo), an unlisted topic refused;
//  - the static web root over HTTP, with no path out of it.
// And: a port in use is a one-line error naming it, exit code non-zero.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <string>

#include "hx/idl_text.h"
#include "support/child_process.h"
#include "support/tcp_ports.h"

namespace hx::test {
namespace {

constexpr int kDomain = 119;

std::string node_binary() {
  const char* node = std::getenv("HX_NODE");
  return node && *node ? node : "/usr/bin/node";
}

std::string client_dir() {
  const char* dir = std::getenv("HX_BRIDGE_CLIENT_DIR");
  return dir ? dir : source_dir() + "/tests/bridge_client";
}

TEST(BridgeClient, FoxgloveClientListsSubscribesDecodesAndMeasuresTheLiveLab) {
  if (!std::ifstream(client_dir() + "/node_modules/@foxglove/ws-protocol/package.json"))
    GTEST_SKIP() << "npm packages missing: deploy/install-deps installs them in tests/bridge_client";
  const std::string dir = scratch_dir("bridge_client");
  std::ofstream(dir + "/index.html") << "<!doctype html><title>hx</title><p>hx bridge placeholder</p>\n";
  std::ofstream(dir + "/app.js") << "console.log('hx');\n";
  std::ofstream(dir + "/replay_control.idl") << self_contained_idl("hx::ReplayControl");
  const int port = free_port();

  ChildProcess solver("hx_tension_solver", {"--log-level", "warn"}, kDomain, dir + "/solver.log");
  ChildProcess gateway("hx_cable_gateway", {"--log-level", "warn"}, kDomain, dir + "/gateway.log");
  ChildProcess bridge("hx_bridge",
                      {"--port", std::to_string(port), "--allow-publish", "hx/replay/control", "--web-root", dir,
                       "--log-level", "info"},
                      kDomain, dir + "/bridge.log");
  ASSERT_TRUE(wait_until([&] { return port_open(port) || !bridge.running(); }, 20.0)) << read_file(dir + "/bridge.log");
  ASSERT_TRUE(bridge.running()) << read_file(dir + "/bridge.log");

  ChildProcess client(node_binary(),
                      {client_dir() + "/check.mjs", "--url", "ws://127.0.0.1:" + std::to_string(port), "--result",
                       dir + "/result.json", "--late", "hx/frames/static", "--publish", "hx/replay/control",
                       "--publish-schema", dir + "/replay_control.idl"},
                      kDomain, dir + "/client.log");
  // The late topic's node starts once the client has listed the topics.
  ASSERT_TRUE(wait_until([&] { return read_file(dir + "/client.log").find("LISTED") != std::string::npos || !client.running(); }, 40.0))
      << read_file(dir + "/client.log");
  ChildProcess frames("hx_frames", {"--log-level", "warn"}, kDomain, dir + "/frames.log");

  // The good ReplayControl, read back over DDS while the client sends it.
  ASSERT_TRUE(wait_until([&] { return read_file(dir + "/client.log").find("PUBLISHED") != std::string::npos || !client.running(); }, 90.0))
      << read_file(dir + "/client.log");
  int echo_code = -1;
  const std::string echoed = run_capture("HX_DOMAIN=" + std::to_string(kDomain) + " " + binary_dir() +
                                             "/hx echo hx/replay/control -n 1 --timeout 10 --json",
                                         &echo_code);
  const int client_code = client.wait(std::chrono::seconds(60));
  const std::string client_log = read_file(dir + "/client.log");
  ASSERT_EQ(client_code, 0) << client_log << "\n--- bridge\n" << read_file(dir + "/bridge.log");

  const nlohmann::json result = nlohmann::json::parse(read_file(dir + "/result.json"));
  std::printf("bridge client: full %.1f Hz (%d received, writer %d in the window), maxRateHz 60: %.1f Hz\n",
              result["full_rate"]["rate_hz"].get<double>(), result["full_rate"]["received"].get<int>(),
              result["full_rate"]["writer_samples_in_window"].get<int>(), result["limited_rate"]["rate_hz"].get<double>());
  std::printf("slow client: %s\n", result["slow_client"].value("status", std::string("-")).c_str());
  EXPECT_TRUE(result["errors"].empty()) << result.dump(2);
  EXPECT_GE(result["full_rate"]["rate_hz"].get<double>(), 950.0);
  EXPECT_NEAR(result["limited_rate"]["rate_hz"].get<double>(), 60.0, 6.0);
  EXPECT_TRUE(result["late"]["decoded"].get<bool>());
  for (const char* topic : {"hx/cable/a/state", "hx/cable/a/effector", "hx/diagnostics/status"})
    EXPECT_NE(std::find(result["topics"].begin(), result["topics"].end(), topic), result["topics"].end()) << topic;

  ASSERT_EQ(echo_code, 0) << echoed;
  const nlohmann::json control = nlohmann::json::parse(echoed.substr(0, echoed.find('\n')));
  EXPECT_EQ(control["value"].get<double>(), 12.5) << echoed;
  EXPECT_EQ(control["header"]["source"], "bridge_client") << echoed;

  // The bridge's ComponentStatus counts the slow client's drops and the refusals.
  const std::string status = run_capture("HX_DOMAIN=" + std::to_string(kDomain) + " " + binary_dir() + "/hx status --json");
  const nlohmann::json components = nlohmann::json::parse(status, nullptr, false);
  const nlohmann::json* bridge_status = nullptr;
  if (components.is_array())
    for (const auto& c : components)
      if (c.value("component", "") == "bridge") bridge_status = &c;
  ASSERT_NE(bridge_status, nullptr) << status;
  const nlohmann::json& values = (*bridge_status)["values"];
  std::printf("hx status bridge: %s\n", values.dump().c_str());
  EXPECT_GT(values.value("dropped", 0.0), 0.0) << status;
  EXPECT_GE(values.value("publish_rejected", 0.0), 2.0) << status;  // the unlisted topic and the bad payload
  EXPECT_GE(values.value("published", 0.0), 1.0) << status;
  const std::string bridge_log = read_file(dir + "/bridge.log");
  EXPECT_NE(bridge_log.find("messages dropped (slow client"), std::string::npos) << bridge_log;

  for (ChildProcess* p : {&bridge, &frames, &gateway, &solver}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(std::chrono::seconds(10)), 0);
  }
}

TEST(BridgeClient, APortInUseIsAOneLineErrorNamingIt) {
  int held = -1;
  const int port = free_port(&held);
  const std::string dir = scratch_dir("bridge_port_in_use");
  ChildProcess bridge("hx_bridge", {"--port", std::to_string(port)}, kDomain, dir + "/bridge.log");
  const int code = bridge.wait(std::chrono::seconds(20));
  close(held);
  const std::string log = read_file(dir + "/bridge.log");
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(code, -1) << log;
  EXPECT_NE(log.find(std::to_string(port)), std::string::npos) << log;
  EXPECT_NE(log.find("in use"), std::string::npos) << log;
}

}  // namespace
}  // namespace hx::test
