// Fuzz target: the lookup service's configuration (config/glove/lookup.yaml)
// and the hand model it names (config/hand/right.yaml), loaded as
// hx_lookup_service loads them at start, with the same functions
// (hx/lookup/service_config.h: load_service_config, then
// load_service_hand_model, mirrored for a left hand), then what the service
// builds from them: the lookup tables (rebuild_if_changed; for at most 1024
// samples per finger, to keep executions short) and the forward kinematics
// at the fixed hand pose.
//
// Input: the service file's text, optionally followed by a line
// "#---- hand model" and the hand model's text (without it, the hand model
// is the project's config/hand/right.yaml). They are written to a scratch
// directory as glove/lookup.yaml and hand/right.yaml, so that the project's
// `hand_model: ../hand/right.yaml` finds the second.
//
// A bad file ends in an exception (hx::ConfigError; std::invalid_argument
// from the model's and the material table's checks; yaml-cpp's
// conversions); an accepted pair must give finite tables and kinematics.
#include <cmath>
#include <exception>
#include <string>

#include "fuzz_support.h"
#include "hx/hand/forward_kinematics.h"
#include "hx/hand/hand_model.h"
#include "hx/lookup/inverse_mapping.h"
#include "hx/lookup/lookup_table.h"
#include "hx/lookup/service_config.h"

namespace lookup = hx::lookup;
namespace hand = hx::hand;
using hx::fuzz::within;

namespace {

std::string& default_hand_model() {
  static std::string text;
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  default_hand_model() = hx::fuzz::read_file(hx::fuzz::source_dir() + "/config/hand/right.yaml");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const hx::fuzz::SplitInput input =
      hx::fuzz::split_at_marker(std::string(reinterpret_cast<const char*>(data), size), "#---- hand model");
  const std::string dir = hx::fuzz::scratch_dir();
  hx::fuzz::write_file(dir + "/glove/lookup.yaml", input.first);
  hx::fuzz::write_file(dir + "/hand/right.yaml", input.found ? input.second : default_hand_model());
  try {
    const lookup::ServiceConfig config = lookup::load_service_config(dir + "/glove/lookup.yaml");
    HX_FUZZ_CHECK(within(config.command_rate_hz, 0.0, 200.0) && config.pose_timeout_ns > 0);
    HX_FUZZ_CHECK(config.answer_timeout_ns > 0 && config.max_answer_age_frames >= 1);
    HX_FUZZ_CHECK(config.lookup.lookup.samples >= 2);
    HX_FUZZ_CHECK(config.fixed_world_from_palm.matrix().allFinite());
    HX_FUZZ_CHECK(within(config.pose_prediction_s, 0.0, 0.2));
    HX_FUZZ_CHECK(within(config.prediction_noise_mps, 0.0, 10.0) && within(config.prediction_noise_rad_s, 0.0, 100.0));
    HX_FUZZ_CHECK(within(config.rest_band_m, 0.0, 0.01) && within(config.rest_band_rad, 0.0, 0.1));
    HX_FUZZ_CHECK(within(config.rest_window_s, 0.0, 2.0));
    const hand::HandModel model = lookup::load_service_hand_model(config);
    HX_FUZZ_CHECK(within(model.hand_length_m(), 0.10, 0.30));
    for (int f = 0; f < hand::kFingerCount; ++f) {
      HX_FUZZ_CHECK(std::isfinite(model.finger_length_m(f)) && model.finger_length_m(f) >= 0.0);
    }

    hand::HandData state(model);
    hand::GloveParameters glove;
    for (double bend : {0.0, 0.5, 1.0}) {
      glove.bend.fill(bend);
      glove.abduction.fill(bend);
      glove.thumb_cmc_flex = bend;
      hand::forward_kinematics(model, config.fixed_world_from_palm, glove, state);
      for (const Eigen::Vector3d& tip : state.fingertip_world) HX_FUZZ_CHECK(tip.allFinite());
    }
    if (config.lookup.lookup.samples <= 1024) {
      lookup::LookupTables tables;
      HX_FUZZ_CHECK(lookup::rebuild_if_changed(model, config.lookup.lookup, tables));
      for (const lookup::FingerCurve& curve : tables.fingers) {
        HX_FUZZ_CHECK(curve.vertex_count() == config.lookup.lookup.samples);
        for (const Eigen::Vector3d& p : curve.points_curve) HX_FUZZ_CHECK(p.allFinite());
        for (int v = 0; v < curve.vertex_count(); ++v) HX_FUZZ_CHECK(within(curve.bend(v), 0.0, 1.0));
      }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
