// The validation unit of the cable command family: every field of a
// setpoint that reaches the actuating units is checked here, once, by
// CommandGuard::submit (the gateway's only entry for commands).
//
//   field                        non-finite   range (clamped, counted)
//   tensions_n[8]                reject       [Tmin, Tmax]
//   lengths_m[8]                 reject       [0, frame diagonal]
//   mode                         reject when not hybrid / position_only
//   grasp_stop (active)          reject       hx/tension/grasp_stop.h: radius in the
//                                             grasp range, k <= 20 kN/m, c <= 100 N s/m,
//                                             k_i <= 5e5 N/(m s), limit in [0, Tmax]
//     reference_radius_m         reject       [0, frame diagonal]
//     radius_per_length[8]       reject       [-radius_per_length_max, +max]
//     tension_per_grasp_n[8]     reject       [0, tension_per_grasp_max]
//   grasp_stop (inactive)        reject       -- (comes out all zero)
//
// The fields of hx/cable/{platform}/command the gateway does not read (wrench_seq,
// feasible, wrench_scale: the solver's diagnostics) never reach a device.
#pragma once

#include "hx/cable_gateway/cable_driver.h"
#include "hx/core/field_check.h"

namespace hx::cable_gateway {

/// Defaults: the paper's platform (config/cable/platform.yaml, a 1 m cube).
struct CableCommandLimits {
  double tension_min_n = 1.0;
  double tension_max_n = 30.0;
  double length_max_m = 1.7320508075688772;  // the frame's diagonal: no string is longer
  tension::GraspStopLimits grasp_stop;
  /// |dr/dl_i| of the grasp model. Over the poses where the model exists it
  /// stays below 1.5 (tension_grasp_stop_test); a larger value is a broken sender.
  double radius_per_length_max = 10.0;
  /// d_i, newtons of string tension per newton of grasp force; below 8 where
  /// the pattern exists (tension_grasp_stop_test).
  double tension_per_grasp_max = 100.0;
};

/// The limits for a platform (Tmin, Tmax, grasp range and frame size).
CableCommandLimits cable_command_limits(const tension::Geometry& geometry);

/// Checks every field of `in`; when accepted, `out` holds the clamped
/// setpoint. `out` is untouched when rejected. Never allocates, never throws.
CheckResult check_cable_command(const CableSetpoint& in, const CableCommandLimits& limits, CableSetpoint& out);

}  // namespace hx::cable_gateway
