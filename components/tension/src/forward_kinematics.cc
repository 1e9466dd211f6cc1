#include "hx/tension/forward_kinematics.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace hx::tension {
namespace {

using Matrix7d = Eigen::Matrix<double, 7, 7>;
using Vector7d = Eigen::Matrix<double, 7, 1>;

// Residuals r_i = |A_i - P_i| - l_i and their Jacobian w.r.t. q. Returns the
// sum of squared residuals, or NaN when a string length is zero (the
// attachment point sits on its anchor: derivative undefined).
double evaluate(const Geometry& geometry, const EffectorPose& pose, const StringArray& measured,
                StringArray& residual, LengthJacobian& jacobian) {
  const Eigen::Matrix3d world_from_effector = pose.orientation.toRotationMatrix();
  double cost = 0.0;
  for (int i = 0; i < kStringCount; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const Eigen::Vector3d radial = world_from_effector * attachment_direction_in_effector(i);
    const Eigen::Vector3d lever = pose.grasp_radius_m * radial;
    const Eigen::Vector3d to_anchor = geometry.frame_anchor[s] - (pose.position_m + lever);
    const double length = to_anchor.norm();
    if (!(length > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::Vector3d u = to_anchor / length;
    residual[s] = length - measured[s];
    cost += residual[s] * residual[s];
    jacobian.block<1, 3>(i, 0) = -u.transpose();
    jacobian.block<1, 3>(i, 3) = -lever.cross(u).transpose();
    jacobian(i, 6) = -u.dot(radial);
  }
  return cost;
}

EffectorPose apply_step(const EffectorPose& pose, const Vector7d& step) {
  EffectorPose next;
  next.position_m = pose.position_m + step.head<3>();
  const Eigen::Vector3d rotation = step.segment<3>(3);
  const double angle = rotation.norm();
  const Eigen::Quaterniond increment =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation / angle))
                  : Eigen::Quaterniond::Identity();
  next.orientation = (increment * pose.orientation).normalized();
  next.grasp_radius_m = pose.grasp_radius_m + step(6);
  return next;
}

}  // namespace

const char* to_string(ForwardKinematicsStatus status) {
  switch (status) {
    case ForwardKinematicsStatus::kConverged: return "converged";
    case ForwardKinematicsStatus::kMaxIterations: return "max_iterations";
    case ForwardKinematicsStatus::kSingular: return "singular";
    case ForwardKinematicsStatus::kUnreachable: return "unreachable";
    case ForwardKinematicsStatus::kNonFiniteInput: return "non_finite_input";
  }
  return "unknown";
}

ForwardKinematicsModel make_forward_kinematics_model(const Geometry& geometry,
                                                     const ForwardKinematicsOptions& options) {
  ForwardKinematicsModel model;
  model.geometry = geometry;
  model.options = options;
  model.cold_start.position_m = Eigen::Vector3d::Zero();
  model.cold_start.orientation = Eigen::Quaterniond::Identity();
  model.cold_start.grasp_radius_m = 0.5 * (geometry.grasp_radius_min_m + geometry.grasp_radius_max_m);

  // Sphere equations |A_i|^2 - 2 A_i . P + |P|^2 = rho_i^2, minus their mean:
  // -2 (A_i - A_mean) . P = rho_i^2 - mean(rho^2) - (|A_i|^2 - mean |A|^2).
  Eigen::Vector3d anchor_mean = Eigen::Vector3d::Zero();
  for (const auto& a : geometry.frame_anchor) anchor_mean += a / kStringCount;
  Eigen::Matrix<double, kStringCount, 3> system;
  for (int i = 0; i < kStringCount; ++i) {
    const auto s = static_cast<std::size_t>(i);
    system.row(i) = -2.0 * (geometry.frame_anchor[s] - anchor_mean).transpose();
    model.anchor_norm_sq[s] = geometry.frame_anchor[s].squaredNorm();
  }
  model.trilateration = (system.transpose() * system).ldlt().solve(system.transpose());
  const StringArray reference_lengths = string_lengths(geometry, model.cold_start);
  for (int i = 0; i < kStringCount; ++i) {
    const auto s = static_cast<std::size_t>(i);
    model.centre_offset_m[s] = geometry.frame_anchor[s].norm() - reference_lengths[s];
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = 0; sign < 2; ++sign) {
      model.cold_start_orientations[static_cast<std::size_t>(2 * axis + sign)] = Eigen::Quaterniond(
          Eigen::AngleAxisd(sign == 0 ? 0.6 : -0.6, Eigen::Vector3d::Unit(axis)));
    }
  }
  return model;
}

void reset_warm_start(ForwardKinematicsData& data) { data.has_warm_start = false; }

void set_warm_start(ForwardKinematicsData& data, const EffectorPose& pose) {
  data.warm_start = pose;
  data.warm_start.orientation.normalize();
  data.has_warm_start = true;
}

namespace {

// One damped Gauss-Newton solve from `start` (no warm-start bookkeeping).
ForwardKinematicsResult solve_from(const ForwardKinematicsModel& model, ForwardKinematicsData& data,
                                   const StringArray& measured_lengths_m, const EffectorPose& start) {
  const Geometry& geometry = model.geometry;
  const ForwardKinematicsOptions& options = model.options;
  ForwardKinematicsResult result;
  EffectorPose pose = start;
  double cost = evaluate(geometry, pose, measured_lengths_m, data.residual_m, data.jacobian);

  // Levenberg-Marquardt with Marquardt's diagonal scaling. Damping starts
  // small (warm starts are close: the first steps are Gauss-Newton steps).
  double damping = 1e-6;
  bool step_converged = false;
  int iteration = 0;
  StringArray candidate_residual{};
  LengthJacobian candidate_jacobian;
  Matrix7d normal;
  Vector7d gradient;
  while (iteration < options.max_iterations && std::isfinite(cost)) {
    ++iteration;
    normal.noalias() = data.jacobian.transpose() * data.jacobian;
    const Eigen::Map<const Eigen::Matrix<double, kStringCount, 1>> residual(data.residual_m.data());
    gradient.noalias() = data.jacobian.transpose() * residual;
    Matrix7d damped = normal;
    damped.diagonal() += damping * (normal.diagonal().array() + 1e-12).matrix();
    const Eigen::LDLT<Matrix7d> ldlt(damped);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) break;
    const Vector7d step = -ldlt.solve(gradient);
    if (!step.allFinite()) break;
    const double step_size = step.cwiseAbs().maxCoeff();

    const EffectorPose candidate = apply_step(pose, step);
    const double candidate_cost =
        evaluate(geometry, candidate, measured_lengths_m, candidate_residual, candidate_jacobian);
    if (std::isfinite(candidate_cost) && candidate_cost <= cost) {
      pose = candidate;
      cost = candidate_cost;
      data.residual_m = candidate_residual;
      data.jacobian = candidate_jacobian;
      damping = std::max(damping * 0.1, 1e-12);
    } else {
      damping *= 10.0;
      if (damping > 1e12) {
        // No descent possible even along the gradient: a (numerical) minimum.
        step_converged = step_size < 1e3 * options.step_tolerance;
        break;
      }
    }
    if (step_size < options.step_tolerance) {
      step_converged = true;
      break;
    }
  }

  result.iterations = iteration;
  result.pose = pose;
  result.rms_residual_m = std::sqrt(cost / kStringCount);
  if (!std::isfinite(cost)) {
    result.status = ForwardKinematicsStatus::kSingular;
  } else if (!step_converged) {
    // Distinguish a rank-deficient configuration from slow convergence.
    normal.noalias() = data.jacobian.transpose() * data.jacobian;
    const Eigen::LDLT<Matrix7d> ldlt(normal);
    result.status = ldlt.rcond() < 1e-12 ? ForwardKinematicsStatus::kSingular
                                        : ForwardKinematicsStatus::kMaxIterations;
  } else {
    normal.noalias() = data.jacobian.transpose() * data.jacobian;
    const Eigen::LDLT<Matrix7d> ldlt(normal);
    const bool inside = std::abs(pose.position_m.x()) < geometry.half_width_x_m &&
                        std::abs(pose.position_m.y()) < geometry.half_width_y_m &&
                        std::abs(pose.position_m.z()) < geometry.half_width_z_m;
    if (ldlt.rcond() < 1e-12) {
      result.status = ForwardKinematicsStatus::kSingular;
    } else if (result.rms_residual_m > options.max_rms_residual_m || !(pose.grasp_radius_m > 0.0) ||
               !inside) {
      result.status = ForwardKinematicsStatus::kUnreachable;
    } else {
      result.status = ForwardKinematicsStatus::kConverged;
    }
  }

  return result;
}

EffectorPose trilaterated_start(const ForwardKinematicsModel& model, const StringArray& measured) {
  Eigen::Matrix<double, kStringCount, 1> rhs;
  double mean = 0.0;
  for (int i = 0; i < kStringCount; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const double rho = measured[s] + model.centre_offset_m[s];
    rhs(i) = rho * rho - model.anchor_norm_sq[s];
    mean += rhs(i) / kStringCount;
  }
  rhs.array() -= mean;
  EffectorPose start = model.cold_start;
  start.position_m = model.trilateration * rhs;
  const Eigen::Vector3d half(model.geometry.half_width_x_m, model.geometry.half_width_y_m,
                             model.geometry.half_width_z_m);
  start.position_m = start.position_m.cwiseMax(-0.9 * half).cwiseMin(0.9 * half);
  return start;
}

}  // namespace

ForwardKinematicsResult solve_forward_kinematics(const ForwardKinematicsModel& model,
                                                 ForwardKinematicsData& data,
                                                 const StringArray& measured_lengths_m) {
  ForwardKinematicsResult result;
  result.pose = data.has_warm_start ? data.warm_start : model.cold_start;
  bool any_negative = false;
  for (double length : measured_lengths_m) {
    if (!std::isfinite(length)) {
      result.status = ForwardKinematicsStatus::kNonFiniteInput;
      result.rms_residual_m = std::numeric_limits<double>::quiet_NaN();
      return result;
    }
    any_negative = any_negative || length < 0.0;
  }
  if (any_negative) {
    result.status = ForwardKinematicsStatus::kUnreachable;
    result.rms_residual_m = std::numeric_limits<double>::quiet_NaN();
    return result;
  }

  int iterations = 0;
  bool converged = false;
  if (data.has_warm_start) {
    result = solve_from(model, data, measured_lengths_m, data.warm_start);
    iterations = result.iterations;
    converged = result.status == ForwardKinematicsStatus::kConverged;
  }
  if (!converged) {
    // Cold start: trilaterated centre, identity, then the orientation seeds.
    EffectorPose start = trilaterated_start(model, measured_lengths_m);
    for (int seed = -1; seed < ForwardKinematicsModel::kColdStartOrientations && !converged; ++seed) {
      if (seed >= 0) start.orientation = model.cold_start_orientations[static_cast<std::size_t>(seed)];
      const ForwardKinematicsResult attempt = solve_from(model, data, measured_lengths_m, start);
      iterations += attempt.iterations;
      // Keep the first attempt's diagnosis unless a later one converges.
      if (seed == -1 || attempt.status == ForwardKinematicsStatus::kConverged) {
        if (!data.has_warm_start || attempt.status == ForwardKinematicsStatus::kConverged) result = attempt;
      }
      converged = attempt.status == ForwardKinematicsStatus::kConverged;
    }
  }
  result.iterations = iterations;

  if (converged) {
    data.warm_start = result.pose;
    data.has_warm_start = true;
  } else if (data.has_warm_start) {
    result.pose = data.warm_start;
  }
  return result;
}

}  // namespace hx::tension
