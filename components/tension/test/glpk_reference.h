// GLPK formulation of the tension distribution, the independent reference
// of tension_distribution_test and tension_bench (never linked into
// hx_tension):
//   variables t_1..t_8 in [Tmin, Tmax], z;   min z
//   K t = w;   t_i - z <= 0.
// and of the wrench scaling: max s in [0, 1] with K t - s w = 0.
#pragma once

#include <Eigen/Core>

#include "hx/tension/structure_matrix.h"

struct glp_prob;

namespace hx::tension::testing {

struct GlpkSolution {
  bool feasible = false;
  double objective = 0.0;  // max tension (min-max) or s (scaling)
  Tensions tension_n = Tensions::Zero();
};

/// One GLPK problem reused across solves (warm-started simplex).
class GlpkTensionLp {
 public:
  GlpkTensionLp(int wrench_rows, double tension_min_n, double tension_max_n);
  ~GlpkTensionLp();
  GlpkTensionLp(const GlpkTensionLp&) = delete;
  GlpkTensionLp& operator=(const GlpkTensionLp&) = delete;

  /// min max t (wrench_rows x 8 structure, wrench of wrench_rows).
  GlpkSolution solve_min_max(const Eigen::Ref<const Eigen::MatrixXd>& structure,
                             const Eigen::Ref<const Eigen::VectorXd>& wrench);
  /// max s such that s w is feasible.
  GlpkSolution solve_max_scale(const Eigen::Ref<const Eigen::MatrixXd>& structure,
                               const Eigen::Ref<const Eigen::VectorXd>& wrench);

 private:
  int rows_;
  glp_prob* min_max_;
  glp_prob* max_scale_;
};

}  // namespace hx::tension::testing
