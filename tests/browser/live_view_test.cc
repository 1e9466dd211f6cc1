// The live view page (web/) in Debian's chromium, headless, against the
// simulated lab: `hx launch config/deploy/sim_lab.yaml` on DDS domain 127
// (its nodes at normal scheduling), hx_bridge on a free port serving web/
// and hx_view (the 3-D scene), then
// tests/browser/live_view.mjs (puppeteer-core) checks that the page loads
// with no console error, the 3-D canvas is drawn, the plots redraw at
// >= 20 frames/s and the status table lists every node of sim_lab.yaml; at
// the default view (the devices' workspace) every string of platform a shows
// its tension colour where it projects (the simulated lab's scene asks for no
// force: replay_view_test checks the force's arrow). The
// screenshot goes to <build>/test-artifacts/live_view.png. ctest -L browser.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "support/child_process.h"
#include "support/tcp_ports.h"

namespace hx::test {
namespace {

constexpr int kDomain = 127;

/// $name, or `fallback` when unset, empty or a CMake NOTFOUND.
std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  if (!value || !*value || std::string(value).find("NOTFOUND") != std::string::npos) return fallback;
  return value;
}

bool exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

std::vector<std::string> lab_node_names(const std::string& lab_file) {
  std::vector<std::string> names;
  for (const auto& node : YAML::LoadFile(lab_file)["nodes"]) names.push_back(node["name"].as<std::string>());
  return names;
}

TEST(LiveView, PageShowsTheSimulatedLabInHeadlessChromium) {
  const std::string source = source_dir();
  const std::string node = env_or("HX_NODE", "/usr/bin/node");
  const std::string chromium = env_or("HX_CHROMIUM", "/usr/bin/chromium");
  const std::string script_dir = source + "/tests/browser";
  // Missing pieces fail here, by name: deploy/install-deps --tests installs them.
  ASSERT_TRUE(exists(chromium)) << chromium << " missing: deploy/install-deps --tests installs Debian's chromium";
  ASSERT_TRUE(exists(script_dir + "/node_modules/puppeteer-core/package.json"))
      << "puppeteer-core missing in tests/browser: deploy/install-deps --tests installs it";
  ASSERT_TRUE(exists(source + "/web/dist/hxview.js"))
      << "web/dist/hxview.js missing: deploy/install-deps builds it (cd web && npm install && npm run build)";
  ASSERT_TRUE(exists(binary_dir() + "/hx_bridge")) << binary_dir() << "/hx_bridge not built";

  const std::string dir = scratch_dir("live_view");
  const std::string artifacts = env_or("HX_BINARY_DIR", "/tmp") + "/test-artifacts";
  std::system(("mkdir -p '" + artifacts + "'").c_str());
  // The simulated lab, its nodes at normal scheduling (--priority 0): their
  // 1 kHz loops run SCHED_FIFO by default and take about 1.7 of this
  // machine's 2 cores, which left the browser 4-19 frames/s; a lab runs its
  // viewer on another machine or on cores the loops do not use.
  const std::string lab_source = source + "/config/deploy/sim_lab.yaml";
  YAML::Node lab_yaml = YAML::LoadFile(lab_source);
  lab_yaml["working_directory"] = source;
  for (YAML::Node node : lab_yaml["nodes"]) {
    node["args"].push_back("--priority");
    node["args"].push_back("0");
  }
  const std::string lab_file = dir + "/sim_lab.yaml";
  {
    YAML::Emitter emitted;
    emitted << lab_yaml;
    std::ofstream(lab_file) << emitted.c_str() << "\n";
  }
  std::string components;
  for (const std::string& name : lab_node_names(lab_source)) components += (components.empty() ? "" : ",") + name;
  components += ",bridge,view";
  const int port = free_port();

  ChildProcess lab("hx", {"launch", lab_file}, kDomain, dir + "/launch.log");
  ChildProcess bridge("hx_bridge", {"--port", std::to_string(port), "--web-root", source + "/web", "--log-level", "info"},
                      kDomain, dir + "/bridge.log");
  ASSERT_TRUE(exists(binary_dir() + "/hx_view")) << binary_dir() << "/hx_view not built";
  ChildProcess view("hx_view", {"--log-level", "warn"}, kDomain, dir + "/view.log");
  ASSERT_TRUE(wait_until([&] { return port_open(port) || !bridge.running(); }, 30.0)) << read_file(dir + "/bridge.log");
  ASSERT_TRUE(bridge.running()) << read_file(dir + "/bridge.log");

  std::vector<std::string> args = {script_dir + "/live_view.mjs",
                                   "--url", "http://127.0.0.1:" + std::to_string(port) + "/",
                                   "--components", components,
                                   "--chromium", chromium,
                                   "--screenshot", artifacts + "/live_view.png",
                                   "--result", dir + "/result.json",
                                   "--timeout-s", "150"};
  args.push_back("--expect-scene");
  ChildProcess browser(node, args, kDomain, dir + "/browser.log");
  const int code = browser.wait(std::chrono::seconds(200));
  const std::string browser_log = read_file(dir + "/browser.log");
  std::printf("%s", browser_log.c_str());
  EXPECT_TRUE(lab.running()) << read_file(dir + "/launch.log");
  EXPECT_TRUE(bridge.running()) << read_file(dir + "/bridge.log");

  lab.signal(SIGINT);
  bridge.signal(SIGTERM);
  view.signal(SIGTERM);
  EXPECT_EQ(lab.wait(std::chrono::seconds(30)), 0) << read_file(dir + "/launch.log");
  bridge.wait(std::chrono::seconds(10));
  ASSERT_EQ(code, 0) << "live_view.mjs failed (exit " << code << ")\n" << browser_log << "\n--- bridge\n"
                     << read_file(dir + "/bridge.log") << "\n--- launch\n" << read_file(dir + "/launch.log");
}

}  // namespace
}  // namespace hx::test
