// world_config: config/world/world.yaml as shipped, defaults, and bad values
// named at their file:line.
#include "hx/world/world_config.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hx/core/config.h"

namespace hx::world {
namespace {

std::string source_dir() {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return root != nullptr ? root : "/work/main";
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hx_world_config_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

std::string error_of(const std::string& path) {
  try {
    load_world_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(WorldConfig, TheShippedFileNamesThePushSceneAtOneKilohertz) {
  const WorldConfig c = load_world_config(source_dir() + "/config/world/world.yaml");
  EXPECT_EQ(std::filesystem::path(c.scene_file).filename(), "push.yaml");
  EXPECT_TRUE(std::filesystem::exists(c.scene_file)) << c.scene_file;
  EXPECT_DOUBLE_EQ(c.dynamics.step_s, 0.001);
  EXPECT_DOUBLE_EQ(c.force_hold_s, 0.005);
  EXPECT_FALSE(c.dynamics.static_region_m.isEmpty());
  EXPECT_EQ(load_world_config(source_dir() + "/config/world/world.yaml", "/x/other.yaml").scene_file, "/x/other.yaml");
}

TEST(WorldConfig, BadValuesNameTheFileAndLine) {
  std::string e = error_of(write_file("rate.yaml", "scene: s.yaml\nstep_hz: 0\n"));
  EXPECT_NE(e.find("rate.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("step_hz"), std::string::npos) << e;
  e = error_of(write_file("region.yaml", "scene: s.yaml\nstatic_region_m: {min: [0, 0, 0], max: [1, -1, 1]}\n"));
  EXPECT_NE(e.find("region.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("min must be below max"), std::string::npos) << e;
  e = error_of(write_file("key.yaml", "scene: s.yaml\nforce_hold: 5\n"));
  EXPECT_NE(e.find("key.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'force_hold'"), std::string::npos) << e;
  e = error_of(write_file("noscene.yaml", "step_hz: 1000\n"));
  EXPECT_NE(e.find("scene"), std::string::npos) << e;
}

}  // namespace
}  // namespace hx::world
