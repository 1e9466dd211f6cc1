// The lookup service's file (config/glove/lookup.yaml) as hx_lookup_service
// reads it at start: the tables' and F⁻¹'s options and the materials
// (load_lookup_service_config), the hand model it names (relative to the
// file), the side, the rates and timeouts, the pose prediction, the resting
// hand's band (lookup::PoseRestFilter) and the fixed hand pose. The node and
// tests/fuzz/fuzz_lookup_yaml.cc both call load_service_config, so that the
// fuzzer tests the loader that runs.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <string>

#include "hx/hand/hand_model.h"
#include "hx/lookup/grasp.h"
#include "hx/lookup/inverse_mapping.h"

namespace hx::lookup {

struct ServiceConfig {
  LookupServiceConfig lookup;
  std::string hand_model_path;             // absolute, or relative to the working directory
  hand::Side side = hand::Side::right;
  double command_rate_hz = 0.0;            // 0: every glove state; > 0: at most this rate
  int max_answer_age_frames = 3;
  int64_t answer_timeout_ns = 16'700'000;  // default: 16.7 ms, or half a limited frame period
  bool every_state = false;                // no rate limit even with command_rate_hz (the node's --every-state)
  int64_t pose_timeout_ns = 200'000'000;
  bool use_platform_pose = true;
  double pose_prediction_s = 0.0;          // 0: the estimate as it is
  double prediction_noise_mps = 0.05;
  double prediction_noise_rad_s = 0.5;
  double rest_band_m = 0.0003;             // pose_rest_*: lookup::PoseRestFilter
  double rest_band_rad = 0.003;
  double rest_window_s = 1.0;             // a time, whatever the glove's rate
  Eigen::Isometry3d fixed_world_from_palm = Eigen::Isometry3d::Identity();
  GraspOptions grasp;                      // grasp_*_tolerance: hx/lookup/{glove}/grasp
};

/// Reads a lookup service file. Throws hx::ConfigError naming file:line,
/// the key and the offending value.
ServiceConfig load_service_config(const std::string& path);

/// The hand model the file names, mirrored for a left hand. Throws
/// hx::ConfigError / std::invalid_argument (hand::load_hand_model_file).
hand::HandModel load_service_hand_model(const ServiceConfig& config);

}  // namespace hx::lookup
