// Dexmo finger-driver torque characteristic (seed 000, section VII-B/C).
//
//   eq. (1) holding torque  τ(a) = 0.2016 a³ − 0.614 a² + 0.802 a − 0.04523   [N·m]
//   eq. (2) stall-torque fit a(τ) = −203.3 τ³ + 163.8 τ² + 1.826 τ − 0.03613
//
// a is the unitless stiffness parameter, 0 .. kMaxStiffness (1.5, the range the
// fits were made over). Eq. (2) is a separate fit to the *stall* torque and is
// NOT the algebraic inverse of eq. (1) (holding torque): τ(1) = 0.344 N·m but
// a(0.344) ≈ 11.7. stiffness_for_holding_torque() is the exact inverse of eq. (1).
#pragma once

namespace hx::hand {

constexpr double kMaxStiffness = 1.5;

/// Eq. (1): holding torque (N·m) for stiffness a. Monotonic increasing for all a
/// (its derivative has no real root).
double holding_torque_nm(double stiffness);

/// Eq. (2): stiffness that makes the driver exert `torque_nm` at stall.
double stiffness_for_stall_torque(double torque_nm);

/// Exact inverse of eq. (1) on [0, kMaxStiffness] (Newton, clamped to the range).
double stiffness_for_holding_torque(double torque_nm);

}  // namespace hx::hand
