// Optimal tension distribution (paper sec. 2.2): string tensions t that
// realise the requested wrench w on the effector,
//   K t = w,   Tmin <= t_i <= Tmax,   minimising max_i t_i.
//
// Method (exact, bounded time, no allocation).
//  1. Null space. Fraction-free (Bareiss) Gaussian elimination with column
//     pivoting on [K | w] (row p's pivot: its largest entry among the columns
//     not yet pivoted) and back substitution give a particular solution t_p
//     and a basis N of ker K (dimension 2 for the 6x8 matrix, 1 for the 7x8
//     matrix with the grasp row), as the paper does (Le Mesre de Pas); every
//     solution is t = t_p + N lambda. N is the elimination's own basis: its
//     rows at the free columns are the unit vectors (lambda = the free
//     tensions). It is orthonormalised (t_p made minimum-norm, = K^+ w) only
//     on the paths that need distances: the continuity projection and the
//     Seidel fallback below.
//  2. Min-max. With z the largest tension, the problem is the LP in
//     (lambda, z), 2 or 3 variables and 16 rows:
//        min z  s.t.  t_p + N lambda <= z,  t_p + N lambda >= Tmin,
//     and z <= Tmax is checked on the optimum. The optimum is a vertex where
//     2 (1-D kernel) or 3 (2-D kernel) rows are active -- the paper's
//     observation that at the optimum some strings sit on the bounds. It is
//     solved by a dual simplex on that small basis (3x3 inverse, product-form
//     updates): the start is the previous cycle's optimal basis (in the
//     Data) when it is dual feasible for the new K, else a dual feasible basis
//     built from the kernel geometry (the two strings whose null-space
//     directions bound all others at Tmin); each pivot brings in the most
//     violated row. The result is accepted only with the KKT certificate
//     (every row satisfied within 1e-12 x the tension scale, multipliers
//     >= 0), so the optimum value never depends on the start. On random
//     unrelated inputs ~2.9 pivots, along a smooth trajectory usually 0.
//     Bounded: at most 24 pivots, then (as for anything uncertified: LP
//     possibly infeasible, not finite) the exact Seidel LP of small_lp.h on
//     the orthonormal basis decides (O(16^3) row tests, no iteration driven
//     by a tolerance).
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
// the LP then returns an arbitrary optimal vertex (which one depends on the
// start, i.e. on the previous cycle) that can jump
// from one cycle to the next even when w and K change smoothly. With
// options.continuity the solver returns instead the point of
//   {lambda : Tmin <= t_p + N lambda <= min(Tmax, z* + continuity_slack_n)}
// closest to the previous cycle's tensions (exact Euclidean projection in
// tension space). Trade-off: slack 0 keeps the optimum exactly and only
// removes the arbitrariness on optimal faces; a positive slack (e.g. 0.5 N)
// accepts a largest tension up to `slack` above the optimum and in exchange
// makes t a Lipschitz-continuous function of (K, w) along a trajectory, which
// the motors' force loop follows without steps. The cost is one
// orthonormalisation of N and one 2-D projection (Seidel's scheme).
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

/// Basis of the min-max LP at the previous optimum (codes i < 8: upper row
/// t_i <= z, 8 + i: lower row t_i >= Tmin). Speed only: the dual simplex
/// starts from it when it is dual feasible; the optimum value does not
/// depend on it.
inline constexpr int kActiveRowHintSize = 3;
struct ActiveRowHint {
  std::array<int, kActiveRowHintSize> rows{};
  int count = 0;
};

/// Per-solver workspace: the previous solution for the continuity option,
/// and the previous optimal LP basis (start of the dual simplex).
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
