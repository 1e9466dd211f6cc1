#include "hx/lookup/force_rendering.h"

#include "hx/hand/dexmo_torque.h"

#include <algorithm>
#include <cmath>

namespace hx::lookup {

double holding_force_n(double stiffness, double power_grasp_radius_m) {
  if (!(power_grasp_radius_m > 0.0)) return 0.0;
  return std::max(0.0, hand::holding_torque_nm(stiffness)) / power_grasp_radius_m;
}

double stiffness_for_force(double force_n, double power_grasp_radius_m, double max_stiffness) {
  if (!std::isfinite(force_n) || !(power_grasp_radius_m > 0.0) || force_n <= 0.0) return 0.0;
  // Eq. (2) is a cubic that rises until its stationary point τ_peak and falls
  // after it; beyond τ_peak the request is saturated (the fit is only valid
  // on its rising branch, which covers a in [0, 1.5]).
  const double tau_peak = (327.6 + std::sqrt(327.6 * 327.6 + 4.0 * 609.9 * 1.826)) / (2.0 * 609.9);
  const double tau = std::min(force_n * power_grasp_radius_m, tau_peak);
  return std::clamp(hand::stiffness_for_stall_torque(tau), 0.0, max_stiffness);
}

}  // namespace hx::lookup
