// What the environment asks the platform to render (hx/cable/{platform}/wrench_request)
// as the tension solver uses it, and its validation unit.
//
// Every field is checked before the solver uses it (check_wrench_request):
//   force_n, moment_nm   finite, each component clamped to +-8 Tmax (N) and
//                        +-8 Tmax r_max (N m): eight strings cannot pull
//                        harder, and the solver scales what it cannot reach
//                        anyway, so the clamp loses nothing renderable;
//   grasp_force_n        finite, clamped to [0, 8 Tmax] (strings only open the hand);
//   grasp_stop           check_grasp_stop (hx/tension/grasp_stop.h).
// A non-finite value rejects the request: the solver keeps the previous one
// and counts it.
#pragma once

#include "hx/core/field_check.h"
#include "hx/tension/geometry.h"
#include "hx/tension/grasp_stop.h"
#include "hx/tension/structure_matrix.h"

namespace hx::tension {

struct WrenchRequest {
  /// Force (N) and moment (N m) on the effector about its origin, then the
  /// grasp force (N, > 0 opens the hand).
  Wrench7 wrench = Wrench7::Zero();
  bool grasp_enabled = false;            // a grasp force is wanted (the 7x8 problem)
  GraspStopParams grasp_stop;            // rendered by the gateway's inner loop
};

struct WrenchRequestLimits {
  double force_max_n = 0.0;              // per component
  double moment_max_nm = 0.0;            // per component
  double grasp_force_max_n = 0.0;
  GraspStopLimits grasp_stop;
};

WrenchRequestLimits wrench_request_limits(const Geometry& geometry);

/// Checks every field of `in`; when accepted, `out` is the clamped request.
/// `out` is untouched when rejected. Never allocates.
CheckResult check_wrench_request(const WrenchRequest& in, const WrenchRequestLimits& limits, WrenchRequest& out);

}  // namespace hx::tension
