// hx_world's moving box drawn at its poses, in a real browser and in
// Foxglove's path (issue 27, "Seen"), between real processes on DDS domain
// 180: hx_bridge on a free port serving web/ and hx_view on a scene of a
// table and one movable box (written here), then tests/browser/world_view.mjs
// (headless chromium, and a Foxglove client through the same bridge). When
// the page draws the scene (READY) hx_world starts with gravity 0.1 m/s^2:
// the box falls 0.46 m in 3.0 s, slowly enough for the page's first render
// of it (after the bridge has discovered hx_world, about 1 s on this
// machine) to be well above where it lands (its projection apart from the
// resting box's while the first render comes within 2.2 s). When the box
// rests and the page drew it there (LANDED) hx_world stops, and the page must
// grey it. The script's checks are in its header. The 3-D canvas at the
// renders it judges: <build>/test-artifacts/world_view_{falling,landed,silent}.png.
// ctest -L browser.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "support/child_process.h"
#include "support/tcp_ports.h"

namespace hx::test {
namespace {

constexpr int kDomain = 180;

/// $name, or `fallback` when unset, empty or a CMake NOTFOUND.
std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  if (!value || !*value || std::string(value).find("NOTFOUND") != std::string::npos) return fallback;
  return value;
}

bool exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

// The table's top face at z = -0.10 m (as config/scenes/push.yaml's), wood
// (the second material: hx_view draws it brown, apart from the box's silent
// grey); the 12 cm box's centre 0.46 m above where it comes to rest (z =
// -0.04), where it projects clear of the world axes and the platform's frame.
constexpr const char* kScene = R"(name: drop
materials:
  - {name: plaster, glove_stiffness: 1.0, friction: 0.5}
  - {name: wood, glove_stiffness: 1.2, friction: 0.4}
objects:
  - {name: table_top, box: [0.8, 0.6, 0.04], translation: [0.0, 0.0, -0.12], material: wood}
  - name: box
    box: [0.12, 0.12, 0.12]
    translation: [0.22, 0.18, 0.42]
    material: wood
    movable: {mass_kg: 0.2, restitution: 0.0}
)";

constexpr const char* kWorld = R"(scene: drop.yaml
step_hz: 1000
gravity_mps2: [0, 0, -0.1]
resume_wait_ms: 0
)";

std::string wait_for_line(const std::string& log, const std::string& line, ChildProcess& browser, double seconds) {
  wait_until([&] { return read_file(log).find(line) != std::string::npos || !browser.running(); }, seconds);
  return read_file(log);
}

TEST(WorldView, MovingBoxDrawnAtItsPosesInChromiumAndFoxglove) {
  const std::string source = source_dir();
  const std::string node = env_or("HX_NODE", "/usr/bin/node");
  const std::string chromium = env_or("HX_CHROMIUM", "/usr/bin/chromium");
  ASSERT_TRUE(exists(chromium)) << chromium << " missing: deploy/install-deps --tests installs Debian's chromium";
  ASSERT_TRUE(exists(source + "/tests/browser/node_modules/puppeteer-core/package.json"))
      << "puppeteer-core missing in tests/browser: deploy/install-deps --tests installs it";
  ASSERT_TRUE(exists(source + "/tests/bridge_client/node_modules/@foxglove/ws-protocol/package.json"))
      << "@foxglove/ws-protocol missing in tests/bridge_client: deploy/install-deps --tests installs it";
  ASSERT_TRUE(exists(source + "/web/dist/hxview.js"))
      << "web/dist/hxview.js missing: deploy/install-deps builds it (cd web && npm install && npm run build)";

  const std::string dir = scratch_dir("world_view");
  const std::string artifacts = env_or("HX_BINARY_DIR", "/tmp") + "/test-artifacts";
  std::system(("mkdir -p '" + artifacts + "'").c_str());
  std::ofstream(dir + "/drop.yaml") << kScene;
  std::ofstream(dir + "/world.yaml") << kWorld;
  const int port = free_port();

  ChildProcess bridge("hx_bridge", {"--port", std::to_string(port), "--web-root", source + "/web", "--log-level", "info"},
                      kDomain, dir + "/bridge.log");
  ChildProcess view("hx_view", {"--scene", dir + "/drop.yaml", "--log-level", "warn"}, kDomain, dir + "/view.log");
  ASSERT_TRUE(wait_until([&] { return port_open(port) || !bridge.running(); }, 30.0)) << read_file(dir + "/bridge.log");
  ASSERT_TRUE(bridge.running()) << read_file(dir + "/bridge.log");

  const std::string log = dir + "/browser.log";
  ChildProcess browser(node,
                       {source + "/tests/browser/world_view.mjs", "--url", "http://127.0.0.1:" + std::to_string(port) + "/",
                        "--chromium", chromium, "--screenshots", artifacts + "/world_view", "--result",
                        dir + "/result.json", "--timeout-s", "60"},
                       kDomain, log);
  const bool ready = wait_for_line(log, "READY", browser, 60.0).find("READY") != std::string::npos;
  std::optional<ChildProcess> world;
  if (ready) {
    world.emplace("hx_world", std::vector<std::string>{"--config", dir + "/world.yaml", "--priority", "0"}, kDomain,
                  dir + "/world.log");
    if (wait_for_line(log, "LANDED", browser, 60.0).find("LANDED") != std::string::npos) world->signal(SIGTERM);
  }
  const int code = browser.wait(std::chrono::seconds(90));
  const std::string browser_log = read_file(log);
  std::printf("%s", browser_log.c_str());
  EXPECT_TRUE(ready) << "world_view.mjs never printed READY";
  if (world) {
    EXPECT_EQ(world->wait(std::chrono::seconds(10)), 0) << read_file(dir + "/world.log");
  }
  EXPECT_TRUE(bridge.running()) << read_file(dir + "/bridge.log");
  EXPECT_TRUE(view.running()) << read_file(dir + "/view.log");
  bridge.signal(SIGTERM);
  view.signal(SIGTERM);
  bridge.wait(std::chrono::seconds(10));
  view.wait(std::chrono::seconds(10));
  ASSERT_EQ(code, 0) << "world_view.mjs failed (exit " << code << ")\n" << browser_log << "\n--- bridge\n"
                     << read_file(dir + "/bridge.log") << "\n--- view\n" << read_file(dir + "/view.log") << "\n--- world\n"
                     << (world ? read_file(dir + "/world.log") : std::string());
}

}  // namespace
}  // namespace hx::test
