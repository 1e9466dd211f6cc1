// The live view drives a replay, in Debian's chromium, headless: a short
// recording of the platform demo (config/deploy/platform_demo.yaml: the sim
// cable gateway, the tension solver, the demo environment) with hx_view
// beside it (config/scenes/small.yaml), made with `hx launch --record` on DDS
// domain 165, is replayed with `hx replay FILE --loop` on domain 166 into
// hx_bridge --allow-publish hx/replay/control; tests/browser/replay_view.mjs
// then pauses it from the page (nothing sent while paused, counted in
// hx/replay/state), steps one message, seeks back, steps a period and sets
// the rate, the page's shown log time against the replay's own state each
// time. The screenshot goes to <build>/test-artifacts/replay_view.png.
// ctest -L browser.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/child_process.h"
#include "support/tcp_ports.h"

namespace hx::test {
namespace {

constexpr int kRecordDomain = 165;
constexpr int kReplayDomain = 166;

std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  if (!value || !*value || std::string(value).find("NOTFOUND") != std::string::npos) return fallback;
  return value;
}

bool exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

/// The platform demo and hx_view, every node at normal scheduling (the 1 kHz
/// loops' SCHED_FIFO would take the cores the recorder and later the browser need).
std::string write_lab(const std::string& source, const std::string& dir) {
  YAML::Node lab = YAML::LoadFile(source + "/config/deploy/platform_demo.yaml");
  lab["working_directory"] = source;
  YAML::Node view;
  view["name"] = "view";
  view["command"] = "hx_view";
  view["args"].push_back("--name");
  view["args"].push_back("view");
  view["args"].push_back("--scene");
  view["args"].push_back("config/scenes/small.yaml");
  lab["nodes"].push_back(view);
  for (YAML::Node node : lab["nodes"]) {
    node["args"].push_back("--priority");
    node["args"].push_back("0");
  }
  const std::string file = dir + "/lab.yaml";
  YAML::Emitter emitted;
  emitted << lab;
  std::ofstream(file) << emitted.c_str() << "\n";
  return file;
}

TEST(ReplayView, PagePausesStepsAndSeeksAReplayInHeadlessChromium) {
  const std::string source = source_dir();
  const std::string node = env_or("HX_NODE", "/usr/bin/node");
  const std::string chromium = env_or("HX_CHROMIUM", "/usr/bin/chromium");
  ASSERT_TRUE(exists(chromium)) << chromium << " missing: deploy/install-deps --tests installs Debian's chromium";
  ASSERT_TRUE(exists(source + "/tests/browser/node_modules/puppeteer-core/package.json"))
      << "puppeteer-core missing in tests/browser: deploy/install-deps --tests installs it";
  ASSERT_TRUE(exists(source + "/web/dist/hxview.js")) << "web/dist/hxview.js missing: cd web && npm run build";

  const std::string dir = scratch_dir("replay_view");
  const std::string artifacts = env_or("HX_BINARY_DIR", "/tmp") + "/test-artifacts";
  std::filesystem::create_directories(artifacts);

  // The recording: 6 s of the platform demo and its view (the scene first loads).
  const std::string lab_file = write_lab(source, dir);
  {
    ChildProcess lab("hx", {"launch", lab_file, "--record", dir + "/rec", "--duration", "8"}, kRecordDomain,
                     dir + "/launch.log");
    ASSERT_EQ(lab.wait(std::chrono::seconds(60)), 0) << read_file(dir + "/launch.log");
  }
  std::string recording;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/rec"))
    if (entry.path().extension() == ".mcap") recording = entry.path().string();
  ASSERT_FALSE(recording.empty()) << "no recording in " << dir << "/rec\n" << read_file(dir + "/launch.log");

  // The replay into the bridge the page talks to, which may publish the replay's controls.
  const int port = free_port();
  ChildProcess bridge("hx_bridge",
                      {"--port", std::to_string(port), "--web-root", source + "/web", "--allow-publish",
                       "hx/replay/control", "--log-level", "info"},
                      kReplayDomain, dir + "/bridge.log");
  ASSERT_TRUE(wait_until([&] { return port_open(port) || !bridge.running(); }, 30.0)) << read_file(dir + "/bridge.log");
  ASSERT_TRUE(bridge.running()) << read_file(dir + "/bridge.log");
  ChildProcess replay("hx", {"replay", recording, "--loop", "--no-keys", "--priority", "0"}, kReplayDomain,
                      dir + "/replay.log");

  ChildProcess browser(node,
                       {source + "/tests/browser/replay_view.mjs", "--url", "http://127.0.0.1:" + std::to_string(port) + "/",
                        "--hx", binary_dir() + "/hx", "--chromium", chromium, "--screenshot",
                        artifacts + "/replay_view.png", "--result", dir + "/result.json", "--timeout-s", "120"},
                       kReplayDomain, dir + "/browser.log");
  const int code = browser.wait(std::chrono::seconds(180));
  const std::string browser_log = read_file(dir + "/browser.log");
  std::printf("%s", browser_log.c_str());
  EXPECT_TRUE(replay.running()) << read_file(dir + "/replay.log");
  EXPECT_TRUE(bridge.running()) << read_file(dir + "/bridge.log");
  replay.signal(SIGINT);
  bridge.signal(SIGTERM);
  replay.wait(std::chrono::seconds(15));
  bridge.wait(std::chrono::seconds(10));
  ASSERT_EQ(code, 0) << "replay_view.mjs failed (exit " << code << ")\n" << browser_log << "\n--- bridge\n"
                     << read_file(dir + "/bridge.log") << "\n--- replay\n" << read_file(dir + "/replay.log");
}

}  // namespace
}  // namespace hx::test
