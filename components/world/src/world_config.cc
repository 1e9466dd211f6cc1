#include "hx/world/world_config.h"

#include "hx/core/config.h"

namespace hx::world {

WorldConfig load_world_config(const std::string& file, const std::string& scene_override) {
  const ConfigNode root = load_config(file);
  root.expect_only_keys({"scene", "step_hz", "gravity_mps2", "static_region_m", "solver_iterations", "force_hold_ms",
                         "resume_wait_ms", "resume_file"});
  WorldConfig c;
  c.scene_file = scene_override.empty() ? resolve_relative_to(file, root.get<std::string>("scene")) : scene_override;
  c.dynamics.step_s = 1.0 / root.get_in_range_or<double>("step_hz", 10.0, 20000.0, 1000.0);
  if (root.has("gravity_mps2")) {
    const std::vector<double> g = root.get_vector("gravity_mps2", 3);
    c.dynamics.gravity_mps2 = Eigen::Vector3d(g[0], g[1], g[2]);
    if (!c.dynamics.gravity_mps2.allFinite() || c.dynamics.gravity_mps2.norm() > 100.0)
      root.child("gravity_mps2").fail("expected a finite vector of at most 100 m/s^2");
  }
  if (auto region = root.optional_child("static_region_m")) {
    region->expect_only_keys({"min", "max"});
    const std::vector<double> lo = region->get_vector("min", 3), hi = region->get_vector("max", 3);
    c.dynamics.static_region_m = Eigen::AlignedBox3d(Eigen::Vector3d(lo[0], lo[1], lo[2]), Eigen::Vector3d(hi[0], hi[1], hi[2]));
    if (!(c.dynamics.static_region_m.min().array() < c.dynamics.static_region_m.max().array()).all())
      region->fail("min must be below max on every axis");
  }
  c.dynamics.solver_iterations = root.get_in_range_or<int>("solver_iterations", 1, 1000, c.dynamics.solver_iterations);
  c.force_hold_s = 1e-3 * root.get_in_range_or<double>("force_hold_ms", 0.0, 1000.0, 1e3 * c.force_hold_s);
  c.resume_wait_s = 1e-3 * root.get_in_range_or<double>("resume_wait_ms", 0.0, 60000.0, 1e3 * c.resume_wait_s);
  if (root.has("resume_file")) c.resume_file = resolve_relative_to(file, root.get<std::string>("resume_file"));
  return c;
}

}  // namespace hx::world
