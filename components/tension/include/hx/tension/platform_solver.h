// What the tension solver does with each cable state and each wrench
// request (the node, components/tension/node, only converts samples and
// decides when to answer). Model/Data style, nothing allocates.
//
// Per cable state k (estimate()):
//   forward kinematics of the lengths, warm started → the effector pose and
//   grasp radius; their rates by first-order low-pass finite differences
//   timed by the states' stamps (acquisition times: the same answers when a
//   recording is replayed); on a failed solve the last good pose is kept and
//   the failure counted.
// Per answer (solve()), for the newest accepted wrench request:
//   - the grasp stop: the local linear model of the grasp DOF at the pose
//     (hx/tension/grasp_stop.h) for the gateway's inner loop; where none
//     exists (near the frame) the stop is rendered here instead, as a grasp
//     force with at most remote_stop_stiffness_max_n_per_m (stable over the
//     loop through the processes), and the cycle is counted;
//   - the 7x8 problem (with the grasp row) only when a grasp force is
//     wanted: taut strings always pull the attachment points outward (the
//     grasp row of K is positive, docs/tension.md), so otherwise the grasp
//     DOF is left to the min-max optimum of the 6x8 problem; the 6x8 problem
//     also when the 7x8 one has no taut solution;
//   - the string lengths of the solved pose (position-only control's reference).
#pragma once

#include <cstdint>

#include "hx/tension/forward_kinematics.h"
#include "hx/tension/geometry.h"
#include "hx/tension/grasp_stop.h"
#include "hx/tension/tension_distribution.h"
#include "hx/tension/wrench_request.h"

namespace hx::tension {

struct PlatformSolverOptions {
  double velocity_filter_hz = 50.0;
  bool continuity = false;                          // tension_distribution.h
  double continuity_slack_n = 0.0;                  // with continuity: peak tension given up for smoothness
  double remote_stop_stiffness_max_n_per_m = 2000.0;  // stable through the process loop (docs/tension.md)
};

struct PlatformSolverModel {
  Geometry geometry;
  PlatformSolverOptions options;
  ForwardKinematicsModel kinematics;
  TensionDistributionModel distribution;
  WrenchRequestLimits request_limits;
};
PlatformSolverModel make_platform_solver_model(const Geometry& geometry, const PlatformSolverOptions& options = {});

/// The effector as estimated from one cable state.
struct EffectorEstimate {
  ForwardKinematicsStatus status = ForwardKinematicsStatus::kNonFiniteInput;
  bool valid = false;                 // a pose has been solved (this one or an earlier one)
  EffectorPose pose;                  // this state's pose, or the last good one
  Eigen::Vector3d linear_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();
  double grasp_radius_rate_mps = 0.0;
  double rms_residual_m = 0.0;
};

/// The answer to one cable state.
struct TensionAnswer {
  TensionResult distribution;
  StringArray tension_n{};
  StringArray reference_length_m{};    // the solved pose's string lengths
  GraspStopParams grasp_stop;          // active only when the gateway renders it
  double grasp_reference_radius_m = 0.0;
  GraspStopTerms grasp_terms;
  bool grasp_stop_remote = false;      // rendered here (no local model at this pose)
};

struct PlatformSolverData {
  ForwardKinematicsData kinematics;
  TensionDistributionData distribution;
  GraspStopData grasp;
  EffectorEstimate estimate;
  int64_t previous_stamp_ns = 0;       // of the last good pose
  uint64_t kinematics_failures = 0;
  uint64_t infeasible = 0;             // answers whose wrench was scaled or had no solution
  uint64_t remote_grasp_stops = 0;
};

/// The effector from the lengths of a state acquired at `stamp_ns`.
const EffectorEstimate& estimate_effector(const PlatformSolverModel& model, PlatformSolverData& data,
                                          const StringArray& lengths_m, int64_t stamp_ns);
/// The tensions that render `request` at the current estimate (a valid
/// one: estimate().valid). Never allocates, never throws.
TensionAnswer solve_tensions(const PlatformSolverModel& model, PlatformSolverData& data, const WrenchRequest& request);

}  // namespace hx::tension
