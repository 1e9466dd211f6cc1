#include "glpk_reference.h"

#include <glpk.h>

#include <stdexcept>

namespace hx::tension::testing {
namespace {

constexpr int kN = kStringCount;

bool run_simplex(glp_prob* problem) {
  glp_smcp parameters;
  glp_init_smcp(&parameters);
  parameters.msg_lev = GLP_MSG_OFF;
  parameters.tol_bnd = 1e-10;
  parameters.tol_dj = 1e-10;
  int code = glp_simplex(problem, &parameters);
  if (code != 0) {  // e.g. the warm basis became singular: restart from scratch
    glp_std_basis(problem);
    code = glp_simplex(problem, &parameters);
  }
  if (code != 0) throw std::runtime_error("glp_simplex failed with code " + std::to_string(code));
  return glp_get_status(problem) == GLP_OPT;
}

}  // namespace

GlpkTensionLp::GlpkTensionLp(int wrench_rows, double tension_min_n, double tension_max_n)
    : rows_(wrench_rows), min_max_(glp_create_prob()), max_scale_(glp_create_prob()) {
  // min z; columns t_1..t_8, z; rows: K t = w (rows_), t_i - z <= 0 (8).
  glp_set_obj_dir(min_max_, GLP_MIN);
  glp_add_cols(min_max_, kN + 1);
  for (int j = 1; j <= kN; ++j) glp_set_col_bnds(min_max_, j, GLP_DB, tension_min_n, tension_max_n);
  glp_set_col_bnds(min_max_, kN + 1, GLP_FR, 0.0, 0.0);
  glp_set_obj_coef(min_max_, kN + 1, 1.0);
  glp_add_rows(min_max_, rows_ + kN);
  for (int i = 1; i <= kN; ++i) {
    int index[3] = {0, i, kN + 1};
    double value[3] = {0.0, 1.0, -1.0};
    glp_set_mat_row(min_max_, rows_ + i, 2, index, value);
    glp_set_row_bnds(min_max_, rows_ + i, GLP_UP, 0.0, 0.0);
  }
  // max s; columns t_1..t_8, s in [0, 1]; rows K t - s w = 0.
  glp_set_obj_dir(max_scale_, GLP_MAX);
  glp_add_cols(max_scale_, kN + 1);
  for (int j = 1; j <= kN; ++j) glp_set_col_bnds(max_scale_, j, GLP_DB, tension_min_n, tension_max_n);
  glp_set_col_bnds(max_scale_, kN + 1, GLP_DB, 0.0, 1.0);
  glp_set_obj_coef(max_scale_, kN + 1, 1.0);
  glp_add_rows(max_scale_, rows_);
}

GlpkTensionLp::~GlpkTensionLp() {
  glp_delete_prob(max_scale_);
  glp_delete_prob(min_max_);
}

GlpkSolution GlpkTensionLp::solve_min_max(const Eigen::Ref<const Eigen::MatrixXd>& structure,
                                          const Eigen::Ref<const Eigen::VectorXd>& wrench) {
  int index[kN + 1];
  double value[kN + 1];
  for (int i = 0; i < rows_; ++i) {
    for (int j = 0; j < kN; ++j) {
      index[j + 1] = j + 1;
      value[j + 1] = structure(i, j);
    }
    glp_set_mat_row(min_max_, i + 1, kN, index, value);
    glp_set_row_bnds(min_max_, i + 1, GLP_FX, wrench(i), wrench(i));
  }
  GlpkSolution solution;
  solution.feasible = run_simplex(min_max_);
  if (solution.feasible) {
    solution.objective = glp_get_obj_val(min_max_);
    for (int j = 0; j < kN; ++j) solution.tension_n(j) = glp_get_col_prim(min_max_, j + 1);
  }
  return solution;
}

GlpkSolution GlpkTensionLp::solve_max_scale(const Eigen::Ref<const Eigen::MatrixXd>& structure,
                                            const Eigen::Ref<const Eigen::VectorXd>& wrench) {
  int index[kN + 2];
  double value[kN + 2];
  for (int i = 0; i < rows_; ++i) {
    for (int j = 0; j < kN; ++j) {
      index[j + 1] = j + 1;
      value[j + 1] = structure(i, j);
    }
    index[kN + 1] = kN + 1;
    value[kN + 1] = -wrench(i);
    glp_set_mat_row(max_scale_, i + 1, kN + 1, index, value);
    glp_set_row_bnds(max_scale_, i + 1, GLP_FX, 0.0, 0.0);
  }
  GlpkSolution solution;
  solution.feasible = run_simplex(max_scale_);
  if (solution.feasible) {
    solution.objective = glp_get_obj_val(max_scale_);
    for (int j = 0; j < kN; ++j) solution.tension_n(j) = glp_get_col_prim(max_scale_, j + 1);
  }
  return solution;
}

}  // namespace hx::tension::testing
