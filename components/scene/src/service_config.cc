#include "hx/scene/service_config.h"

#include <cmath>
#include <vector>

#include "hx/core/config.h"

namespace hx::scene {

ServiceConfig load_service_config(const std::string& file, const std::string& scene_override) {
  const ConfigNode root = load_config(file);
  if (root.has("world_from_platform_translation_m"))
    root.child("world_from_platform_translation_m")
        .fail("world_from_platform is set in config/frames.yaml now, published by hx_frames on hx/frames/static "
              "(docs/frames.md); remove it here");
  if (root.has("reachable_half_extent_m"))
    root.child("reachable_half_extent_m")
        .fail("replaced by contact_region_m: {min: [x, y, z], max: [x, y, z]} (the world box where contact is modelled)");
  root.expect_only_keys({"scene", "contact_region_m", "fingertip_proxy", "haptics", "effector",
                         "effector_contact_rate_hz"});
  ServiceConfig c;
  c.scene_file = scene_override.empty() ? hx::resolve_relative_to(file, root.get<std::string>("scene")) : scene_override;
  const ConfigNode region = root.child("contact_region_m");
  region.expect_only_keys({"min", "max"});
  const std::vector<double> lo = region.get_vector("min", 3);
  const std::vector<double> hi = region.get_vector("max", 3);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || !(lo[k] < hi[k]))
      region.child("max").fail("expected finite min < max on every axis, got min " + std::to_string(lo[k]) +
                               ", max " + std::to_string(hi[k]));
  }
  c.contact_region = Eigen::AlignedBox3d(Eigen::Vector3d(lo[0], lo[1], lo[2]), Eigen::Vector3d(hi[0], hi[1], hi[2]));
  const ConfigNode proxy = root.child("fingertip_proxy");
  proxy.expect_only_keys({"radius_m"});
  c.fingertip_proxy.radius_m = proxy.get_in_range<double>("radius_m", 0.001, 0.05);
  const ConfigNode haptics = root.child("haptics");
  haptics.expect_only_keys({"proxy_radius_m", "stiffness_n_per_m_per_a", "damping_n_s_per_m", "force_limit_n",
                            "object_stiffness_n_per_m", "object_damping_n_s_per_m"});
  c.haptics.proxy.radius_m = haptics.get_in_range<double>("proxy_radius_m", 0.001, 0.2);
  c.haptics.stiffness_n_per_m_per_a = haptics.get_in_range<double>("stiffness_n_per_m_per_a", 0.0, 1e5);
  c.haptics.damping_n_s_per_m = haptics.get_in_range<double>("damping_n_s_per_m", 0.0, 1e3);
  c.haptics.force_limit_n = haptics.get_in_range<double>("force_limit_n", 0.0, 200.0);
  // The hand-box coupling (docs/scene.md, "Coupling"), as the demo environment's.
  c.box_coupling.stiffness_n_per_m =
      haptics.get_in_range_or<double>("object_stiffness_n_per_m", 0.0, 1e6, c.box_coupling.stiffness_n_per_m);
  c.box_coupling.damping_n_s_per_m =
      haptics.get_in_range_or<double>("object_damping_n_s_per_m", 0.0, 1e4, c.box_coupling.damping_n_s_per_m);
  c.effector_shape.radius_m = c.haptics.proxy.radius_m;
  c.effector_contact_period_ns =
      static_cast<int64_t>(1e9 / root.get_in_range_or<double>("effector_contact_rate_hz", 1.0, 1000.0, 100.0));
  return c;
}

}  // namespace hx::scene
