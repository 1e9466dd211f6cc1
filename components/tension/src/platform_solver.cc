#include "hx/tension/platform_solver.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "hx/tension/structure_matrix.h"

namespace hx::tension {

PlatformSolverModel make_platform_solver_model(const Geometry& geometry, const PlatformSolverOptions& options) {
  TensionDistributionOptions distribution;
  distribution.continuity = options.continuity;
  distribution.continuity_slack_n = options.continuity_slack_n;
  return PlatformSolverModel{geometry, options, make_forward_kinematics_model(geometry),
                             make_tension_distribution_model(geometry, distribution), wrench_request_limits(geometry)};
}

const EffectorEstimate& estimate_effector(const PlatformSolverModel& model, PlatformSolverData& data,
                                          const StringArray& lengths_m, int64_t stamp_ns) {
  EffectorEstimate& e = data.estimate;
  const ForwardKinematicsResult fk = solve_forward_kinematics(model.kinematics, data.kinematics, lengths_m);
  e.status = fk.status;
  e.rms_residual_m = fk.rms_residual_m;
  if (fk.status != ForwardKinematicsStatus::kConverged) {
    ++data.kinematics_failures;
    return e;  // the last good pose and rates stay
  }
  if (e.valid && stamp_ns > data.previous_stamp_ns) {
    // First-order low-pass of the finite differences.
    const double dt = (stamp_ns - data.previous_stamp_ns) * 1e-9;
    const double alpha = 1.0 - std::exp(-2.0 * M_PI * model.options.velocity_filter_hz * dt);
    e.linear_velocity_mps += alpha * ((fk.pose.position_m - e.pose.position_m) / dt - e.linear_velocity_mps);
    const Eigen::AngleAxisd delta(fk.pose.orientation * e.pose.orientation.conjugate());
    e.angular_velocity_rad_s += alpha * (delta.axis() * delta.angle() / dt - e.angular_velocity_rad_s);
    e.grasp_radius_rate_mps += alpha * ((fk.pose.grasp_radius_m - e.pose.grasp_radius_m) / dt - e.grasp_radius_rate_mps);
  }
  e.pose = fk.pose;
  e.valid = true;
  data.previous_stamp_ns = stamp_ns;
  return e;
}

TensionAnswer solve_tensions(const PlatformSolverModel& model, PlatformSolverData& data, const WrenchRequest& request) {
  TensionAnswer answer;
  const EffectorEstimate& e = data.estimate;
  const GraspStopParams& stop = request.grasp_stop;
  const StructureMatrix7 k7 = structure_matrix_with_grasp(model.geometry, e.pose);
  // This answer's request: the remote fallback changes it for this answer only.
  Wrench7 wanted = request.wrench;
  bool wanted_grasp = request.grasp_enabled;
  if (stop.active) {
    answer.grasp_terms = grasp_stop_terms(k7, data.grasp);
    if (!answer.grasp_terms.valid) {
      const double penetration = stop.radius_m - e.pose.grasp_radius_m;
      const double g = std::min(stop.stiffness_n_per_m, model.options.remote_stop_stiffness_max_n_per_m) * penetration -
                       stop.damping_n_s_per_m * e.grasp_radius_rate_mps;
      wanted[6] = penetration > 0.0 ? std::clamp(g, 0.0, stop.force_limit_n) : 0.0;
      wanted_grasp = true;
      answer.grasp_stop_remote = true;
      ++data.remote_grasp_stops;
    }
  }
  const bool use_grasp_row = wanted_grasp && wanted[6] > 0.0;
  if (use_grasp_row) answer.distribution = distribute_tension(model.distribution, data.distribution, k7, wanted);
  if (!use_grasp_row || answer.distribution.status == TensionStatus::kNoTautSolution) {
    const StructureMatrix6 k6 = k7.topRows<6>();
    answer.distribution = distribute_tension(model.distribution, data.distribution, k6, wanted.head<6>());
  }
  if (answer.distribution.status != TensionStatus::kOptimal) ++data.infeasible;
  for (int i = 0; i < kStringCount; ++i) answer.tension_n[i] = answer.distribution.tension_n[i];
  answer.reference_length_m = string_lengths(model.geometry, e.pose);
  answer.grasp_stop = stop;
  answer.grasp_stop.active = stop.active && answer.grasp_terms.valid;
  answer.grasp_reference_radius_m = e.pose.grasp_radius_m;
  return answer;
}

}  // namespace hx::tension
