#include "hx/tension/small_lp.h"

#include <algorithm>
#include <cmath>

namespace hx::tension {
namespace {

constexpr int kMax = kSmallLpMaxConstraints;
// A reduced row whose normal is shorter than this is treated as parallel to
// the plane it was reduced on (0 . x <= b).
constexpr double kDegenerateRow = 1e-12;

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// The feasible interval {x : a_j x <= b_j, j < n} within [-box, box] in 1-D.
// False when it is empty; an interval empty only up to rounding becomes its
// midpoint if that violates no row by more than the tolerance.
bool interval_1d(const Vec<1>* a, const double* b, int n, double box, double tolerance, double& low,
                 double& high) {
  low = -box;
  high = box;
  for (int j = 0; j < n; ++j) {
    const double aj = a[j](0);
    if (std::abs(aj) <= kDegenerateRow) {
      if (b[j] < -tolerance) return false;
      continue;
    }
    const double bound = b[j] / aj;
    if (aj > 0.0) {
      high = std::min(high, bound);
    } else {
      low = std::max(low, bound);
    }
  }
  if (low > high) {
    const double mid = 0.5 * (low + high);
    for (int j = 0; j < n; ++j) {
      if (a[j](0) * mid > b[j] + tolerance) return false;
    }
    low = high = mid;
  }
  return true;
}

// Base case: min c x over {a_j x <= b_j} within [-box, box].
bool solve_1d(const Vec<1>* a, const double* b, int n, double c, double box, double tolerance,
              double& x) {
  double low = 0.0, high = 0.0;
  if (!interval_1d(a, b, n, box, tolerance, low, high)) return false;
  x = c > 0.0 ? low : (c < 0.0 ? high : 0.5 * (low + high));
  return true;
}

template <int D>
bool solve_recursive(const Vec<D>* a, const double* b, int n, const Vec<D>& c, double box,
                     double tolerance, Vec<D>& x);

template <>
bool solve_recursive<1>(const Vec<1>* a, const double* b, int n, const Vec<1>& c, double box,
                        double tolerance, Vec<1>& x) {
  return solve_1d(a, b, n, c(0), box, tolerance, x(0));
}

// Writes row . x <= rhs with x_k eliminated through plane . x = plane_rhs.
template <int D>
inline __attribute__((always_inline)) void reduce_row(const Vec<D>& row, double rhs, const Vec<D>& plane, double plane_rhs, int k,
                Vec<D - 1>& reduced, double& reduced_rhs) {
  const double factor = row(k) / plane(k);
  int out = 0;
  for (int j = 0; j < D; ++j) {
    if (j == k) continue;
    reduced(out++) = row(j) - factor * plane(j);
  }
  reduced_rhs = rhs - factor * plane_rhs;
}

template <int D>
bool solve_recursive(const Vec<D>* a, const double* b, int n, const Vec<D>& c, double box,
                     double tolerance, Vec<D>& x) {
  for (int k = 0; k < D; ++k) x(k) = c(k) > 0.0 ? -box : (c(k) < 0.0 ? box : 0.0);
  std::array<Vec<D - 1>, kMax> sub_a;
  std::array<double, kMax> sub_b;
  for (int i = 0; i < n; ++i) {
    if (a[i].dot(x) <= b[i] + tolerance) continue;
    int k = 0;
    const double pivot_size = a[i].cwiseAbs().maxCoeff(&k);
    if (pivot_size <= kDegenerateRow) return false;  // 0 . x <= b < 0
    int m = 0;
    for (int j = 0; j < i; ++j, ++m) {
      reduce_row<D>(a[j], b[j], a[i], b[i], k, sub_a[static_cast<std::size_t>(m)],
                    sub_b[static_cast<std::size_t>(m)]);
    }
    // The eliminated variable's box becomes two general rows.
    const Vec<D> unit = Vec<D>::Unit(k);
    reduce_row<D>(unit, box, a[i], b[i], k, sub_a[static_cast<std::size_t>(m)],
                  sub_b[static_cast<std::size_t>(m)]);
    ++m;
    reduce_row<D>(-unit, box, a[i], b[i], k, sub_a[static_cast<std::size_t>(m)],
                  sub_b[static_cast<std::size_t>(m)]);
    ++m;
    Vec<D - 1> sub_c;
    double unused = 0.0;
    reduce_row<D>(c, 0.0, a[i], b[i], k, sub_c, unused);
    Vec<D - 1> y;
    if (!solve_recursive<D - 1>(sub_a.data(), sub_b.data(), m, sub_c, box, tolerance, y)) {
      return false;
    }
    double rest = b[i];
    int in = 0;
    for (int j = 0; j < D; ++j) {
      if (j == k) continue;
      x(j) = y(in++);
      rest -= a[i](j) * x(j);
    }
    x(k) = rest / a[i](k);
  }
  return true;
}

// Closest point to `target` on {x : a_j x <= b_j, j < n} within the box, 1-D.
bool project_1d(const Vec<1>* a, const double* b, int n, double target, double box,
                double tolerance, double& x) {
  double low = 0.0, high = 0.0;
  if (!interval_1d(a, b, n, box, tolerance, low, high)) return false;
  x = std::clamp(target, low, high);
  return true;
}

}  // namespace

template <int D>
bool solve_small_lp(const SmallLp<D>& lp, Eigen::Matrix<double, D, 1>& x) {
  Eigen::Matrix<double, D, 1> solution;
  if (!solve_recursive<D>(lp.normal.data(), lp.offset.data(), lp.count, lp.objective, lp.box,
                          lp.tolerance, solution)) {
    return false;
  }
  x = solution;
  return true;
}

template <>
bool project_onto_polytope<1>(const SmallLp<1>& constraints, const Eigen::Matrix<double, 1, 1>& target,
                              Eigen::Matrix<double, 1, 1>& x) {
  double value = 0.0;
  if (!project_1d(constraints.normal.data(), constraints.offset.data(), constraints.count,
                  target(0), constraints.box, constraints.tolerance, value)) {
    return false;
  }
  x(0) = value;
  return true;
}

template <>
bool project_onto_polytope<2>(const SmallLp<2>& constraints, const Eigen::Vector2d& target,
                              Eigen::Vector2d& x) {
  const double box = constraints.box;
  const double tolerance = constraints.tolerance;
  Eigen::Vector2d current = target.cwiseMax(-box).cwiseMin(box);
  std::array<Vec<1>, kMax> sub_a;
  std::array<double, kMax> sub_b;
  for (int i = 0; i < constraints.count; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const Eigen::Vector2d& normal = constraints.normal[si];
    const double offset = constraints.offset[si];
    if (normal.dot(current) <= offset + tolerance) continue;
    const double norm_sq = normal.squaredNorm();
    if (norm_sq <= kDegenerateRow * kDegenerateRow) return false;
    // Line normal . x = offset as origin + s * direction, |direction| = 1.
    const Eigen::Vector2d origin = normal * (offset / norm_sq);
    const Eigen::Vector2d direction = Eigen::Vector2d(-normal.y(), normal.x()) / std::sqrt(norm_sq);
    int m = 0;
    for (int j = 0; j < i; ++j, ++m) {
      const auto sj = static_cast<std::size_t>(j);
      sub_a[static_cast<std::size_t>(m)](0) = constraints.normal[sj].dot(direction);
      sub_b[static_cast<std::size_t>(m)] = constraints.offset[sj] - constraints.normal[sj].dot(origin);
    }
    for (int k = 0; k < 2; ++k) {
      sub_a[static_cast<std::size_t>(m)](0) = direction(k);
      sub_b[static_cast<std::size_t>(m)] = box - origin(k);
      ++m;
      sub_a[static_cast<std::size_t>(m)](0) = -direction(k);
      sub_b[static_cast<std::size_t>(m)] = box + origin(k);
      ++m;
    }
    double s = 0.0;
    if (!project_1d(sub_a.data(), sub_b.data(), m, (target - origin).dot(direction), box, tolerance,
                    s)) {
      return false;
    }
    current = origin + s * direction;
  }
  x = current;
  return true;
}

template bool solve_small_lp<1>(const SmallLp<1>&, Eigen::Matrix<double, 1, 1>&);
template bool solve_small_lp<2>(const SmallLp<2>&, Eigen::Matrix<double, 2, 1>&);
template bool solve_small_lp<3>(const SmallLp<3>&, Eigen::Matrix<double, 3, 1>&);

}  // namespace hx::tension
