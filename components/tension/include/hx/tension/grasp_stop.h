// Terms of a grasp stop rendered locally by the cable gateway (a rigid
// object held in the hand: the fingers cannot close below its radius R).
//
// Why local. A stiff stop rendered through the DDS loop (state -> solver ->
// environment -> solver -> command, ~4-5 ms) is unstable above ~2 kN/m on
// the grasp DOF, and a hand squeezing with ~20 N then sinks ~10 mm into the
// object. The gateway's inner loop sees the encoders with no delay, so the
// solver sends it a local linear model of the grasp DOF at the current pose,
// refreshed every cycle, and the inner loop closes the stop itself:
//   r_hat = r_0 + sum_i dr/dl_i (l_i - l_0,i)        (radius from the lengths)
//   g     = clamp(k (R - r_hat) - c r_hat', 0, limit)   when r_hat < R
//   t     = t_solver + g d                              (tensions)
// where d is a tension pattern that produces a grasp force of 1 N and no
// net force or moment on the hand (K6 d = 0, k7 . d = 1) with d >= 0, so
// adding g d never takes a string below the solver's tensions (>= Tmin).
//
//   dr/dl: the radius row of the least-squares inverse of dl/dq = -K7^T,
//          i.e. row 7 of -(K7 K7^T)^-1 K7 (independent of how the other six
//          coordinates are parameterised);
//   d:     the min-max distribution of the wrench (0, 0, 0, 0, 0, 0, 1) with
//          the 7x8 matrix and 0 <= d (tension_distribution.h), i.e. the
//          smallest largest-tension pattern that opens the hand.
#pragma once

#include "hx/tension/structure_matrix.h"
#include "hx/tension/tension_distribution.h"

namespace hx::tension {

struct GraspStopTerms {
  bool valid = false;                    // false: singular pose, no positive pattern
  StringArray radius_per_length{};       // dr/dl_i (m per m)
  StringArray tension_per_grasp_n{};     // d_i (N per N of grasp force), >= 0
};

/// Workspace of grasp_stop_terms (the distribution's warm start).
struct GraspStopData {
  TensionDistributionData distribution;
};

/// The terms at the pose whose 7x8 structure matrix is `k`
/// (structure_matrix_with_grasp). Never allocates, never throws.
GraspStopTerms grasp_stop_terms(const StructureMatrix7& k, GraspStopData& data);

}  // namespace hx::tension
