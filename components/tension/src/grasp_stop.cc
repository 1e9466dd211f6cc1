#include "hx/tension/grasp_stop.h"

#include <Eigen/Cholesky>

namespace hx::tension {

GraspStopLimits grasp_stop_limits(const Geometry& geometry) {
  GraspStopLimits limits;
  limits.radius_min_m = geometry.grasp_radius_min_m;
  limits.radius_max_m = geometry.grasp_radius_max_m;
  limits.force_limit_max_n = geometry.tension_max_n;
  return limits;
}

void check_grasp_stop(const GraspStopParams& in, const GraspStopLimits& limits, FieldCheck& check,
                      GraspStopParams& out) {
  if (!in.active) {  // unused: only finiteness matters, and the copy is all zero
    check.finite(in.radius_m, "grasp_stop.radius_m");
    check.finite(in.stiffness_n_per_m, "grasp_stop.stiffness_n_per_m");
    check.finite(in.damping_n_s_per_m, "grasp_stop.damping_n_s_per_m");
    check.finite(in.integral_n_per_m_s, "grasp_stop.integral_n_per_m_s");
    check.finite(in.force_limit_n, "grasp_stop.force_limit_n");
    out = GraspStopParams{};
    return;
  }
  out.active = true;
  out.radius_m = check.clamp(in.radius_m, limits.radius_min_m, limits.radius_max_m, "grasp_stop.radius_m");
  out.stiffness_n_per_m =
      check.clamp(in.stiffness_n_per_m, 0.0, limits.stiffness_max_n_per_m, "grasp_stop.stiffness_n_per_m");
  out.damping_n_s_per_m =
      check.clamp(in.damping_n_s_per_m, 0.0, limits.damping_max_n_s_per_m, "grasp_stop.damping_n_s_per_m");
  out.integral_n_per_m_s =
      check.clamp(in.integral_n_per_m_s, 0.0, limits.integral_max_n_per_m_s, "grasp_stop.integral_n_per_m_s");
  out.force_limit_n = check.clamp(in.force_limit_n, 0.0, limits.force_limit_max_n, "grasp_stop.force_limit_n");
}

GraspStopTerms grasp_stop_terms(const StructureMatrix7& k, GraspStopData& data) {
  GraspStopTerms terms;
  if (!k.allFinite()) return terms;
  // dq = J^+ dl with J = -K^T: J^+ = -(K K^T)^-1 K; the radius is q(6).
  const Eigen::LDLT<Eigen::Matrix<double, 7, 7>> normal(k * k.transpose());
  if (normal.info() != Eigen::Success || !(normal.vectorD().minCoeff() > 1e-12 * normal.vectorD().maxCoeff())) {
    return terms;
  }
  const Eigen::Matrix<double, 7, 1> unit_radius = Eigen::Matrix<double, 7, 1>::Unit(6);
  const Eigen::Matrix<double, kStringCount, 1> row = -(k.transpose() * normal.solve(unit_radius));
  // The pattern: min max d subject to K d = (0, ..., 0, 1), d >= 0.
  TensionDistributionModel model;
  model.tension_min_n = 0.0;
  model.tension_max_n = 1e3;  // per newton of grasp force: never binding
  Wrench7 unit_grasp = Wrench7::Zero();
  unit_grasp(6) = 1.0;
  const TensionResult pattern = distribute_tension(model, data.distribution, k, unit_grasp);
  if (pattern.status != TensionStatus::kOptimal || !row.allFinite()) return terms;
  for (int i = 0; i < kStringCount; ++i) {
    terms.radius_per_length[i] = row(i);
    terms.tension_per_grasp_n[i] = std::max(0.0, pattern.tension_n(i));
  }
  terms.valid = true;
  return terms;
}

}  // namespace hx::tension
