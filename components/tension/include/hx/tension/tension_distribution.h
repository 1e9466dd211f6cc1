// Optimal tension distribution (paper sec. 2.2): string tensions t that
// realise the requested wrench w on the effector,
//   K t = w,   Tmin <= t_i <= Tmax,   minimising max_i t_i.
//
// Method (exact, bounded time, no allocation).
//  1. Null space. Gauss-Jordan elimination with column pivoting on [K | w]
//     gives a particular solution and a basis of ker K (dimension 2 for the
//     6x8 matrix, 1 for the 7x8 matrix with the grasp row), as the paper
//     does (Le Mesre de Pas). The basis N is then orthonormalised and the
//     particular solution made minimum-norm (t_p = K^+ w), so every
//     solution is t = t_p + N lambda and |lambda| is a distance in tension
//     space.
//  2. Min-max. With z the largest tension, the problem is the LP in
//     (lambda, z), 2 or 3 variables and 17 rows:
//        min z  s.t.  t_p + N lambda <= z,  t_p + N lambda >= Tmin,  z <= Tmax.
//     It is solved exactly by Seidel's incremental algorithm (small_lp.h):
//     the optimum is a vertex where 2 (1-D kernel) or 3 (2-D kernel) rows are
//     active -- the paper's observation that at the optimum some strings sit
//     on the bounds. Warm start: the previous cycle's active rows (kept in
//     the Data) are tried first; their vertex is accepted only if it passes
//     the exact KKT test (primal feasible, multipliers >= 0), otherwise the
//     LP is solved cold. The optimum value does not depend on the hint.
//  3. Infeasible wrench. When no t exists, a second LP in (lambda, s) finds
//     the largest s in [0, 1] such that s w is feasible; the result is the
//     optimal distribution for s w with status kScaledWrench and
//     wrench_scale = s. If even s = 0 is infeasible (the pose is outside the
//     wrench-feasible workspace: Tmin cannot be held on every string) the
//     status is kNoTautSolution and all tensions are Tmin (safe state).
//
// Continuity option. The min-max optimum is often not unique (a segment or
// polygon of optimal lambdas, e.g. when the largest tension is set by one
// string whose null-space component vanishes, or in symmetric poses), and
// Seidel's algorithm then returns an arbitrary optimal vertex that can jump
// from one cycle to the next even when w and K change smoothly. With
// options.continuity the solver returns instead the point of
//   {lambda : Tmin <= t_p + N lambda <= min(Tmax, z* + continuity_slack_n)}
// closest to the previous cycle's tensions (exact Euclidean projection in
// tension space). Trade-off: slack 0 keeps the optimum exactly and only
// removes the arbitrariness on optimal faces; a positive slack (e.g. 0.5 N)
// accepts a largest tension up to `slack` above the optimum and in exchange
// makes t a Lipschitz-continuous function of (K, w) along a trajectory, which
// the motors' force loop follows without steps. The cost is one 2-D
// projection (~the price of the LP).
//
// The pseudoinverse method (Kim et al., SPIDAR-G; the paper found it too slow)
// is provided as a baseline for benchmarks: t = t_m + K^+ (w - K t_m) with
// t_m = (Tmin + Tmax) / 2 and K^+ computed by SVD each call. It is not
// optimal and does not enforce the limits (status kFeasible/kOutOfLimits).
#pragma once

#include <array>

#include <Eigen/Core>

#include "hx/tension/geometry.h"
#include "hx/tension/structure_matrix.h"

namespace hx::tension {

enum class TensionStatus {
  kOptimal,         // K t = w within limits, max tension minimal
  kScaledWrench,    // w infeasible; t is optimal for wrench_scale * w (scale < 1)
  kNoTautSolution,  // no t within limits even for w = 0; t = Tmin everywhere
  kSingular,        // K rank deficient (strings degenerate); t = Tmin everywhere
  kNonFiniteInput,  // K or w has NaN / infinity; t = Tmin everywhere
  kFeasible,        // pseudoinverse method: within limits (not optimal)
  kOutOfLimits,     // pseudoinverse method: some t outside [Tmin, Tmax] (unclamped)
};
const char* to_string(TensionStatus status);

struct TensionDistributionOptions {
  bool continuity = false;
  double continuity_slack_n = 0.0;
};

struct TensionDistributionModel {
  double tension_min_n = 1.0;
  double tension_max_n = 30.0;
  TensionDistributionOptions options;
};
TensionDistributionModel make_tension_distribution_model(
    const Geometry& geometry, const TensionDistributionOptions& options = {});

/// Rows of the min-max LP active at the previous optimum (codes i < 8: upper
/// row t_i <= z, 8 + i: lower row t_i >= Tmin). Speed only: the LP tries
/// them first; the optimum value does not depend on them.
inline constexpr int kActiveRowHintSize = 3;
struct ActiveRowHint {
  std::array<int, kActiveRowHintSize> rows{};
  int count = 0;
};

/// Per-solver workspace: the previous solution for the continuity option and
/// the previous active LP rows (warm start of the row order).
struct TensionDistributionData {
  bool has_previous = false;
  Tensions previous_n = Tensions::Zero();
  ActiveRowHint active_rows;
};

struct TensionResult {
  TensionStatus status = TensionStatus::kNonFiniteInput;
  Tensions tension_n = Tensions::Zero();
  double max_tension_n = 0.0;
  /// 1 when the requested wrench is realised; s < 1 for kScaledWrench; 0 on failure.
  double wrench_scale = 0.0;
};

/// 6-DOF (effector blocked at a fixed radius): 2-D null space.
TensionResult distribute_tension(const TensionDistributionModel& model, TensionDistributionData& data,
                                 const StructureMatrix6& structure, const Wrench6& wrench);
/// 7-DOF with the grasp row: 1-D null space.
TensionResult distribute_tension(const TensionDistributionModel& model, TensionDistributionData& data,
                                 const StructureMatrix7& structure, const Wrench7& wrench);

/// Baseline: Moore-Penrose pseudoinverse (JacobiSVD) around the mid tension.
TensionResult distribute_tension_pseudoinverse(const TensionDistributionModel& model,
                                               const StructureMatrix6& structure, const Wrench6& wrench);
TensionResult distribute_tension_pseudoinverse(const TensionDistributionModel& model,
                                               const StructureMatrix7& structure, const Wrench7& wrench);

}  // namespace hx::tension
