// Physical model of one actuating unit (paper sec. 5, Fig. 10): brushless DC
// motor with its winding pulley, a separate encoder pulley (500-hole disk),
// a force sensor whose pulley the string wraps (it reads twice the tension)
// and the elastic string out to the effector. Pure functions; the sim driver
// integrates them.
//
// Every constant's source (see also config/cable/gateway.yaml):
//   rotor inertia 20 g cm^2 = 2.0e-6 kg m^2 ........ paper sec. 5
//   max force at the string 30 N .................... paper sec. 5
//   pulley radius 7.5 mm (our choice): 30 N needs 0.225 N m, in the peak
//     torque range of brushless motors of this rotor inertia; the pulley
//     (aluminium drum, 15 mm diameter, ~8 g) adds ~0.5e-6 kg m^2, so the
//     inertia seen at the string is (2.0e-6 + 0.5e-6) / 0.0075^2 = 0.044 kg
//   encoder: 500 counts/rev, 10 mm pulley (platform.yaml): 62.8 um/count
//   force sensor: 125 N range, reads 2 T (paper sec. 5)
//   string: 0.5 mm braided UHMWPE line, E ~ 100 GPa, A ~ 0.2 mm^2:
//     EA = 20 kN; tension = EA * stretch / free_length (1 N = 43 um of
//     stretch on 0.85 m: less than one encoder count)
#pragma once

#include <cstdint>

#include "hx/core/config.h"
#include "hx/tension/geometry.h"

namespace hx::cable_gateway {

struct MotorParams {
  double rotor_inertia_kg_m2 = 2.0e-6;
  double pulley_inertia_kg_m2 = 0.5e-6;
  double pulley_radius_m = 0.0075;
  double max_force_n = 30.0;              // at the string: torque limit / radius
  double coulomb_friction_n = 0.10;       // bearings, guide pulleys; at the string
  double viscous_friction_n_s_per_m = 0.2;

  /// (rotor + pulley inertia) / radius^2: the mass the string must move.
  double reflected_mass_kg() const;
  double max_torque_nm() const { return max_force_n * pulley_radius_m; }
};

struct ForceSensorParams {
  double range_n = 125.0;        // reading saturates at +-range
  double noise_sigma_n = 0.05;   // Gaussian, on the reading (2 T)
};

struct StringParams {
  double axial_stiffness_n = 20000.0;  // EA; stiffness = EA / free length
  /// Damping coefficient times free length (N s): damping = this / length.
  /// Lumped damping of string, guide pulleys, sensor knee and the soft
  /// tissue under the exoskeleton: damping ratio ~0.4 of the motor-string
  /// mode at 0.8 m. Needed: with P = 0.8 sampled at 1 kHz the force loop
  /// destabilises that mode below ~0.15 (axial_damping_n_s < ~3 is unstable
  /// in the sim).
  double axial_damping_n_s = 20.0;
};

struct ActuatingUnitModel {
  MotorParams motor;
  tension::LengthEncoder encoder;
  ForceSensorParams force_sensor;
  StringParams string;
};

/// Reads `motor`, `force_sensor` and `string` sections (all optional, the
/// defaults above) of a sim driver config; the encoder comes from the platform.
ActuatingUnitModel load_actuating_unit(const hx::ConfigNode& node, const tension::LengthEncoder& encoder);

/// Encoder count for a change of paid-out string since homing (floor).
std::int64_t encoder_count(const tension::LengthEncoder& encoder, double payout_change_m);

/// Force sensor value for a string tension: 2 T + noise, clamped to +-range.
double force_sensor_reading(const ForceSensorParams& sensor, double tension_n, double noise_n);
inline bool force_sensor_saturated(const ForceSensorParams& sensor, double reading_n) {
  return reading_n >= sensor.range_n || reading_n <= -sensor.range_n;
}

/// Tension of an elastic string of unstretched (free) length `free_length_m`
/// spanning `geometric_length_m`: EA (l - l0) / l0 + damping * rate when
/// stretched, never negative; a slack string (l < l0) carries none.
/// `stretch_rate_mps` is d(l - l0)/dt.
double string_tension(const StringParams& string, double free_length_m, double geometric_length_m,
                      double stretch_rate_mps);

}  // namespace hx::cable_gateway
