// Exact linear programs in 1 to 3 variables with a few dozen constraints,
// for the tension distribution (tension_distribution.h). Seidel's
// incremental algorithm (R. Seidel, "Small-dimensional linear programming and
// convex hulls made easy", DCG 6, 1991) with a fixed constraint order:
//   x* = argmin c.x  subject to  a_j.x <= b_j (j < count),  |x_k| <= box.
// When the current optimum violates constraint j, the new optimum lies on
// a_j.x = b_j: one variable is eliminated (largest |a_jk| as pivot) and the
// (D-1)-variable problem over constraints 0..j-1 is solved recursively; the
// 1-variable problem is an interval intersection. The optimum is a vertex
// computed by substitution, so the result is exact up to rounding. The work
// is bounded by O(count^D) constraint tests (a deterministic order has no
// expected-time guarantee, but the bound is finite and small here: D <= 3,
// count <= 24), with no allocation and no tolerance-driven iteration.
// The box must be large enough never to bind at the optimum of a bounded
// problem; a box-bound result means the problem itself is unbounded.
// Constraint rows should be normalised (|a_j| ~ 1) so that `tolerance` is a
// distance.
#pragma once

#include <array>

#include <Eigen/Core>

namespace hx::tension {

inline constexpr int kSmallLpMaxConstraints = 32;

template <int D>
struct SmallLp {
  using Vector = Eigen::Matrix<double, D, 1>;
  // Left uninitialised on purpose (only the first `count` are read): zeroing
  // them would cost more than solving the LP.
  std::array<Vector, kSmallLpMaxConstraints> normal;  // a_j
  std::array<double, kSmallLpMaxConstraints> offset;  // b_j
  int count = 0;
  Vector objective = Vector::Zero();  // c (minimised)
  double box = 1e6;
  double tolerance = 1e-10;
  void clear() { count = 0; }
  /// Appends a_j.x <= b_j; returns false when full.
  bool add(const Vector& a, double b) {
    if (count >= kSmallLpMaxConstraints - 2 * D) return false;  // room for box rows
    normal[static_cast<std::size_t>(count)] = a;
    offset[static_cast<std::size_t>(count)] = b;
    ++count;
    return true;
  }
};

/// Minimises lp.objective . x. Returns false when infeasible (x untouched).
template <int D>
bool solve_small_lp(const SmallLp<D>& lp, Eigen::Matrix<double, D, 1>& x);

/// Euclidean projection of `target` onto {x : a_j.x <= b_j, |x_k| <= box}
/// (the same incremental scheme, exact for this LP-type problem; D <= 2).
template <int D>
bool project_onto_polytope(const SmallLp<D>& constraints, const Eigen::Matrix<double, D, 1>& target,
                           Eigen::Matrix<double, D, 1>& x);

}  // namespace hx::tension
