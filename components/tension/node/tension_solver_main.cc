// hx_tension_solver — pose from string lengths and optimal tensions, 1 kHz.
//
// Reads                                         Writes
//   hx/cable/state           control_fast 1 kHz   hx/cable/effector  control_fast 1 kHz
//   hx/cable/wrench_request  control_fast 1 kHz   hx/hand/pose       control_fast 1 kHz
//                                                 hx/cable/command   control_fast 1 kHz
//                                                 hx/diagnostics/status 1 Hz
//
// Each cycle: forward kinematics (warm started) of the newest lengths →
// effector state; the newest wrench request (zero when none arrived within
// wrench_timeout_ms) → structure matrix (7×8 with the grasp row unless the
// request disables it) → min-max optimal tensions → cable command. Nothing
// is allocated in the loop.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "tension_messages.h"
#include "hx/cablePubSubTypes.h"
#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/loop.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/handPubSubTypes.h"
#include "hx/tension/forward_kinematics.h"
#include "hx/tension/grasp_stop.h"
#include "hx/tension/structure_matrix.h"
#include "hx/tension/tension_distribution.h"
#include "hx/tension/wrench_request.h"

#ifndef HX_CONFIG_DIR
#define HX_CONFIG_DIR "config"
#endif

namespace {

namespace ht = hx::tension;

uint8_t to_idl(ht::ForwardKinematicsStatus s) {
  switch (s) {
    case ht::ForwardKinematicsStatus::kConverged: return hx::KINEMATICS_OK;
    case ht::ForwardKinematicsStatus::kMaxIterations: return hx::KINEMATICS_NOT_CONVERGED;
    case ht::ForwardKinematicsStatus::kSingular: return hx::KINEMATICS_SINGULAR;
    case ht::ForwardKinematicsStatus::kUnreachable: return hx::KINEMATICS_UNREACHABLE;
    case ht::ForwardKinematicsStatus::kNonFiniteInput: return hx::KINEMATICS_BAD_INPUT;
  }
  return hx::KINEMATICS_BAD_INPUT;
}

void to_pose(const ht::EffectorPose& in, hx::Pose& out) { hx::to_msg(in.position_m, in.orientation, out); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hx_tension_solver: forward kinematics and optimal tension distribution of the 8-string platform"};
  hx::NodeOptions node_options;
  node_options.name = "tension_solver";
  node_options.rate_hz = 1000.0;
  hx::add_node_options(app, node_options);
  std::string platform_file = std::string(HX_CONFIG_DIR) + "/cable/platform.yaml";
  double wrench_timeout_ms = 20.0;
  double velocity_filter_hz = 50.0;
  bool continuity = false;
  app.add_option("--platform", platform_file, "Platform geometry and limits (YAML)")->capture_default_str();
  app.add_option("--wrench-timeout-ms", wrench_timeout_ms, "Zero wrench when no request arrived for this long")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option("--velocity-filter-hz", velocity_filter_hz, "Low-pass cut-off of the effector velocity estimate")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 500.0));
  app.add_flag("--continuity", continuity, "Keep tensions continuous where the optimal vertex changes (docs/tension.md)");
  CLI11_PARSE(app, argc, argv);

  hx::run_node_main("hx_tension_solver", [&]() -> int {
    const ht::Geometry geometry = ht::load_geometry_file(platform_file);
    const ht::ForwardKinematicsModel fk_model = ht::make_forward_kinematics_model(geometry);
    ht::TensionDistributionOptions td_options;
    td_options.continuity = continuity;
    const ht::TensionDistributionModel td_model = ht::make_tension_distribution_model(geometry, td_options);
    ht::ForwardKinematicsData fk_data;
    ht::TensionDistributionData td_data;

    hx::NodeRuntime node(node_options);
    hx::Participant& p = node.participant();
    hx::Reader<hx::CableStatePubSubType> state_in(p, "hx/cable/state", "control_fast", nullptr, node.input_deadline_sink());
    hx::Reader<hx::WrenchRequestPubSubType> wrench_in(p, "hx/cable/wrench_request", "control_fast");
    hx::Writer<hx::EffectorStatePubSubType> effector_out(p, "hx/cable/effector", "control_fast", node.name());
    hx::Writer<hx::HandPosePubSubType> pose_out(p, "hx/hand/pose", "control_fast", node.name());
    hx::Writer<hx::CableCommandPubSubType> command_out(p, "hx/cable/command", "control_fast", node.name());
    hx::DurationHistogram& compute_time = node.histogram("cycle_work");
    std::atomic<double>& fk_failures_metric = node.metric("fk_failures");
    std::atomic<double>& infeasible_metric = node.metric("infeasible");
    std::atomic<double>& residual_metric = node.metric("fk_residual_um");
    std::atomic<double>& stop_fallbacks_metric = node.metric("grasp_stop_remote_cycles");

    hx::CableState state;
    hx::WrenchRequest wrench_request;
    hx::EffectorState effector;
    hx::HandPose hand_pose;
    hx::CableCommand command;
    ht::StringArray lengths{};
    ht::WrenchRequest request;  // the newest accepted request (zero: free space)
    ht::WrenchRequest received;
    const ht::WrenchRequestLimits request_limits = ht::wrench_request_limits(geometry);
    std::atomic<double>& rejected_metric = node.metric("wrench_requests_rejected");
    uint64_t requests_rejected = 0;
    bool have_state = false;
    bool have_pose = false;
    ht::EffectorPose previous_pose;
    int64_t previous_pose_ns = 0;
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), angular_velocity = Eigen::Vector3d::Zero();
    double radius_rate = 0.0;
    int64_t last_wrench_ns = 0;
    uint64_t fk_failures = 0, infeasible = 0, stop_fallbacks = 0;
    ht::GraspStopData stop_data;
    const int64_t wrench_timeout_ns = static_cast<int64_t>(wrench_timeout_ms * 1e6);

    node.set_state(hx::NodeState::kRunning);
    hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
    while (loop.wait_next(node.stop_flag())) {
      const int64_t now = hx::monotonic_ns();
      const bool new_state = state_in.take_latest(state);
      have_state = have_state || new_state;
      if (!have_state) continue;
      const int64_t start = hx::monotonic_ns();
      if (new_state) {
        for (int i = 0; i < ht::kStringCount; ++i) lengths[i] = state.length_m()[i];
        const ht::ForwardKinematicsResult fk = ht::solve_forward_kinematics(fk_model, fk_data, lengths);
        const bool ok = fk.status == ht::ForwardKinematicsStatus::kConverged;
        if (ok) {
          if (have_pose && now > previous_pose_ns) {
            // First-order low-pass of the finite differences.
            const double dt = (now - previous_pose_ns) * 1e-9;
            const double alpha = 1.0 - std::exp(-2.0 * M_PI * velocity_filter_hz * dt);
            velocity += alpha * ((fk.pose.position_m - previous_pose.position_m) / dt - velocity);
            const Eigen::AngleAxisd delta(fk.pose.orientation * previous_pose.orientation.conjugate());
            angular_velocity += alpha * (delta.axis() * delta.angle() / dt - angular_velocity);
            radius_rate += alpha * ((fk.pose.grasp_radius_m - previous_pose.grasp_radius_m) / dt - radius_rate);
          }
          previous_pose = fk.pose;
          previous_pose_ns = now;
          have_pose = true;
        } else {
          fk_failures_metric.store(static_cast<double>(++fk_failures));
        }
        effector.cable_state_seq(state.header().seq());
        to_pose(ok ? fk.pose : previous_pose, effector.world_from_effector());
        effector.grasp_radius_m(ok ? fk.pose.grasp_radius_m : previous_pose.grasp_radius_m);
        hx::to_msg(velocity, effector.linear_velocity());
        hx::to_msg(angular_velocity, effector.angular_velocity());
        effector.grasp_radius_rate(radius_rate);
        effector.status(to_idl(fk.status));
        effector.residual_m(fk.rms_residual_m);
        residual_metric.store(fk.rms_residual_m * 1e6);
        effector_out.write(effector, state.header().stamp_ns());
        hand_pose.world_from_palm() = effector.world_from_effector();
        hand_pose.valid(ok);
        pose_out.write(hand_pose, state.header().stamp_ns());
      }
      if (wrench_in.take_latest(wrench_request)) {
        ht::from_message(wrench_request, received);
        if (ht::check_wrench_request(received, request_limits, request).accepted) {
          command.wrench_seq(wrench_request.header().seq());
          last_wrench_ns = now;
        } else {
          rejected_metric.store(static_cast<double>(++requests_rejected));
        }
      }
      if (now - last_wrench_ns > wrench_timeout_ns) request = ht::WrenchRequest{};  // no haptic request: free space
      if (!have_pose) continue;
      // Grasp stop: the gateway renders it from the local model of the grasp
      // DOF at this pose. Where no tension pattern opens the hand without a
      // net wrench (near the frame), it is rendered here instead, as a grasp
      // force over the DDS loop, with the stiffness that loop holds stably.
      const ht::GraspStopParams& stop = request.grasp_stop;
      const ht::StructureMatrix7 k7 = ht::structure_matrix_with_grasp(geometry, previous_pose);
      // This cycle's request: the fallback below changes it for this cycle only.
      ht::Wrench7 wanted = request.wrench;
      bool wanted_grasp = request.grasp_enabled;
      ht::GraspStopTerms stop_terms;
      if (stop.active) {
        stop_terms = ht::grasp_stop_terms(k7, stop_data);
        if (!stop_terms.valid) {
          constexpr double kRemoteStopStiffnessMax = 2000.0;  // N/m, stable over the ~5 ms loop
          const double penetration = stop.radius_m - previous_pose.grasp_radius_m;
          const double g = std::min(stop.stiffness_n_per_m, kRemoteStopStiffnessMax) * penetration -
                           stop.damping_n_s_per_m * radius_rate;
          wanted[6] = penetration > 0.0 ? std::clamp(g, 0.0, stop.force_limit_n) : 0.0;
          wanted_grasp = true;
          stop_fallbacks_metric.store(static_cast<double>(++stop_fallbacks));
        }
      }
      // Taut strings always pull the attachment points outward (the grasp
      // row of K is positive, docs/tension.md): a grasp force is requested
      // with the 7x8 matrix only when the environment asks for one; else the
      // grasp DOF is left to the min-max optimum of the 6x8 problem.
      ht::TensionResult result;
      const bool use_grasp_row = wanted_grasp && wanted[6] > 0.0;
      if (use_grasp_row) result = ht::distribute_tension(td_model, td_data, k7, wanted);
      if (!use_grasp_row || result.status == ht::TensionStatus::kNoTautSolution) {
        const ht::StructureMatrix6 k6 = k7.topRows<6>();
        result = ht::distribute_tension(td_model, td_data, k6, wanted.head<6>());
      }
      const ht::StringArray reference_lengths = ht::string_lengths(geometry, previous_pose);
      for (int i = 0; i < ht::kStringCount; ++i) {
        command.tension_n()[i] = result.tension_n[i];
        command.length_m()[i] = reference_lengths[i];
      }
      command.mode(hx::CABLE_HYBRID);
      hx::CableGraspStop& stop_out = command.grasp_stop();
      stop_out.active(stop.active && stop_terms.valid);
      stop_out.radius_m(stop.radius_m);
      stop_out.stiffness_n_per_m(stop.stiffness_n_per_m);
      stop_out.damping_n_s_per_m(stop.damping_n_s_per_m);
      stop_out.integral_n_per_m_s(stop.integral_n_per_m_s);
      stop_out.force_limit_n(stop.force_limit_n);
      command.grasp_reference_radius_m(previous_pose.grasp_radius_m);
      for (int i = 0; i < ht::kStringCount; ++i) {
        command.grasp_radius_per_length()[i] = stop_terms.radius_per_length[i];
        command.grasp_tension_per_n()[i] = stop_terms.tension_per_grasp_n[i];
      }
      command.feasible(result.status == ht::TensionStatus::kOptimal);
      command.wrench_scale(result.wrench_scale);
      if (result.status != ht::TensionStatus::kOptimal) infeasible_metric.store(static_cast<double>(++infeasible));
      command_out.write(command);
      compute_time.record(hx::monotonic_ns() - start);
    }
    return 0;
  });
}
