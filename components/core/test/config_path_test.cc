// Checks where the default configuration files are found: $HX_CONFIG_DIR
// first, else <exe>/../share/hx/config (in the build tree a link to the
// source's config/), else hx/config under $XDG_DATA_DIRS.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hx/core/config_path.h"

namespace hx {
namespace {

class ConfigPath : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"HX_CONFIG_DIR", "XDG_DATA_DIRS"}) {
      if (const char* env = std::getenv(name)) saved_[name] = env;
      unsetenv(name);
    }
  }
  void TearDown() override {
    for (const char* name : {"HX_CONFIG_DIR", "XDG_DATA_DIRS"}) {
      if (saved_.count(name)) setenv(name, saved_[name].c_str(), 1);
      else unsetenv(name);
    }
  }
  std::map<std::string, std::string> saved_;
};

TEST_F(ConfigPath, EnvironmentDirectoryComesFirst) {
  setenv("HX_CONFIG_DIR", "/etc/hx-lab", 1);
  EXPECT_EQ(config_directory(), "/etc/hx-lab");
  EXPECT_EQ(default_config_path("cable/gateway.yaml"), "/etc/hx-lab/cable/gateway.yaml");
}

TEST_F(ConfigPath, EmptyEnvironmentCountsAsUnset) {
  const std::string unset = config_directory();
  setenv("HX_CONFIG_DIR", "", 1);
  EXPECT_EQ(config_directory(), unset);
}

TEST_F(ConfigPath, FirstCandidateIsRelativeToTheExecutableThenTheXdgDataDirs) {
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");
  const std::string beside = (exe.parent_path() / ".." / "share" / "hx" / "config").lexically_normal().string();
  EXPECT_EQ(share_directory() + "/config", beside);
  EXPECT_EQ(config_directory_candidates(),
            (std::vector<std::string>{beside, "/usr/local/share/hx/config", "/usr/share/hx/config"}));
  setenv("XDG_DATA_DIRS", "/opt/lab/share/::/srv/", 1);
  EXPECT_EQ(config_directory_candidates(),
            (std::vector<std::string>{beside, "/opt/lab/share/hx/config", "/srv/hx/config"}));
}

TEST_F(ConfigPath, TheBuildTreeLinksItsShareToTheSourceTreeConfig) {
  const char* source = std::getenv("HX_SOURCE_DIR");
  if (!source) GTEST_SKIP() << "HX_SOURCE_DIR not set (run through ctest)";
  EXPECT_EQ(std::filesystem::canonical(config_directory()), std::filesystem::canonical(std::string(source) + "/config"));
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
