// Checks where the default configuration files are found: $HX_CONFIG_DIR
// first, else the source tree's config/ that the build baked in.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "hx/core/config_path.h"

namespace hx {
namespace {

class ConfigPath : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* env = std::getenv("HX_CONFIG_DIR")) saved_ = env, had_ = true;
    unsetenv("HX_CONFIG_DIR");
  }
  void TearDown() override {
    if (had_) setenv("HX_CONFIG_DIR", saved_.c_str(), 1);
    else unsetenv("HX_CONFIG_DIR");
  }
  std::string saved_;
  bool had_ = false;
};

TEST_F(ConfigPath, EnvironmentDirectoryComesFirst) {
  setenv("HX_CONFIG_DIR", "/etc/hx-lab", 1);
  EXPECT_EQ(config_directory(), "/etc/hx-lab");
  EXPECT_EQ(default_config_path("cable/gateway.yaml"), "/etc/hx-lab/cable/gateway.yaml");
}

TEST_F(ConfigPath, EmptyEnvironmentCountsAsUnset) {
  setenv("HX_CONFIG_DIR", "", 1);
  EXPECT_EQ(config_directory(), config_directory_candidates().back());
}

TEST_F(ConfigPath, WithoutEnvironmentTheSourceTreeConfigHasTheProjectFiles) {
  const std::string dir = config_directory();
  EXPECT_EQ(dir, config_directory_candidates().front());
  EXPECT_EQ(std::filesystem::path(dir).filename(), "config");
  for (const char* file : {"frames.yaml", "cable/gateway.yaml", "glove/sim.yaml", "dds/hx_profiles.xml"})
    EXPECT_TRUE(std::filesystem::is_regular_file(default_config_path(file))) << default_config_path(file);
}

}  // namespace
}  // namespace hx
