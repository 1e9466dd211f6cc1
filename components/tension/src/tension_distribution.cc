#include "hx/tension/tension_distribution.h"

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "hx/tension/small_lp.h"

namespace hx::tension {
namespace {

constexpr int kN = kStringCount;
// Relative size of the smallest accepted elimination pivot.
constexpr double kRankTolerance = 1e-10;

template <int R>
using Structure = Eigen::Matrix<double, R, kN>;
template <int R>
using WrenchR = Eigen::Matrix<double, R, 1>;
template <int R>
using NullBasis = Eigen::Matrix<double, kN, kN - R>;

// Bit j set when v[j] == value, j < 8.
inline unsigned equal_mask(const double* v, double value) {
#ifdef __SSE2__
  const __m128d target = _mm_set1_pd(value);
  unsigned mask = 0;
  for (int j = 0; j < kN; j += 2) {
    mask |= static_cast<unsigned>(_mm_movemask_pd(_mm_cmpeq_pd(_mm_loadu_pd(v + j), target))) << j;
  }
  return mask;
#else
  unsigned mask = 0;
  for (int j = 0; j < kN; ++j) mask |= static_cast<unsigned>(v[j] == value) << j;
  return mask;
#endif
}

// Every solution of K t = w as t = particular + basis * lambda, from
// Gaussian elimination with column pivoting on [K | w]: row p's pivot is its
// largest entry among the columns not yet pivoted (rows keep their order,
// columns are not swapped: each row remembers its pivot column). This is
// partial pivoting applied to K^T, as robust as complete pivoting for a
// full-rank K and 4x fewer comparisons. Forward elimination touches only the
// rows below the pivot; each row operation runs over all (padded) columns
// with a fixed trip count so that -O2 vectorises it. Back substitution then
// runs on the R x 4 block (the kernel columns and w) only. The basis is the
// elimination's own ("free tension") one: its rows at the free columns are
// the unit vectors, lambda = the free tensions, and particular is zero there;
// it is neither orthonormal nor minimum-norm (orthonormalise() makes it so).
// False when K is rank deficient.
template <int R>
bool solution_space(const Structure<R>& structure, const WrenchR<R>& wrench, Tensions& particular,
                    NullBasis<R>& basis, int& unit_row) {
  constexpr int kKernel = kN - R;
  constexpr int kCols = kN + 2;  // K | w | padding (even width for SSE2 pairs)
  Eigen::Matrix<double, R, kCols, Eigen::RowMajor> m;
  int pivot_of_row[R];
  double inverse_pivot[R];
  unsigned used_cols = 0;
  m.template leftCols<kN>() = structure;
  m.col(kN) = wrench;
  m.col(kN + 1).setZero();
  Eigen::Array<double, 1, kN> available = Eigen::Array<double, 1, kN>::Ones();
  double first_pivot = 0.0;
  double previous_pivot = 1.0;
  double inverse_previous = 1.0;
  bool full_rank = true;
  for (int p = 0; p < R; ++p) {
    // Pivot search, vectorised: max, then the first column attaining it.
    const Eigen::Array<double, 1, kN> magnitude = m.row(p).template head<kN>().array().abs() * available;
    const double best = magnitude.maxCoeff();
    const unsigned best_cols = equal_mask(magnitude.data(), best);
    if (best_cols == 0) return false;  // NaN
    const int pivot_col = __builtin_ctz(best_cols);
    available(pivot_col) = 0.0;
    used_cols |= 1u << pivot_col;
    pivot_of_row[p] = pivot_col;
    const double pivot = m(p, pivot_col);
    // Rows p.. carry the factor previous_pivot (Bareiss); the rank test
    // compares the unscaled pivot with the first one.
    if (p == 0) first_pivot = best;
    full_rank = full_rank && best > kRankTolerance * first_pivot * std::abs(previous_pivot);
    inverse_pivot[p] = 1.0 / pivot;
    // Fraction-free (Bareiss) step: row_q <- (pivot row_q - m_q,pc row_p) /
    // previous pivot. The division by the previous pivot is exact in exact
    // arithmetic and its reciprocal is ready one step ahead, so no division
    // sits on the chain of dependent steps.
    for (int q = p + 1; q < R; ++q) {
      m.row(q) = (pivot * m.row(q) - m(q, pivot_col) * m.row(p)) * inverse_previous;
    }
    previous_pivot = pivot;
    inverse_previous = inverse_pivot[p];
  }
  if (!full_rank || !(first_pivot > 0.0)) return false;
  // Upper triangular in the pivot columns B: U x_B = w' - C x_C with C the
  // free columns. Solve for the kernel columns and w at once.
  int free_col[kKernel] = {};
  unsigned free_cols = ~used_cols & ((1u << kN) - 1u);
  for (int k = 0; k < kKernel; ++k) {
    free_col[k] = __builtin_ctz(free_cols);
    free_cols &= free_cols - 1u;
  }
  Eigen::Matrix<double, R, 4, Eigen::RowMajor> x;  // -basis rows | particular | padding
  for (int p = R - 1; p >= 0; --p) {
    Eigen::Matrix<double, 1, 4> row;
    for (int k = 0; k < kKernel; ++k) row(k) = m(p, free_col[k]);
    for (int k = kKernel; k < 3; ++k) row(k) = 0.0;
    row(2) = m(p, kN);
    row(3) = 0.0;
    for (int q = p + 1; q < R; ++q) row -= m(p, pivot_of_row[q]) * x.row(q);
    x.row(p) = row * inverse_pivot[p];
  }
  particular.setZero();
  basis.setZero();
  for (int i = 0; i < R; ++i) {
    particular(pivot_of_row[i]) = x(i, 2);
    for (int k = 0; k < kKernel; ++k) basis(pivot_of_row[i], k) = -x(i, k);
  }
  for (int k = 0; k < kKernel; ++k) basis(free_col[k], k) = 1.0;
  unit_row = free_col[0];  // basis row (1, 0) or (1)
  return particular.allFinite() && basis.allFinite();
}

// Makes the basis orthonormal (modified Gram-Schmidt, kKernel <= 2) and the
// particular solution orthogonal to it (minimum norm, = K^+ w), so that
// |lambda| is a distance in tension space. The set of solutions is unchanged.
template <int R>
void orthonormalise(Tensions& particular, NullBasis<R>& basis) {
  constexpr int kKernel = kN - R;
  for (int k = 0; k < kKernel; ++k) {
    for (int q = 0; q < k; ++q) basis.col(k) -= basis.col(q).dot(basis.col(k)) * basis.col(q);
    basis.col(k).normalize();
  }
  particular -= basis * (basis.transpose() * particular);
}

template <int R>
TensionResult safe_result(const TensionDistributionModel& model, TensionStatus status) {
  TensionResult result;
  result.status = status;
  result.tension_n.setConstant(model.tension_min_n);
  result.max_tension_n = model.tension_min_n;
  result.wrench_scale = 0.0;
  return result;
}

// Strings by decreasing particular tension (insertion sort of 8).
inline std::array<int, kN> order_by_tension(const Tensions& particular) {
  std::array<int, kN> order{};
  for (int i = 0; i < kN; ++i) {
    int j = i;
    while (j > 0 && particular(order[static_cast<std::size_t>(j - 1)]) < particular(i)) {
      order[static_cast<std::size_t>(j)] = order[static_cast<std::size_t>(j - 1)];
      --j;
    }
    order[static_cast<std::size_t>(j)] = i;
  }
  return order;
}

// Dual simplex for min z over (lambda, z) with the 16 rows, in tension units
// (no normalisation: the raw elimination basis is fine):
//   upper row i (code i):      t_i(lambda) - z <= 0,   a = ( n_i, -1), b = -t_p,i
//   lower row i (code kN + i): Tmin - t_i(lambda) <= 0, a = (-n_i,  0), b = t_p,i - Tmin
// with t(lambda) = t_p + N lambda and n_i row i of N. A basis is D rows
// (D = kernel dimension + 1) whose vertex x = A_B^-1 b_B has multipliers
// mu = -A_B^-T e_z >= 0 (dual feasible: x is optimal for those D rows alone).
// Each pivot adds the most violated row l (the upper row of the largest
// tension or the lower row of the smallest: two vector reductions) and
// removes the basis row r that keeps mu >= 0 (ratio test on
// alpha = A_B^-T a_l); the dual objective grows by theta * violation >= 0.
// A_B^-1 is updated in product form (9 multiply-adds, one division). It
// stops when no row, basis rows included, is violated by more than
// `tolerance` N at x: then x is primal feasible and mu >= 0 (re-checked), the
// KKT certificate of optimality, so the optimum value is exact up to rounding
// whatever the start.
// Start: the previous cycle's basis (`hint`) if it is still dual feasible
// for this K, which along a smooth trajectory is usually already optimal;
// otherwise a dual feasible basis from the geometry of the kernel rows. When
// the platform is in force closure (some t > 0 has K t = 0) every n_i lies
// in an open half-plane (2-D kernel) or has one sign (1-D kernel).
// 2-D: strings j, k with the extreme directions n_j, n_k (the cone they span
// holds every n_i) both at Tmin, and the upper row of the string i with the
// largest tension there: n_i = nu_j n_j + nu_k n_k with nu >= 0, mu_i = 1.
// Without force closure (~12 % of the random test poses) the degenerate
// start t_u = z = Tmin, t_k = Tmin described below.
// 1-D: the string j whose Tmin bound on lambda binds and the largest tension
// i among those with n_i > 0 (in force closure every row then holds).
// On random unrelated inputs ~2.9 pivots are needed on average, at most 8 seen.
// Bounded time: at most kMaxDualPivots pivots of fixed cost; a basis never
// repeats while pivots are non-degenerate (the dual objective increases), and
// the cap also stops degenerate cycling. Anything without a certificate (no
// dual feasible start, cap reached, no ratio-test candidate: the LP may be
// infeasible, a non-finite vertex) returns false and the caller runs the
// exact Seidel LP, whose verdict (including infeasibility) is final.
constexpr int kMaxDualPivots = 24;
// Smallest alpha_r accepted in the ratio test (dimensionless; the new basis
// determinant is alpha_r times the old one).
constexpr double kDualPivotTolerance = 1e-9;
// Multipliers are convex weights of the upper rows (sum 1); a rounding-level
// negative value is accepted.
constexpr double kMultiplierTolerance = 1e-13;
// Smallest accepted |det A_B| relative to the product of its rows' largest entries.
constexpr double kBasisSingular = 1e-12;

// Inverse of a 2x2 or 3x3 basis by cofactors; false when (nearly) singular.
template <int D>
inline __attribute__((always_inline)) bool invert_basis(const Eigen::Matrix<double, D, D>& a,
                                                        Eigen::Matrix<double, D, D>& inverse) {
  double determinant = 0.0;
  if constexpr (D == 3) {
    const Eigen::Vector3d r0 = a.row(0).transpose(), r1 = a.row(1).transpose(), r2 = a.row(2).transpose();
    inverse.col(0) = r1.cross(r2);
    inverse.col(1) = r2.cross(r0);
    inverse.col(2) = r0.cross(r1);
    determinant = r0.dot(inverse.col(0));
  } else {
    inverse << a(1, 1), -a(0, 1), -a(1, 0), a(0, 0);
    determinant = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
  }
  double scale = 1.0;
  for (int r = 0; r < D; ++r) {
    double row_max = std::abs(a(r, 0));
    for (int c = 1; c < D; ++c) row_max = std::max(row_max, std::abs(a(r, c)));
    scale *= row_max;
  }
  if (!(std::abs(determinant) > kBasisSingular * scale) || !std::isfinite(determinant)) return false;
  inverse *= 1.0 / determinant;
  return true;
}

// Row `code` of the LP (see solve_min_max_dual) as (a, b).
template <int R>
inline __attribute__((always_inline)) void lp_row(const Tensions& particular, const NullBasis<R>& basis,
                                                  double tension_min, int code,
                                                  Eigen::Matrix<double, kN - R + 1, 1>& a, double& b) {
  constexpr int kKernel = kN - R;
  const bool upper = code < kN;
  const int i = upper ? code : code - kN;
  const double sign = upper ? 1.0 : -1.0;
  a.template head<kKernel>() = sign * basis.row(i).transpose();
  a(kKernel) = upper ? -1.0 : 0.0;
  b = upper ? -particular(i) : particular(i) - tension_min;
}

template <int R>
bool solve_min_max_dual(const TensionDistributionModel& model, const Tensions& particular,
                        const NullBasis<R>& basis, int unit_row, double tolerance, ActiveRowHint& hint,
                        Eigen::Matrix<double, kN - R, 1>& lambda, double& z) {
  constexpr int kKernel = kN - R;
  constexpr int D = kKernel + 1;
  static_assert(D <= kActiveRowHintSize, "hint too small");
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;
  const double tension_min = model.tension_min_n;

  std::array<int, D> codes{};
  Mat active;  // rows a_r of the basis
  Vec rhs;     // b_r
  Mat inverse;
  const auto set_row = [&](int h, int code) __attribute__((always_inline)) {
    Vec a;
    lp_row<R>(particular, basis, tension_min, code, a, rhs(h));
    active.row(h) = a.transpose();
    codes[static_cast<std::size_t>(h)] = code;
  };
  // Invertible and dual feasible (mu = -row z of the inverse >= 0).
  const auto factor = [&]() __attribute__((always_inline)) {
    return invert_basis<D>(active, inverse) && (-inverse.row(kKernel)).minCoeff() >= -kMultiplierTolerance;
  };

  bool started = hint.count == D;
  for (int h = 0; started && h < D; ++h) {
    const int code = hint.rows[static_cast<std::size_t>(h)];
    started = code >= 0 && code < 2 * kN;
    if (started) set_row(h, code);
  }
  started = started && factor();
  if (!started) {
    Eigen::Matrix<double, kKernel, 1> start;
    int lower_j = unit_row;
    int upper = unit_row;
    if constexpr (kKernel == 2) {
      const auto cross = [&](int a, int b) {
        return basis(a, 0) * basis(b, 1) - basis(a, 1) * basis(b, 0);
      };
      int lower_k = unit_row;
      for (int i = 0; i < kN; ++i) {
        lower_j = cross(lower_j, i) < 0.0 ? i : lower_j;  // most clockwise n_i
        lower_k = cross(lower_k, i) > 0.0 ? i : lower_k;  // most counter-clockwise
      }
      const double determinant = cross(lower_j, lower_k);
      if (determinant > 0.0) {
        const double bj = tension_min - particular(lower_j);
        const double bk = tension_min - particular(lower_k);
        start(0) = (bj * basis(lower_k, 1) - bk * basis(lower_j, 1)) / determinant;
        start(1) = (bk * basis(lower_j, 0) - bj * basis(lower_k, 0)) / determinant;
        const Tensions t = particular + basis * start;
        t.maxCoeff(&upper);
        set_row(0, upper);
        set_row(1, kN + lower_j);
        set_row(2, kN + lower_k);
        started = factor();
      }
      if (!started) {
        // Not in force closure (the n_i span more than a half-plane): the
        // degenerate start t_u = z = Tmin, t_k = Tmin, with u the unit row
        // (n_u = (1, 0): mu_u = 1, nu_u = 1, nu_k = 0) and k the row most
        // independent of it.
        lower_k = unit_row == 0 ? 1 : 0;
        for (int i = 0; i < kN; ++i) {
          lower_k = std::abs(basis(i, 1)) > std::abs(basis(lower_k, 1)) ? i : lower_k;
        }
        set_row(0, unit_row);
        set_row(1, kN + unit_row);
        set_row(2, kN + lower_k);
        started = factor();
      }
    } else {
      // n_unit_row = 1 > 0: the largest lower bound (Tmin - t_p,i) / n_i over n_i > 0.
      for (int i = 0; i < kN; ++i) {
        const bool binds = basis(i, 0) > 0.0 &&
                           (tension_min - particular(i)) * basis(lower_j, 0) >
                               (tension_min - particular(lower_j)) * basis(i, 0);
        lower_j = binds ? i : lower_j;
      }
      start(0) = (tension_min - particular(lower_j)) / basis(lower_j, 0);
      double best = -std::numeric_limits<double>::infinity();
      for (int i = 0; i < kN; ++i) {
        const double t = particular(i) + basis(i, 0) * start(0);
        const bool larger = basis(i, 0) > 0.0 && t > best;
        upper = larger ? i : upper;
        best = larger ? t : best;
      }
      set_row(0, upper);
      set_row(1, kN + lower_j);
      started = factor();
    }
    if (!started) return false;
  }

  for (int pivot = 0;; ++pivot) {
    const Vec x = inverse * rhs;
    if (!x.allFinite()) return false;
    Tensions t = particular;
    for (int k = 0; k < kKernel; ++k) t += basis.col(k) * x(k);
    // The most violated row is the upper row of the largest tension or the
    // lower row of the smallest.
    const double t_high = t.maxCoeff();
    const double t_low = t.minCoeff();
    const double above = t_high - x(kKernel);
    const double below = tension_min - t_low;
    if (!(above > tolerance) && !(below > tolerance)) {
      // Every row (basis rows included) holds within `tolerance` at x; with
      // mu >= 0 this is the KKT certificate of optimality.
      if (!((-inverse.row(kKernel)).minCoeff() >= -kMultiplierTolerance)) return false;
      lambda = x.template head<kKernel>();
      z = x(kKernel);
      for (int h = 0; h < D; ++h) hint.rows[static_cast<std::size_t>(h)] = codes[static_cast<std::size_t>(h)];
      hint.count = D;
      return true;
    }
    if (pivot == kMaxDualPivots) return false;
    const int entering = above >= below ? __builtin_ctz(equal_mask(t.data(), t_high))
                                        : kN + __builtin_ctz(equal_mask(t.data(), t_low) | (1u << kN));
    bool in_basis = false;
    for (int h = 0; h < D; ++h) in_basis |= codes[static_cast<std::size_t>(h)] == entering;
    if (in_basis) return false;  // rounding error above the tolerance
    Vec entering_row;
    double entering_rhs = 0.0;
    lp_row<R>(particular, basis, tension_min, entering, entering_row, entering_rhs);
    const Vec alpha = inverse.transpose() * entering_row;
    const Vec multipliers = -inverse.row(kKernel).transpose();
    int leaving = -1;
    double ratio = std::numeric_limits<double>::infinity();
    const Vec inverse_alpha = alpha.cwiseInverse();  // one division for the step
    const Vec quotient = multipliers.cwiseMax(0.0).cwiseProduct(inverse_alpha);
    for (int h = 0; h < D; ++h) {
      const double q = quotient(h);
      const bool better = alpha(h) > kDualPivotTolerance && q < ratio;
      leaving = better ? h : leaving;
      ratio = better ? q : ratio;
    }
    if (leaving < 0) return false;  // dual unbounded: the LP is (nearly) infeasible
    rhs(leaving) = entering_rhs;
    codes[static_cast<std::size_t>(leaving)] = entering;
    // Row `leaving` of A_B replaced by a_l: product-form update of the
    // inverse (column r / alpha_r, column s - alpha_s * new column r).
    const Vec pivot_column = inverse.col(leaving) * inverse_alpha(leaving);
    inverse.noalias() -= pivot_column * alpha.transpose();
    inverse.col(leaving) = pivot_column;
  }
}

// Fallback of solve_min_max_dual (and the scaled-wrench path): the same LP
// by Seidel's algorithm, exact for any input (orthonormal basis, minimum-norm
// particular, so that `box` bounds lambda). min z over (lambda, z): z >= t_i,
// t_i >= Tmin; z <= Tmax is checked on the result. Seidel is exact for any
// row order but its cost is not: rows are interleaved as (upper row of the
// largest t_p, lower row of the smallest t_p, ...), the likely active ones
// first. On return `hint` holds the D rows of least slack at the optimum, a
// start for the next cycle's dual simplex.
template <int R>
bool solve_min_max(const TensionDistributionModel& model, const Tensions& particular,
                   const NullBasis<R>& basis, double box, double tolerance, ActiveRowHint& hint,
                   Eigen::Matrix<double, kN - R, 1>& lambda, double& z) {
  constexpr int kKernel = kN - R;
  constexpr int D = kKernel + 1;
  static_assert(D <= kActiveRowHintSize, "hint too small");
  SmallLp<D> lp;
  lp.box = box;
  lp.tolerance = tolerance;
  lp.objective = Eigen::Matrix<double, D, 1>::Unit(kKernel);
  const std::array<int, kN> order = order_by_tension(particular);
  // Row normalisation factors, all 16 at once (packed sqrt and division).
  const Eigen::Array<double, kN, 1> squared = basis.rowwise().squaredNorm().array();
  const Eigen::Array<double, kN, 1> upper_scales = (squared + 1.0).sqrt().inverse();
  const Eigen::Array<double, kN, 1> lower_scales = squared.max(1e-300).sqrt().inverse();
  std::array<int, 2 * kN> code_of_row{};
  bool feasible = true;
  const auto add_row = [&](int code) __attribute__((always_inline)) {
    Eigen::Matrix<double, D, 1> row;
    if (code < kN) {  // t_i - z <= 0
      const double upper_scale = upper_scales(code);
      row.template head<kKernel>() = basis.row(code).transpose() * upper_scale;
      row(kKernel) = -upper_scale;
      code_of_row[static_cast<std::size_t>(lp.count)] = code;
      lp.add(row, -particular(code) * upper_scale);
      return;
    }
    const int lower = code - kN;  // -t_i <= -Tmin
    const double rhs = particular(lower) - model.tension_min_n;
    if (squared(lower) > 1e-24) {
      const double lower_scale = lower_scales(lower);
      row.template head<kKernel>() = -basis.row(lower).transpose() * lower_scale;
      row(kKernel) = 0.0;
      code_of_row[static_cast<std::size_t>(lp.count)] = code;
      lp.add(row, rhs * lower_scale);
    } else if (rhs < -tolerance) {
      feasible = false;
    }
  };
  for (int q = 0; q < kN; ++q) {
    add_row(order[static_cast<std::size_t>(q)]);
    add_row(kN + order[static_cast<std::size_t>(kN - 1 - q)]);
  }
  if (!feasible) return false;
  Eigen::Matrix<double, D, 1> x;
  if (!solve_small_lp<D>(lp, x)) return false;
  if (x(kKernel) > model.tension_max_n + tolerance) return false;
  lambda = x.template head<kKernel>();
  z = x(kKernel);
  // The D rows of least slack (selection by insertion into a short list).
  std::array<double, D> best_slack;
  best_slack.fill(std::numeric_limits<double>::infinity());
  hint.count = 0;
  for (int j = 0; j < lp.count; ++j) {
    const auto sj = static_cast<std::size_t>(j);
    const double slack = lp.offset[sj] - lp.normal[sj].dot(x);
    int k = hint.count < D ? hint.count++ : D;
    while (k > 0 && best_slack[static_cast<std::size_t>(k - 1)] > slack) {
      if (k < D) {
        best_slack[static_cast<std::size_t>(k)] = best_slack[static_cast<std::size_t>(k - 1)];
        hint.rows[static_cast<std::size_t>(k)] = hint.rows[static_cast<std::size_t>(k - 1)];
      }
      --k;
    }
    if (k < D) {
      best_slack[static_cast<std::size_t>(k)] = slack;
      hint.rows[static_cast<std::size_t>(k)] = code_of_row[sj];
    }
  }
  return true;
}

// max s in [0, 1] over (lambda, s): Tmin <= s t_p + N lambda <= Tmax.
template <int R>
bool solve_max_scale(const TensionDistributionModel& model, const Tensions& particular,
                     const NullBasis<R>& basis, double box, double tolerance,
                     Eigen::Matrix<double, kN - R, 1>& lambda, double& scale) {
  constexpr int kKernel = kN - R;
  constexpr int D = kKernel + 1;
  SmallLp<D> lp;
  lp.box = box;
  lp.tolerance = tolerance;
  lp.objective = -Eigen::Matrix<double, D, 1>::Unit(kKernel);
  Eigen::Matrix<double, D, 1> row;
  for (int i = 0; i < kN; ++i) {
    row.template head<kKernel>() = basis.row(i).transpose();
    row(kKernel) = particular(i);
    const double norm = row.norm();
    if (norm <= 1e-12) {
      if (model.tension_max_n < -tolerance || -model.tension_min_n < -tolerance) return false;
      continue;
    }
    lp.add(row / norm, model.tension_max_n / norm);     // t_i <= Tmax
    lp.add(-row / norm, -model.tension_min_n / norm);   // t_i >= Tmin
  }
  lp.add(Eigen::Matrix<double, D, 1>::Unit(kKernel), 1.0);   // s <= 1
  lp.add(-Eigen::Matrix<double, D, 1>::Unit(kKernel), 0.0);  // s >= 0
  Eigen::Matrix<double, D, 1> x;
  if (!solve_small_lp<D>(lp, x)) return false;
  lambda = x.template head<kKernel>();
  scale = std::clamp(x(kKernel), 0.0, 1.0);
  return true;
}

// Point of {Tmin <= t <= cap} closest to the previous tensions.
template <int R>
bool project_toward_previous(const TensionDistributionModel& model, const Tensions& particular,
                             const NullBasis<R>& basis, double cap, double box, double tolerance,
                             const Tensions& previous, Eigen::Matrix<double, kN - R, 1>& lambda) {
  constexpr int kKernel = kN - R;
  SmallLp<kKernel> polytope;
  polytope.box = box;
  polytope.tolerance = tolerance;
  for (int i = 0; i < kN; ++i) {
    const Eigen::Matrix<double, kKernel, 1> row = basis.row(i).transpose();
    const double norm = row.norm();
    if (norm <= 1e-12) continue;  // t_i fixed by the wrench: already checked by the LP
    polytope.add(row / norm, (cap - particular(i)) / norm);
    polytope.add(-row / norm, (particular(i) - model.tension_min_n) / norm);
  }
  const Eigen::Matrix<double, kKernel, 1> target = basis.transpose() * (previous - particular);
  return project_onto_polytope<kKernel>(polytope, target, lambda);
}

// Common end of every successful solve: checks, max tension, Data update.
template <int R>
TensionResult finish(const TensionDistributionModel& model, TensionDistributionData& data,
                     TensionResult& result, double scale) {
  if (!result.tension_n.allFinite()) return safe_result<R>(model, TensionStatus::kSingular);
  result.max_tension_n = result.tension_n.maxCoeff();
  result.wrench_scale = scale;
  data.previous_n = result.tension_n;
  data.has_previous = true;
  return result;
}

template <int R>
TensionResult distribute(const TensionDistributionModel& model, TensionDistributionData& data,
                         const Structure<R>& structure, const WrenchR<R>& wrench) {
  constexpr int kKernel = kN - R;
  Tensions particular;
  NullBasis<R> basis;
  int unit_row = 0;
  // A NaN or infinity in K or w makes the elimination fail (NaN pivot or
  // non-finite result), so the input check is only needed to name the cause.
  if (!solution_space<R>(structure, wrench, particular, basis, unit_row)) {
    const bool finite = structure.allFinite() && wrench.allFinite();
    return safe_result<R>(model, finite ? TensionStatus::kSingular : TensionStatus::kNonFiniteInput);
  }
  TensionResult result;
  Eigen::Matrix<double, kKernel, 1> lambda;
  double z = 0.0;
  double scale = 1.0;
  // Fast path: the dual simplex on the elimination's basis, accepted only
  // with its optimality certificate and z <= Tmax.
  const double fast_tolerance =
      1e-12 * std::max(model.tension_max_n, particular.cwiseAbs().maxCoeff());
  const bool fast = solve_min_max_dual<R>(model, particular, basis, unit_row, fast_tolerance,
                                          data.active_rows, lambda, z) &&
                    z <= model.tension_max_n + fast_tolerance;
  if (fast && !model.options.continuity) {
    result.status = TensionStatus::kOptimal;
    result.tension_n = particular + basis * lambda;
    return finish<R>(model, data, result, 1.0);
  }
  // The rest works in an orthonormal basis with a minimum-norm particular
  // solution: the Seidel LPs bound lambda by `box` and the continuity
  // projection measures Euclidean distance in tension space.
  if (fast) {
    result.status = TensionStatus::kOptimal;
    const Tensions optimum = particular + basis * lambda;
    orthonormalise<R>(particular, basis);
    lambda = basis.transpose() * (optimum - particular);
  } else {
    orthonormalise<R>(particular, basis);
  }
  Tensions base = particular;
  const double scale_n = std::max(model.tension_max_n, particular.cwiseAbs().maxCoeff());
  const double tolerance = 1e-12 * scale_n;
  // |lambda| = |t - t_p| <= sqrt(8) (Tmax + |t_p|_inf) on the feasible set.
  const double box = 4.0 * (std::sqrt(double(kN)) * (model.tension_max_n + scale_n) + scale_n);
  if (fast) {
    // optimal already; only the continuity projection below remains
  } else if (solve_min_max<R>(model, base, basis, box, tolerance, data.active_rows, lambda, z)) {
    result.status = TensionStatus::kOptimal;
  } else {
    Eigen::Matrix<double, kKernel, 1> scale_lambda;
    if (!solve_max_scale<R>(model, particular, basis, box, tolerance, scale_lambda, scale)) {
      return safe_result<R>(model, TensionStatus::kNoTautSolution);
    }
    result.status = TensionStatus::kScaledWrench;
    base = scale * particular;
    if (!solve_min_max<R>(model, base, basis, box, tolerance, data.active_rows, lambda, z)) {
      lambda = scale_lambda;  // the feasible set for s w is (nearly) one point
      z = (base + basis * lambda).maxCoeff();
    }
  }

  if (model.options.continuity && data.has_previous) {
    const double cap = std::min(model.tension_max_n, z + std::max(0.0, model.options.continuity_slack_n));
    Eigen::Matrix<double, kKernel, 1> smooth;
    if (project_toward_previous<R>(model, base, basis, cap, box, tolerance, data.previous_n, smooth)) {
      lambda = smooth;
    }
  }

  result.tension_n = base + basis * lambda;
  if (result.status == TensionStatus::kScaledWrench) {
    // The fallback's vertex (the max-scale LP's, when the min-max LP for
    // s w fails) can sit a few nN outside the box (fuzz finding 5 in
    // docs/reliability.md: 8.9e-9 N above Tmax); the bounds are the
    // contract, the wrench is already a scaled one.
    result.tension_n = result.tension_n.cwiseMax(model.tension_min_n).cwiseMin(model.tension_max_n);
  }
  return finish<R>(model, data, result, scale);
}

template <int R>
TensionResult pseudoinverse(const TensionDistributionModel& model, const Structure<R>& structure,
                            const WrenchR<R>& wrench) {
  if (!structure.allFinite() || !wrench.allFinite()) {
    return safe_result<R>(model, TensionStatus::kNonFiniteInput);
  }
  const Eigen::JacobiSVD<Structure<R>> svd(structure, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sigma = svd.singularValues();
  if (!(sigma(R - 1) > kRankTolerance * sigma(0))) {
    return safe_result<R>(model, TensionStatus::kSingular);
  }
  const Tensions middle = Tensions::Constant(0.5 * (model.tension_min_n + model.tension_max_n));
  const WrenchR<R> defect = wrench - structure * middle;
  // K^+ = V diag(1/sigma) U^T on the first R columns of V.
  const WrenchR<R> projected = (svd.matrixU().transpose() * defect).cwiseQuotient(sigma);
  TensionResult result;
  result.tension_n = middle + svd.matrixV().template leftCols<R>() * projected;
  result.max_tension_n = result.tension_n.maxCoeff();
  result.wrench_scale = 1.0;
  const bool within = result.tension_n.minCoeff() >= model.tension_min_n &&
                      result.max_tension_n <= model.tension_max_n;
  result.status = within ? TensionStatus::kFeasible : TensionStatus::kOutOfLimits;
  return result;
}

}  // namespace

const char* to_string(TensionStatus status) {
  switch (status) {
    case TensionStatus::kOptimal: return "optimal";
    case TensionStatus::kScaledWrench: return "scaled_wrench";
    case TensionStatus::kNoTautSolution: return "no_taut_solution";
    case TensionStatus::kSingular: return "singular";
    case TensionStatus::kNonFiniteInput: return "non_finite_input";
    case TensionStatus::kFeasible: return "feasible";
    case TensionStatus::kOutOfLimits: return "out_of_limits";
  }
  return "unknown";
}

TensionDistributionModel make_tension_distribution_model(const Geometry& geometry,
                                                         const TensionDistributionOptions& options) {
  TensionDistributionModel model;
  model.tension_min_n = geometry.tension_min_n;
  model.tension_max_n = geometry.tension_max_n;
  model.options = options;
  return model;
}

TensionResult distribute_tension(const TensionDistributionModel& model, TensionDistributionData& data,
                                 const StructureMatrix6& structure, const Wrench6& wrench) {
  return distribute<6>(model, data, structure, wrench);
}

TensionResult distribute_tension(const TensionDistributionModel& model, TensionDistributionData& data,
                                 const StructureMatrix7& structure, const Wrench7& wrench) {
  return distribute<7>(model, data, structure, wrench);
}

TensionResult distribute_tension_pseudoinverse(const TensionDistributionModel& model,
                                               const StructureMatrix6& structure, const Wrench6& wrench) {
  return pseudoinverse<6>(model, structure, wrench);
}

TensionResult distribute_tension_pseudoinverse(const TensionDistributionModel& model,
                                               const StructureMatrix7& structure, const Wrench7& wrench) {
  return pseudoinverse<7>(model, structure, wrench);
}

}  // namespace hx::tension
