#include "hx/hand/dexmo_torque.h"

#include <algorithm>
#include <cmath>

namespace hx::hand {

double holding_torque_nm(double a) { return ((0.2016 * a - 0.614) * a + 0.802) * a - 0.04523; }

double stiffness_for_stall_torque(double tau) { return ((-203.3 * tau + 163.8) * tau + 1.826) * tau - 0.03613; }

double stiffness_for_holding_torque(double torque_nm) {
  if (!std::isfinite(torque_nm)) return 0.0;
  if (torque_nm <= holding_torque_nm(0.0)) return 0.0;
  if (torque_nm >= holding_torque_nm(kMaxStiffness)) return kMaxStiffness;
  // τ is strictly increasing with τ' >= 0.802 - 0.614²/0.6048 > 0.17: Newton
  // from the linear guess converges in a few steps; bisection bracket kept.
  double lo = 0.0, hi = kMaxStiffness;
  double a = (torque_nm - holding_torque_nm(0.0)) / (holding_torque_nm(kMaxStiffness) - holding_torque_nm(0.0)) *
             kMaxStiffness;
  for (int i = 0; i < 50; ++i) {
    const double r = holding_torque_nm(a) - torque_nm;
    if (r > 0.0) hi = a; else lo = a;
    if (std::abs(r) < 1e-15) break;
    const double slope = (0.6048 * a - 1.228) * a + 0.802;
    double next = a - r / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    a = next;
  }
  return a;
}

}  // namespace hx::hand
