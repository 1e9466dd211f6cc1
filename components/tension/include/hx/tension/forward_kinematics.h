// Forward kinematics of the 8-string platform: effector pose and grasp
// radius from the eight measured string lengths (paper sec. 2.1).
//
// Formulation. The paper solves 9 unknowns (P, P1,2, P3,4) from the eight
// length equations |A_i P_i| = l_i (eq. 1) plus the orthogonality of the two
// diagonals (eq. 2). Those 9 unknowns describe a rhombus, not a square: eq. 2
// does not force |P1,2 - P| = |P3,4 - P|, so the paper's square system has
// one spurious degree of freedom and no redundancy to detect a bad length.
// Here the unknowns are the 7 physical coordinates
//   q = (position P [3], rotation [3], grasp radius r [1])
// with the rotation kept as a unit quaternion and updated by a world-side
// rotation vector increment (R <- exp([dtheta]x) R), so there is no
// singularity of an angle parameterisation and no normalisation constraint.
// The 8 length equations are then over-determined by one and solved in the
// least-squares sense by damped Gauss-Newton (Levenberg-Marquardt):
//   minimise  sum_i (|A_i - P_i(q)| - l_i)^2
// with the analytic Jacobian dl/dq = -K7^T (see structure_matrix.h). The one
// redundant equation averages measurement noise and its residual detects
// lengths that no pose fits (broken / slipped string, bad homing).
//
// Real-time use: the Data keeps the last converged pose as the warm start;
// everything is fixed-size Eigen, nothing allocates. Iterations are bounded by
// options.max_iterations. The result always carries a status; on failure the
// returned pose is the last converged one (the warm start is not corrupted).
#pragma once

#include <Eigen/Core>

#include "hx/tension/geometry.h"
#include "hx/tension/structure_matrix.h"

namespace hx::tension {

enum class ForwardKinematicsStatus {
  kConverged,       // step below tolerance and RMS residual below max_rms_residual_m
  kMaxIterations,   // bounded iterations exhausted before the step converged
  kSingular,        // normal equations rank deficient (degenerate configuration)
  kUnreachable,     // converged but no pose fits the lengths (residual too large,
                    // negative lengths, radius <= 0, or centre outside the frame)
  kNonFiniteInput,  // a length is NaN or infinite
};
const char* to_string(ForwardKinematicsStatus status);

struct ForwardKinematicsOptions {
  int max_iterations = 30;
  /// Converged when the update's largest component (m or rad) is below this.
  double step_tolerance = 1e-11;
  /// Lengths whose least-squares fit leaves a larger RMS residual are
  /// reported kUnreachable. Encoder quantisation (62.8 um) gives ~20 um.
  double max_rms_residual_m = 5e-4;
};

/// Immutable part: geometry, options and the cold-start data.
///
/// Cold start (no warm start, or the warm-started solve failed): the centre
/// is first estimated by linear least-squares trilateration of the eight
/// spheres |A_i - P| = l_i + r_mid (u_i . e_i at the reference pose), then
/// the solve is run from that centre with the identity orientation and, if
/// it does not converge, from each of `cold_start_orientations` in turn; the
/// first converged result is kept. Cold starts happen at start-up or after a
/// fault; their worst-case cost is (1 + kColdStartOrientations) solves.
struct ForwardKinematicsModel {
  static constexpr int kColdStartOrientations = 6;
  Geometry geometry;
  ForwardKinematicsOptions options;
  /// Reference pose: frame centre, identity orientation, mid grasp radius.
  EffectorPose cold_start;
  /// P = trilateration * (rho_i^2 - |A_i|^2 - mean) (pseudoinverse, 3x8).
  Eigen::Matrix<double, 3, kStringCount> trilateration;
  StringArray anchor_norm_sq{};
  /// rho_i - l_i at the reference pose.
  StringArray centre_offset_m{};
  /// Seeds tried after the identity: +-0.6 rad about x, y and z.
  std::array<Eigen::Quaterniond, kColdStartOrientations> cold_start_orientations;
};
ForwardKinematicsModel make_forward_kinematics_model(const Geometry& geometry,
                                                     const ForwardKinematicsOptions& options = {});

/// Mutable workspace, allocated once per solver instance.
struct ForwardKinematicsData {
  bool has_warm_start = false;
  EffectorPose warm_start;  // last converged pose
  // Scratch (kept here so nothing is on the hot path's stack twice).
  StringArray residual_m{};
  LengthJacobian jacobian;
};
/// Forgets the warm start: the next solve starts from model.cold_start.
void reset_warm_start(ForwardKinematicsData& data);
/// Seeds the next solve with a known pose (e.g. the homing pose).
void set_warm_start(ForwardKinematicsData& data, const EffectorPose& pose);

struct ForwardKinematicsResult {
  ForwardKinematicsStatus status = ForwardKinematicsStatus::kNonFiniteInput;
  /// The solution when status == kConverged. Otherwise the last converged
  /// pose (the warm start) if there is one, else the final iterate: do not
  /// use it as a measurement.
  EffectorPose pose;
  double rms_residual_m = 0.0; // sqrt(mean_i (l_i(pose) - measured_i)^2)
  int iterations = 0;
};

/// Pose and grasp radius from measured lengths. Never throws, never allocates.
ForwardKinematicsResult solve_forward_kinematics(const ForwardKinematicsModel& model,
                                                 ForwardKinematicsData& data,
                                                 const StringArray& measured_lengths_m);

}  // namespace hx::tension
