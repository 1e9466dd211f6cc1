#include "hx/tension/tension_distribution.h"

#include <cmath>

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
// kernel columns. False when K is rank deficient.
template <int R>
bool solution_space(const Structure<R>& structure, const WrenchR<R>& wrench, Tensions& particular,
                    NullBasis<R>& basis) {
  constexpr int kKernel = kN - R;
  constexpr int kCols = kN + 1;
  double m[R][kCols];
  for (int i = 0; i < R; ++i) {
    for (int j = 0; j < kN; ++j) m[i][j] = structure(i, j);
    m[i][kN] = wrench(i);
  }
  int column[kN];
  for (int j = 0; j < kN; ++j) column[j] = j;
  double first_pivot = 0.0;
  for (int p = 0; p < R; ++p) {
    // Column pivoting within row p (rows keep their order): the largest
    // remaining entry of the row becomes the pivot. As robust as complete
    // pivoting for a full-rank K and 4x fewer (unpredictable) comparisons.
    int pivot_col = p;
    double best = std::abs(m[p][p]);
    for (int j = p + 1; j < kN; ++j) {
      const double v = std::abs(m[p][j]);
      pivot_col = v > best ? j : pivot_col;
      best = v > best ? v : best;
    }
    if (p == 0) first_pivot = best;
    if (!(best > kRankTolerance * first_pivot) || !(first_pivot > 0.0)) return false;
    if (pivot_col != p) {
      for (int i = 0; i < R; ++i) std::swap(m[i][p], m[i][pivot_col]);
      std::swap(column[p], column[pivot_col]);
    }
    const double inverse = 1.0 / m[p][p];
    for (int j = p; j < kCols; ++j) m[p][j] *= inverse;
    for (int i = 0; i < R; ++i) {  // Gauss-Jordan: clear the column above and below
      if (i == p) continue;
      const double factor = m[i][p];
      if (factor == 0.0) continue;
      for (int j = p; j < kCols; ++j) m[i][j] -= factor * m[p][j];
    }
  }
  // Now [I | C | w'] in permuted columns: x_B = w' - C x_C.
  particular.setZero();
  basis.setZero();
  for (int i = 0; i < R; ++i) {
    particular(column[i]) = m[i][kN];
    for (int k = 0; k < kKernel; ++k) basis(column[i], k) = -m[i][R + k];
  }
  for (int k = 0; k < kKernel; ++k) basis(column[R + k], k) = 1.0;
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

// min z over (lambda, z): z >= t_i, t_i >= Tmin, with t = particular +
// basis * lambda; z <= Tmax is checked on the result. Seidel's algorithm is
// exact for any row order but its cost is not: rows are interleaved as
// (upper row of the largest t_p, lower row of the smallest t_p, ...), the
// likely active ones first, which cuts the recursions ~6x on random inputs.
template <int R>
bool solve_min_max(const TensionDistributionModel& model, const Tensions& particular,
                   const NullBasis<R>& basis, double box, double tolerance,
                   Eigen::Matrix<double, kN - R, 1>& lambda, double& z) {
  constexpr int kKernel = kN - R;
  constexpr int D = kKernel + 1;
  SmallLp<D> lp;
  lp.box = box;
  lp.tolerance = tolerance;
  lp.objective = Eigen::Matrix<double, D, 1>::Unit(kKernel);
  const std::array<int, kN> order = order_by_tension(particular);
  Eigen::Matrix<double, D, 1> row;
  for (int q = 0; q < kN; ++q) {
    const int upper = order[static_cast<std::size_t>(q)];  // t_i - z <= 0
    row.template head<kKernel>() = basis.row(upper).transpose();
    row(kKernel) = -1.0;
    double norm = row.norm();
    lp.add(row / norm, -particular(upper) / norm);
    const int lower = order[static_cast<std::size_t>(kN - 1 - q)];  // -t_i <= -Tmin
    row.template head<kKernel>() = -basis.row(lower).transpose();
    row(kKernel) = 0.0;
    norm = row.norm();
    const double rhs = particular(lower) - model.tension_min_n;
    if (norm > 1e-12) {
      lp.add(row / norm, rhs / norm);
    } else if (rhs < -tolerance) {
      return false;
    }
  }
  Eigen::Matrix<double, D, 1> x;
  if (!solve_small_lp<D>(lp, x)) return false;
  if (x(kKernel) > model.tension_max_n + tolerance) return false;
  lambda = x.template head<kKernel>();
  z = x(kKernel);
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
  if (solve_min_max<R>(model, base, basis, box, tolerance, lambda, z)) {
    result.status = TensionStatus::kOptimal;
  } else {
    Eigen::Matrix<double, kKernel, 1> scale_lambda;
    if (!solve_max_scale<R>(model, particular, basis, box, tolerance, scale_lambda, scale)) {
      return safe_result<R>(model, TensionStatus::kNoTautSolution);
    }
    result.status = TensionStatus::kScaledWrench;
    base = scale * particular;
    if (!solve_min_max<R>(model, base, basis, box, tolerance, lambda, z)) {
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
