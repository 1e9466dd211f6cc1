// The lookup service's file (hx/lookup/service_config.h): what
// hx_lookup_service and fuzz_lookup_yaml read from config/glove/lookup.yaml.
#include "hx/lookup/service_config.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "hx/core/config.h"
#include "test_paths.h"

namespace hx::lookup {
namespace {

// A scratch directory with glove/lookup.yaml = `text` and the project's hand
// model as hand/right.yaml (the project's relative `../hand/right.yaml`).
std::string write_service_file(const std::string& name, const std::string& text) {
  const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/hx_service_config_" +
                          std::to_string(::getpid()) + "_" + name;
  std::system(("mkdir -p '" + dir + "/glove' '" + dir + "/hand' && cp '" + hx_source_path("config/hand/right.yaml") +
               "' '" + dir + "/hand/right.yaml'")
                  .c_str());
  std::ofstream(dir + "/glove/lookup.yaml") << text;
  return dir + "/glove/lookup.yaml";
}

constexpr const char* kMinimal =
    "hand_model: ../hand/right.yaml\n"
    "fixed_hand_pose: {position: [0, 0, 0.15], rpy_deg: [0, 0, 0]}\n";

TEST(ServiceConfig, TheProjectFileGivesThePosePredictionAndTheRestBand) {
  const ServiceConfig c = load_service_config(hx_source_path("config/glove/lookup.yaml"));
  EXPECT_EQ(c.lookup.lookup.samples, 128);
  EXPECT_DOUBLE_EQ(c.command_rate_hz, 0.0);  // a frame and a command per glove state
  EXPECT_EQ(c.answer_timeout_ns, 16'700'000);
  EXPECT_EQ(c.pose_timeout_ns, 200'000'000);
  EXPECT_DOUBLE_EQ(c.pose_prediction_s, 0.006);
  EXPECT_DOUBLE_EQ(c.prediction_noise_mps, 0.05);
  EXPECT_DOUBLE_EQ(c.prediction_noise_rad_s, 0.5);
  EXPECT_DOUBLE_EQ(c.rest_band_m, 0.0003);
  EXPECT_DOUBLE_EQ(c.rest_band_rad, 0.003);
  EXPECT_DOUBLE_EQ(c.rest_window_s, 1.0);
  EXPECT_TRUE(c.fixed_world_from_palm.translation().isApprox(Eigen::Vector3d(0.0, 0.0, 0.15)));
  // The hand model is found relative to the file.
  EXPECT_EQ(load_service_hand_model(c).side(), hand::Side::right);
}

TEST(ServiceConfig, AbsentKeysTakeTheDefaultsEveryGloveStateAndA16msAnswerTimeout) {
  const ServiceConfig c = load_service_config(write_service_file("minimal", kMinimal));
  EXPECT_DOUBLE_EQ(c.command_rate_hz, 0.0);
  EXPECT_EQ(c.answer_timeout_ns, 16'700'000);
}

TEST(ServiceConfig, AbsentKeysTakeTheDefaultsAndTheAnswerTimeoutIsHalfALimitedFrame) {
  const ServiceConfig c = load_service_config(write_service_file("minimal", std::string(kMinimal) + "command_rate_hz: 50\n"));
  EXPECT_DOUBLE_EQ(c.command_rate_hz, 50.0);
  EXPECT_EQ(c.side, hand::Side::right);
  EXPECT_EQ(c.max_answer_age_frames, 3);
  EXPECT_EQ(c.answer_timeout_ns, 10'000'000);  // 500 / 50 ms
  EXPECT_TRUE(c.use_platform_pose);
  EXPECT_EQ(c.pose_prediction_s, 0.0);
  EXPECT_DOUBLE_EQ(c.rest_band_m, 0.0003);
  EXPECT_DOUBLE_EQ(c.rest_band_rad, 0.003);
  EXPECT_DOUBLE_EQ(c.rest_window_s, 1.0);
  EXPECT_FALSE(c.every_state);
}

TEST(ServiceConfig, ALeftHandIsTheRightOneMirrored) {
  const ServiceConfig c = load_service_config(write_service_file("left", std::string(kMinimal) + "side: left\n"));
  ASSERT_EQ(c.side, hand::Side::left);
  const hand::HandModel left = load_service_hand_model(c);
  EXPECT_EQ(left.side(), hand::Side::left);
  EXPECT_EQ(left.hash(), hand::mirrored(hand::load_hand_model_file(c.hand_model_path)).hash());
}

// Each bad value: the message names the file, the line and the value.
TEST(ServiceConfig, ABadValueNamesFileLineAndValue) {
  struct Case {
    std::string line;
    std::string value;
  };
  for (const Case& bad : {Case{"pose_rest_band_mm: 20", "20"}, Case{"pose_prediction_ms: 250", "250"},
                          Case{"pose_rest_window_ms: -1", "-1"}, Case{"pose_prediction_noise_mps: .nan", ".nan"},
                          Case{"side: middle", "middle"}, Case{"command_rate_hz: fast", "fast"}}) {
    const std::string file = write_service_file("bad", std::string(kMinimal) + bad.line + "\n");
    try {
      load_service_config(file);
      ADD_FAILURE() << bad.line << ": accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file + ":3:"), std::string::npos) << what;
      EXPECT_NE(what.find(bad.line.substr(0, bad.line.find(':'))), std::string::npos) << what;
      EXPECT_NE(what.find(bad.value), std::string::npos) << what;
    }
  }
}

TEST(ServiceConfig, AMissingHandModelOrPoseIsNamed) {
  try {
    load_service_config(write_service_file("no_model", "fixed_hand_pose: {position: [0, 0, 0], rpy_deg: [0, 0, 0]}\n"));
    FAIL() << "accepted without hand_model";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("hand_model"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_service_config(write_service_file("no_pose", "hand_model: ../hand/right.yaml\n")), ConfigError);
}

}  // namespace
}  // namespace hx::lookup
