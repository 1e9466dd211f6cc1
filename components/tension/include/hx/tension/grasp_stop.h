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

#include "hx/core/field_check.h"
#include "hx/tension/geometry.h"
#include "hx/tension/structure_matrix.h"
#include "hx/tension/tension_distribution.h"

namespace hx::tension {

/// Where a held object stops the fingers, and how hard: what the
/// environment asks for (hx/cable/{platform}/wrench_request) and the solver passes on
/// to the gateway (hx/cable/{platform}/command). One type for every layer.
struct GraspStopParams {
  bool active = false;
  double radius_m = 0.0;                 // R: the object's surface
  double stiffness_n_per_m = 0.0;        // k
  double damping_n_s_per_m = 0.0;        // c
  double integral_n_per_m_s = 0.0;       // k_i: removes the steady penetration of a constant squeeze
  double force_limit_n = 0.0;            // g <= limit
};

/// The documented range of every grasp stop field (docs/tension.md,
/// "Validation"). Values outside are clamped and counted; non-finite values
/// reject the whole input.
/// Defaults: the paper's platform (config/cable/platform.yaml).
struct GraspStopLimits {
  double radius_min_m = 0.040;           // the platform's grasp range
  double radius_max_m = 0.085;
  /// The inner loop at 1 kHz holds 20 kN/m (grasp_stop_loop_test); 30 kN/m
  /// oscillates.
  double stiffness_max_n_per_m = 20'000.0;
  double damping_max_n_s_per_m = 100.0;
  /// k_i = 1e6 oscillates at 1 kHz (grasp_stop_loop_test); the demo uses 2e5.
  double integral_max_n_per_m_s = 500'000.0;
  double force_limit_max_n = 30.0;       // Tmax
};

/// The limits for a platform: its grasp range and Tmax.
GraspStopLimits grasp_stop_limits(const Geometry& geometry);

/// Checks every field of a stop: a non-finite value anywhere rejects (a
/// broken sender), an active stop's values are clamped into `limits`, an
/// inactive stop comes out all zero. Never allocates.
void check_grasp_stop(const GraspStopParams& in, const GraspStopLimits& limits, FieldCheck& check,
                      GraspStopParams& out);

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
