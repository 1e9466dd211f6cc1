// The scene service's file (hx/scene/service_config.h): what hx_scene_service
// and fuzz_scene_service_yaml read from config/scenes/service.yaml.
#include "hx/scene/service_config.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "hx/core/config.h"

namespace hx::scene {
namespace {

std::string project_file() {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/config/scenes/service.yaml";
}

// Writes `text` to DIR/scenes/service.yaml and returns its path.
std::string write_service_file(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("hx_scene_service_config_test_" + std::to_string(::getpid())) / name / "scenes";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "service.yaml";
  std::ofstream(path) << text;
  return path.string();
}

const std::string kGood =
    "scene: small.yaml\n"
    "contact_region_m: {min: [-1, -1, -1], max: [1, 1, 2]}\n"
    "fingertip_proxy: {radius_m: 0.01}\n"
    "haptics: {proxy_radius_m: 0.05, stiffness_n_per_m_per_a: 800, damping_n_s_per_m: 4, force_limit_n: 20}\n";

std::string load_error(const std::string& path) {
  try {
    load_service_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ServiceConfig, TheProjectFileNamesItsSceneBesideItAndItsHaptics) {
  const ServiceConfig c = load_service_config(project_file());
  EXPECT_EQ(std::filesystem::path(c.scene_file).filename(), "paper_scale.yaml");
  EXPECT_TRUE(std::filesystem::is_regular_file(c.scene_file)) << c.scene_file;
  EXPECT_TRUE(c.contact_region.min().isApprox(Eigen::Vector3d(-0.6, -0.6, -0.6)));
  EXPECT_TRUE(c.contact_region.max().isApprox(Eigen::Vector3d(0.6, 0.6, 0.85)));
  EXPECT_DOUBLE_EQ(c.fingertip_proxy.radius_m, 0.008);
  EXPECT_DOUBLE_EQ(c.haptics.proxy.radius_m, 0.04);
  EXPECT_DOUBLE_EQ(c.effector_shape.radius_m, 0.04);  // the effector is the haptic proxy's sphere
  EXPECT_DOUBLE_EQ(c.haptics.stiffness_n_per_m_per_a, 1000.0);
  EXPECT_DOUBLE_EQ(c.haptics.damping_n_s_per_m, 5.0);
  EXPECT_DOUBLE_EQ(c.haptics.force_limit_n, 30.0);
  EXPECT_EQ(c.effector_contact_period_ns, 10'000'000);
  EXPECT_DOUBLE_EQ(c.box_coupling.stiffness_n_per_m, 3000.0);  // as config/cable/demo_env_world.yaml
  EXPECT_DOUBLE_EQ(c.box_coupling.damping_n_s_per_m, 20.0);
}

TEST(ServiceConfig, TheSceneOverrideReplacesTheFilesSceneAndTheRateDefaultsTo100Hz) {
  const std::string file = write_service_file("override", kGood);
  EXPECT_EQ(load_service_config(file).scene_file, std::filesystem::path(file).parent_path() / "small.yaml");
  EXPECT_EQ(load_service_config(file, "/elsewhere/book.yaml").scene_file, "/elsewhere/book.yaml");
  EXPECT_EQ(load_service_config(file).effector_contact_period_ns, 10'000'000);
}

TEST(ServiceConfig, TheBoxCouplingDefaultsToTheDemoEnvironmentsAndABadOneNamesFileLineAndValue) {
  const ServiceConfig defaults = load_service_config(write_service_file("coupling", kGood));
  EXPECT_DOUBLE_EQ(defaults.box_coupling.stiffness_n_per_m, 3000.0);
  EXPECT_DOUBLE_EQ(defaults.box_coupling.damping_n_s_per_m, 20.0);
  const std::string given = write_service_file(
      "coupling_given", "scene: small.yaml\ncontact_region_m: {min: [-1, -1, -1], max: [1, 1, 2]}\n"
                        "fingertip_proxy: {radius_m: 0.01}\n"
                        "haptics:\n  proxy_radius_m: 0.05\n  stiffness_n_per_m_per_a: 800\n  damping_n_s_per_m: 4\n"
                        "  force_limit_n: 20\n  object_stiffness_n_per_m: 1500\n  object_damping_n_s_per_m: -3\n");
  const std::string e = load_error(given);
  EXPECT_NE(e.find(given + ":10:"), std::string::npos) << e;
  EXPECT_NE(e.find("haptics.object_damping_n_s_per_m"), std::string::npos) << e;
  EXPECT_NE(e.find("-3"), std::string::npos) << e;
}

// Each bad value: the message names the file, the line and the value.
TEST(ServiceConfig, ABadValueNamesFileLineAndValue) {
  const std::string radius = write_service_file("radius", kGood + "effector_contact_rate_hz: 5000\n");
  const std::string e1 = load_error(radius);
  EXPECT_NE(e1.find(radius + ":5:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("effector_contact_rate_hz"), std::string::npos) << e1;
  EXPECT_NE(e1.find("5000"), std::string::npos) << e1;

  const std::string region = write_service_file(
      "region", "scene: small.yaml\ncontact_region_m:\n  min: [-1, -1, 3]\n  max: [1, 1, 2]\n"
                "fingertip_proxy: {radius_m: 0.01}\n");
  const std::string e2 = load_error(region);
  EXPECT_NE(e2.find(region + ":4:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("min 3.0"), std::string::npos) << e2;

  const std::string proxy = write_service_file(
      "proxy", "scene: small.yaml\ncontact_region_m: {min: [-1, -1, -1], max: [1, 1, 2]}\n"
               "fingertip_proxy:\n  radius_m: wide\n");
  const std::string e3 = load_error(proxy);
  EXPECT_NE(e3.find(proxy + ":4:"), std::string::npos) << e3;
  EXPECT_NE(e3.find("fingertip_proxy.radius_m"), std::string::npos) << e3;
  EXPECT_NE(e3.find("wide"), std::string::npos) << e3;
}

TEST(ServiceConfig, KeysThatMovedElsewhereSayWhere) {
  const std::string moved = write_service_file("moved", kGood + "world_from_platform_translation_m: [0, 0, 0.25]\n");
  const std::string e1 = load_error(moved);
  EXPECT_NE(e1.find(moved + ":5:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("config/frames.yaml"), std::string::npos) << e1;
  const std::string reach = write_service_file("reach", kGood + "reachable_half_extent_m: 0.5\n");
  EXPECT_NE(load_error(reach).find("contact_region_m"), std::string::npos);
  const std::string typo = write_service_file("typo", kGood + "haptic: {}\n");
  EXPECT_NE(load_error(typo).find("unknown key 'haptic'"), std::string::npos) << load_error(typo);
}

}  // namespace
}  // namespace hx::scene
