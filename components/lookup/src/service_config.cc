#include "hx/lookup/service_config.h"

#include "hx/core/config.h"
#include "hx/core/frames.h"

namespace hx::lookup {

ServiceConfig load_service_config(const std::string& path) {
  const ConfigNode root = load_config(path);
  ServiceConfig c;
  c.lookup = load_lookup_service_config(root);  // checks every key
  const std::string model = root.get<std::string>("hand_model");
  c.hand_model_path = hx::resolve_relative_to(path, model);
  const std::string side = root.get_or<std::string>("side", "right");
  if (side == "left") c.side = hand::Side::left;
  else if (side != "right") root.child("side").fail("expected 'right' or 'left', got '" + side + "'");
  // 0 (the default): a frame and a command per glove state, at the glove's
  // rate; a positive rate limits them (the paper's 30 Hz).
  c.command_rate_hz = root.get_in_range_or<double>("command_rate_hz", 0.0, 200.0, 0.0);
  c.max_answer_age_frames = root.get_in_range_or<int>("max_answer_age_frames", 1, 100, 3);
  // Default: half a limited frame period, or 16.7 ms (half the paper's 30 Hz
  // period: a scene answers in about a millisecond, and a later frame re-arms it).
  const double timeout_ms = c.command_rate_hz > 0.0 ? 500.0 / c.command_rate_hz : 16.7;
  c.answer_timeout_ns =
      static_cast<int64_t>(root.get_in_range_or<double>("answer_timeout_ms", 1.0, 1000.0, timeout_ms) * 1e6);
  c.pose_timeout_ns = static_cast<int64_t>(root.get_in_range_or<double>("pose_timeout_ms", 1.0, 1e5, 200.0) * 1e6);
  c.use_platform_pose = root.get_or<bool>("use_platform_pose", true);
  c.pose_prediction_s = root.get_in_range_or<double>("pose_prediction_ms", 0.0, 200.0, 0.0) * 1e-3;
  c.prediction_noise_mps = root.get_in_range_or<double>("pose_prediction_noise_mps", 0.0, 10.0, 0.05);
  c.prediction_noise_rad_s = root.get_in_range_or<double>("pose_prediction_noise_rad_s", 0.0, 100.0, 0.5);
  c.rest_band_m = root.get_in_range_or<double>("pose_rest_band_mm", 0.0, 10.0, 0.3) * 1e-3;
  c.rest_band_rad = root.get_in_range_or<double>("pose_rest_band_mrad", 0.0, 100.0, 3.0) * 1e-3;
  c.rest_window_s = root.get_in_range_or<double>("pose_rest_window_ms", 0.0, 2000.0, 1000.0) * 1e-3;
  c.fixed_world_from_palm = load_pose(root.child("fixed_hand_pose"));
  c.grasp.engage_tolerance = root.get_in_range_or<double>("grasp_engage_tolerance", 0.0, 0.5, 0.01);
  c.grasp.release_tolerance = root.get_in_range_or<double>("grasp_release_tolerance", 0.0, 0.5, 0.05);
  if (c.grasp.release_tolerance < c.grasp.engage_tolerance)
    root.child(root.has("grasp_release_tolerance") ? "grasp_release_tolerance" : "grasp_engage_tolerance")
        .fail("must be at least grasp_engage_tolerance (" + std::to_string(c.grasp.engage_tolerance) +
              "): a grasp would end the moment it begins");
  return c;
}

hand::HandModel load_service_hand_model(const ServiceConfig& config) {
  const hand::HandModel right = hand::load_hand_model_file(config.hand_model_path);
  return config.side == hand::Side::left ? hand::mirrored(right) : right;
}

}  // namespace hx::lookup
