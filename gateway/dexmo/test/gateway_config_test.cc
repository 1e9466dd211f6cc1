// The glove gateway's file (hx/dexmo_gateway/gateway_config.h): what
// hx_dexmo_gateway and fuzz_glove_gateway_yaml read from config/glove/sim.yaml.
#include "hx/dexmo_gateway/gateway_config.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "hx/core/config.h"
#include "test_paths.h"

namespace hx::dexmo_gateway {
namespace {

// The project's file with `line` in place of the line that starts with `key`.
std::string project_file_with(const std::string& name, const std::string& key, const std::string& line) {
  std::ifstream in(hx_source_path("config/glove/sim.yaml"));
  const std::string path = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/hx_gateway_config_" +
                           std::to_string(::getpid()) + "_" + name + ".yaml";
  std::ofstream out(path);
  std::string text;
  while (std::getline(in, text)) out << (text.rfind(key, 0) == 0 ? line : text) << "\n";
  return path;
}

std::string load_error(const std::string& path) {
  try {
    load_gateway_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(GatewayConfig, TheProjectFileBuildsTheSimGloveWithItsSafety) {
  const GatewayConfig c = load_gateway_config(hx_source_path("config/glove/sim.yaml"));
  ASSERT_NE(c.driver, nullptr);
  EXPECT_EQ(c.side, hand::Side::right);
  EXPECT_EQ(c.loop_rate_hz, 100.0);
  EXPECT_EQ(c.safety.command_timeout_ns, 100'000'000);
  EXPECT_EQ(c.safety.max_stiffness, 1.5);
}

TEST(GatewayConfig, ALeftGloveIsRead) {
  EXPECT_EQ(load_gateway_config(project_file_with("left", "side:", "side: left")).side, hand::Side::left);
}

// Each bad value: the message names the file, the line and the value.
TEST(GatewayConfig, ABadValueNamesFileLineAndValue) {
  const std::string side = project_file_with("side", "side:", "side: middle");
  const std::string e1 = load_error(side);
  EXPECT_NE(e1.find(side + ":3:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("'middle'"), std::string::npos) << e1;
  const std::string rate = project_file_with("rate", "loop_rate_hz:", "loop_rate_hz: 0");
  const std::string e2 = load_error(rate);
  EXPECT_NE(e2.find(rate + ":4:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("loop_rate_hz"), std::string::npos) << e2;
  EXPECT_NE(e2.find("value 0"), std::string::npos) << e2;
  const std::string driver = project_file_with("driver", "driver:", "driver: dexmo_usb");
  EXPECT_NE(load_error(driver).find(driver + ":2:"), std::string::npos) << load_error(driver);
  const std::string typo = project_file_with("typo", "loop_rate_hz:", "loop_rate: 100");
  EXPECT_NE(load_error(typo).find("unknown key 'loop_rate'"), std::string::npos) << load_error(typo);
}

}  // namespace
}  // namespace hx::dexmo_gateway
