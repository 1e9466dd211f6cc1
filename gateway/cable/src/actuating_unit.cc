#include "hx/cable_gateway/actuating_unit.h"

#include <algorithm>
#include <cmath>

namespace hx::cable_gateway {

double MotorParams::reflected_mass_kg() const {
  return (rotor_inertia_kg_m2 + pulley_inertia_kg_m2) / (pulley_radius_m * pulley_radius_m);
}

ActuatingUnitModel load_actuating_unit(const hx::ConfigNode& node, const tension::LengthEncoder& encoder) {
  ActuatingUnitModel model;
  model.encoder = encoder;
  if (auto m = node.optional_child("motor")) {
    m->expect_only_keys({"rotor_inertia_kg_m2", "pulley_inertia_kg_m2", "pulley_radius_m", "max_force_n",
                         "coulomb_friction_n", "viscous_friction_n_s_per_m"});
    MotorParams& p = model.motor;
    p.rotor_inertia_kg_m2 = m->get_in_range_or<double>("rotor_inertia_kg_m2", 1e-9, 1e-2, p.rotor_inertia_kg_m2);
    p.pulley_inertia_kg_m2 = m->get_in_range_or<double>("pulley_inertia_kg_m2", 0.0, 1e-2, p.pulley_inertia_kg_m2);
    p.pulley_radius_m = m->get_in_range_or<double>("pulley_radius_m", 1e-3, 0.1, p.pulley_radius_m);
    p.max_force_n = m->get_in_range_or<double>("max_force_n", 0.1, 1000.0, p.max_force_n);
    p.coulomb_friction_n = m->get_in_range_or<double>("coulomb_friction_n", 0.0, 10.0, p.coulomb_friction_n);
    p.viscous_friction_n_s_per_m =
        m->get_in_range_or<double>("viscous_friction_n_s_per_m", 0.0, 100.0, p.viscous_friction_n_s_per_m);
  }
  if (auto s = node.optional_child("force_sensor")) {
    s->expect_only_keys({"range_n", "noise_sigma_n"});
    model.force_sensor.range_n = s->get_in_range_or<double>("range_n", 1.0, 1e4, model.force_sensor.range_n);
    model.force_sensor.noise_sigma_n =
        s->get_in_range_or<double>("noise_sigma_n", 0.0, 10.0, model.force_sensor.noise_sigma_n);
  }
  if (auto s = node.optional_child("string")) {
    s->expect_only_keys({"axial_stiffness_n", "axial_damping_n_s"});
    model.string.axial_stiffness_n = s->get_in_range_or<double>("axial_stiffness_n", 10.0, 1e7, model.string.axial_stiffness_n);
    model.string.axial_damping_n_s = s->get_in_range_or<double>("axial_damping_n_s", 0.0, 1e4, model.string.axial_damping_n_s);
  }
  return model;
}

std::int64_t encoder_count(const tension::LengthEncoder& encoder, double payout_change_m) {
  return static_cast<std::int64_t>(std::floor(payout_change_m / encoder.length_quantum_m()));
}

double force_sensor_reading(const ForceSensorParams& sensor, double tension_n, double noise_n) {
  return std::clamp(2.0 * tension_n + noise_n, -sensor.range_n, sensor.range_n);
}

double string_tension(const StringParams& string, double free_length_m, double geometric_length_m,
                      double stretch_rate_mps) {
  const double stretch_m = geometric_length_m - free_length_m;
  if (stretch_m <= 0.0) return 0.0;
  const double tension = (string.axial_stiffness_n * stretch_m + string.axial_damping_n_s * stretch_rate_mps) / free_length_m;
  return std::max(0.0, tension);
}

}  // namespace hx::cable_gateway
