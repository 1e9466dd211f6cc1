#include "hx/tension/tension_distribution.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>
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

// t = particular + basis * lambda for every solution of K t = w; basis
// orthonormal, particular orthogonal to it (minimum norm, = K^+ w).
// Gauss-Jordan elimination with column pivoting on [K | w] (plain arrays:
// ~5x faster than Eigen's fixed-size QR here), then Gram-Schmidt on the
// kernel columns. False when K is rank deficient. Columns are not swapped:
// each row remembers its pivot column, and every row operation runs over
// all (padded) columns with a fixed trip count so that -O2 unrolls and
// vectorises it.
template <int R>
bool solution_space(const Structure<R>& structure, const WrenchR<R>& wrench, Tensions& particular,
                    NullBasis<R>& basis) {
  constexpr int kKernel = kN - R;
  constexpr int kCols = kN + 2;  // K | w | padding (even width for SSE2 pairs)
  Eigen::Matrix<double, R, kCols, Eigen::RowMajor> m;
  m.template leftCols<kN>() = structure;
  m.col(kN) = wrench;
  m.col(kN + 1).setZero();
  int pivot_of_row[R];
  bool used[kN] = {};
  double first_pivot = 0.0;
  for (int p = 0; p < R; ++p) {
    // Column pivoting within row p (rows keep their order): the largest
    // entry of the row among the columns not yet pivoted becomes the pivot.
    // As robust as complete pivoting for a full-rank K and 4x fewer
    // (unpredictable) comparisons.
    int pivot_col = -1;
    double best = -1.0;
    for (int j = 0; j < kN; ++j) {
      const double v = used[j] ? -1.0 : std::abs(m(p, j));
      pivot_col = v > best ? j : pivot_col;
      best = v > best ? v : best;
    }
    if (p == 0) first_pivot = best;
    if (!(best > kRankTolerance * first_pivot) || !(first_pivot > 0.0)) return false;
    used[pivot_col] = true;
    pivot_of_row[p] = pivot_col;
    // Gauss-Jordan: scale the pivot row, clear the column above and below
    // (one rank-1 update of the whole array, then the pivot row restored).
    const Eigen::Matrix<double, 1, kCols> pivot_row = m.row(p) * (1.0 / m(p, pivot_col));
    const Eigen::Matrix<double, R, 1> factor = m.col(pivot_col);
    m.noalias() -= factor * pivot_row;
    m.row(p) = pivot_row;
  }
  // Now x_B = w' - C x_C with B the pivot columns, C the free ones.
  int free_col[kKernel] = {};
  for (int j = 0, k = 0; j < kN; ++j) {
    if (!used[j]) free_col[k++] = j;
  }
  particular.setZero();
  basis.setZero();
  for (int i = 0; i < R; ++i) {
    particular(pivot_of_row[i]) = m(i, kN);
    for (int k = 0; k < kKernel; ++k) basis(pivot_of_row[i], k) = -m(i, free_col[k]);
  }
  for (int k = 0; k < kKernel; ++k) basis(free_col[k], k) = 1.0;
  for (int k = 0; k < kKernel; ++k) {  // modified Gram-Schmidt, kKernel <= 2
    for (int q = 0; q < k; ++q) basis.col(k) -= basis.col(q).dot(basis.col(k)) * basis.col(q);
    basis.col(k).normalize();
  }
  particular -= basis * (basis.transpose() * particular);
  return particular.allFinite() && basis.allFinite();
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

// Warm start: the vertex where the hinted rows are active, if it is the
// optimum of `lp`. Exact KKT test: the vertex satisfies every row (within
// lp.tolerance, as Seidel's result does) and the objective is a
// non-negative combination of the active rows' outward normals,
// c = -sum_j mu_j a_j with mu >= 0. Any failure (row missing, singular
// active set, a violated row, a negative multiplier) returns false and the
// caller solves the LP from scratch.
template <int D>
bool vertex_is_optimal(const SmallLp<D>& lp, const std::array<int, 2 * kN>& row_of_code,
                       const ActiveRowHint& hint, Eigen::Matrix<double, D, 1>& x) {
  Eigen::Matrix<double, D, D> active;
  Eigen::Matrix<double, D, 1> rhs;
  for (int h = 0; h < D; ++h) {
    const int row = row_of_code[static_cast<std::size_t>(hint.rows[static_cast<std::size_t>(h)])];
    if (row < 0) return false;
    active.row(h) = lp.normal[static_cast<std::size_t>(row)].transpose();
    rhs(h) = lp.offset[static_cast<std::size_t>(row)];
  }
  Eigen::Matrix<double, D, D> inverse;
  double determinant = 0.0;
  bool invertible = false;
  active.computeInverseAndDetWithCheck(inverse, determinant, invertible, 1e-9);  // rows are unit
  if (!invertible) return false;
  const Eigen::Matrix<double, D, 1> vertex = inverse * rhs;
  const Eigen::Matrix<double, D, 1> multipliers = -(inverse.transpose() * lp.objective);
  if (!(multipliers.minCoeff() >= 0.0) || !(vertex.cwiseAbs().maxCoeff() <= lp.box)) return false;
  for (int j = 0; j < lp.count; ++j) {
    const auto sj = static_cast<std::size_t>(j);
    if (!(lp.normal[sj].dot(vertex) <= lp.offset[sj] + lp.tolerance)) return false;
  }
  x = vertex;
  return true;
}

// min z over (lambda, z): z >= t_i, t_i >= Tmin, with t = particular +
// basis * lambda; z <= Tmax is checked on the result. Warm start: if the
// vertex of the rows active at the previous cycle's optimum (`hint`, codes
// i < kN: upper row of string i, kN + i: lower row) passes the KKT test it
// is the answer (along a smooth trajectory the active set rarely changes);
// otherwise Seidel's algorithm. It is exact for any row order but its cost
// is not: rows are interleaved as (upper row of the largest t_p, lower row
// of the smallest t_p, ...), the likely active ones first, which cuts the
// recursions ~6x on random inputs. On return `hint` holds the D rows of
// least slack at the new optimum.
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
  std::array<int, 2 * kN> row_of_code;
  row_of_code.fill(-1);
  bool feasible = true;
  const auto add_row = [&](int code) __attribute__((always_inline)) {
    Eigen::Matrix<double, D, 1> row;
    if (code < kN) {  // t_i - z <= 0
      const double upper_scale = upper_scales(code);
      row.template head<kKernel>() = basis.row(code).transpose() * upper_scale;
      row(kKernel) = -upper_scale;
      code_of_row[static_cast<std::size_t>(lp.count)] = code;
      row_of_code[static_cast<std::size_t>(code)] = lp.count;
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
      row_of_code[static_cast<std::size_t>(code)] = lp.count;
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
  const bool warm = hint.count == D && vertex_is_optimal<D>(lp, row_of_code, hint, x);
  if (!warm && !solve_small_lp<D>(lp, x)) return false;
  if (x(kKernel) > model.tension_max_n + tolerance) return false;
  lambda = x.template head<kKernel>();
  z = x(kKernel);
  if (warm) return true;  // the hinted rows are still the active set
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

template <int R>
TensionResult distribute(const TensionDistributionModel& model, TensionDistributionData& data,
                         const Structure<R>& structure, const WrenchR<R>& wrench) {
  constexpr int kKernel = kN - R;
  if (!structure.allFinite() || !wrench.allFinite()) {
    return safe_result<R>(model, TensionStatus::kNonFiniteInput);
  }
  Tensions particular;
  NullBasis<R> basis;
  if (!solution_space<R>(structure, wrench, particular, basis)) {
    return safe_result<R>(model, TensionStatus::kSingular);
  }
  const double scale_n = std::max(model.tension_max_n, particular.cwiseAbs().maxCoeff());
  const double tolerance = 1e-12 * scale_n;
  // |lambda| = |t - t_p| <= sqrt(8) (Tmax + |t_p|_inf) on the feasible set.
  const double box = 4.0 * (std::sqrt(double(kN)) * (model.tension_max_n + scale_n) + scale_n);

  TensionResult result;
  Eigen::Matrix<double, kKernel, 1> lambda;
  double z = 0.0;
  double scale = 1.0;
  Tensions base = particular;
  if (solve_min_max<R>(model, base, basis, box, tolerance, data.active_rows, lambda, z)) {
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
  if (!result.tension_n.allFinite()) return safe_result<R>(model, TensionStatus::kSingular);
  result.max_tension_n = result.tension_n.maxCoeff();
  result.wrench_scale = scale;
  data.previous_n = result.tension_n;
  data.has_previous = true;
  return result;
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
