// Force ↔ stiffness maps for the Dexmo driver (seed 000, VII-B1 and VII-C):
// force = torque / power-grasp radius, torque from eq. (1) or eq. (2).
#pragma once

namespace hx::lookup {

/// Force reflection: fingertip force (N) the user must exceed to backdrive a
/// driver at stiffness a (holding torque, eq. 1, clamped at 0) at radius r.
double holding_force_n(double stiffness, double power_grasp_radius_m);

/// Force rendering: stiffness a (eq. 2, stall torque) that makes the driver
/// push with `force_n` at radius r, clamped to [0, a_max].
double stiffness_for_force(double force_n, double power_grasp_radius_m, double max_stiffness = 1.5);

}  // namespace hx::lookup
