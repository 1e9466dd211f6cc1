// Fuzz target: the platform file loader (config/cable/platform.yaml), as
// the tension solver and the cable gateway read it:
// hx::tension::load_geometry and load_length_encoder on
// hx::parse_config(text, name). Input: the YAML text. Bad input must end in
// an exception (hx::ConfigError, std::invalid_argument from
// make_geometry, yaml-cpp's on odd keys); what is accepted must be a usable
// platform: every value finite and within the documented limits.
#include <algorithm>
#include <exception>
#include <string>

#include "fuzz_support.h"
#include "hx/core/config.h"
#include "hx/tension/geometry.h"

using hx::fuzz::within;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hx::ConfigNode root = hx::parse_config(text, "platform.yaml");
    const hx::tension::Geometry g = hx::tension::load_geometry(root);
    const hx::tension::LengthEncoder e = hx::tension::load_length_encoder(root);
    HX_FUZZ_CHECK(within(g.half_width_x_m, 0.05, 10.0) && within(g.half_width_y_m, 0.05, 10.0) &&
                  within(g.half_width_z_m, 0.05, 10.0));
    HX_FUZZ_CHECK(within(g.tension_min_n, 1e-3, 1e4) && within(g.tension_max_n, 1e-3, 1e4) &&
                  g.tension_min_n < g.tension_max_n);
    HX_FUZZ_CHECK(within(g.grasp_radius_min_m, 1e-3, 1.0) && g.grasp_radius_min_m < g.grasp_radius_max_m);
    HX_FUZZ_CHECK(g.grasp_radius_max_m < std::min({g.half_width_x_m, g.half_width_y_m, g.half_width_z_m}));
    for (const auto& anchor : g.frame_anchor) HX_FUZZ_CHECK(anchor.allFinite());
    HX_FUZZ_CHECK(e.counts_per_rev >= 1 && (e.edges_per_count == 1 || e.edges_per_count == 2 || e.edges_per_count == 4));
    HX_FUZZ_CHECK(within(e.pulley_diameter_m, 1e-4, 1.0));
    HX_FUZZ_CHECK(std::isfinite(e.length_quantum_m()) && e.length_quantum_m() > 0.0);
    // The effector at the centre with the smallest radius is inside the frame.
    hx::tension::EffectorPose pose;
    pose.grasp_radius_m = g.grasp_radius_min_m;
    HX_FUZZ_CHECK(hx::tension::pose_inside_frame(g, pose));
    for (double l : hx::tension::string_lengths(g, pose)) HX_FUZZ_CHECK(std::isfinite(l) && l > 0.0);
  } catch (const std::exception&) {
  }
  return 0;
}
