// hx_tension_solver — pose from string lengths and optimal tensions, driven
// by the cable states (it owns no clock).
//
// Reads                                        Writes
//   hx/cable/{platform}/state           control_fast 1 kHz  hx/cable/{platform}/effector  per state (echoes cable_state_seq)
//   hx/cable/{platform}/wrench_request  control_fast 1 kHz  hx/cable/{platform}/command   per state (echoes cable_state_seq)
//                                                hx/diagnostics/status 1 Hz
//
// State k arrives → forward kinematics → hx/cable/{platform}/effector for k. The
// environment (the scene service or the demo environment) answers that
// effector with a wrench request echoing its seq; the command for state k
// is solved for that wrench as soon as it arrives ("fresh"). If it has not
// arrived within --wrench-budget-us of state k, the command is solved for
// the newest wrench there is and the answer is counted stale (wrench_stale).
// Without a live environment (no request for --wrench-timeout-ms) the
// command is solved at once for zero wrench: free space. The budget (500 us
// by default) leaves the rest of the gateway's 1 ms cycle for the command's
// own hop, so that state k is answered before cycle k + 1.
// Logic: hx/tension/platform_solver.h; request validation: wrench_request.h.
#include <spdlog/spdlog.h>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/msg_eigen.h"
#include "hx/tension/platform_solver.h"
#include "tension_messages.h"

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

class TensionSolver final : public hx::Component {
 public:
  struct Options {
    std::string platform_file = hx::default_config_path("cable/platform.yaml");
    double wrench_timeout_ms = 20.0;
    double wrench_budget_us = 500.0;
    double velocity_filter_hz = 50.0;
    bool continuity = false;
    double continuity_slack_n = 0.0;
  };
  struct Config {
    ht::PlatformSolverModel model;
    int64_t wrench_timeout_ns;
    int64_t wrench_budget_ns;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--platform-config", o.platform_file, "Platform geometry and limits (YAML)")->capture_default_str();
    app.add_option("--wrench-timeout-ms", o.wrench_timeout_ms,
                   "Free space (zero wrench) when no request arrived for this long")
        ->capture_default_str()
        ->range(1.0, 10000.0);
    app.add_option("--wrench-budget-us", o.wrench_budget_us,
                   "How long a state waits for the wrench answering it before the newest one is used (stale)")
        ->capture_default_str()
        ->range(0.0, 100000.0);
    app.add_option("--velocity-filter-hz", o.velocity_filter_hz, "Low-pass cut-off of the effector velocity estimate")
        ->capture_default_str()
        ->range(1.0, 500.0);
    app.add_flag("--continuity", o.continuity,
                 "Keep tensions continuous where the optimal vertex changes (docs/tension.md)");
    app.add_option("--continuity-slack-n", o.continuity_slack_n,
                   "With --continuity: peak tension given up for smoother tensions (0: the exact optimum)")
        ->capture_default_str()
        ->range(0.0, 100.0);
  }
  static Config configure(const Options& o, hx::NodeOptions&) {
    ht::PlatformSolverOptions options;
    options.velocity_filter_hz = o.velocity_filter_hz;
    options.continuity = o.continuity;
    options.continuity_slack_n = o.continuity_slack_n;
    return Config{ht::make_platform_solver_model(ht::load_geometry_file(o.platform_file), options),
                  static_cast<int64_t>(o.wrench_timeout_ms * 1e6), static_cast<int64_t>(o.wrench_budget_us * 1e3)};
  }

  TensionSolver(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        model_(config.model),
        budget_ns_(config.wrench_budget_ns),
        effector_out_(output(hx::topics::kCableEffector)),
        command_out_(output(hx::topics::kCableCommand)),
        budget_(timer([this](int64_t) { answer(false); })),
        state_watchdog_(watchdog("state", 20'000'000, [this](int64_t) { this->node().set_state(hx::NodeState::kDegraded); })),
        wrench_watchdog_(watchdog("wrench", config.wrench_timeout_ns, [this](int64_t) {
          request_ = ht::WrenchRequest{};  // no haptic request: free space
          environment_live_ = false;
        })),
        work_(node.histogram("cycle_work")),
        solve_(node.histogram("solve_work")),
        wrench_wait_(node.histogram("wrench_wait")),
        fk_failures_(node.counter("fk_failures")),
        infeasible_(node.counter("infeasible")),
        residual_(node.gauge("fk_residual_um")),
        remote_stops_(node.counter("grasp_stop_remote_cycles")),
        rejected_(node.counter("wrench_requests_rejected")),
        stale_(node.counter("wrench_stale")) {
    hx::InputOptions trigger;
    trigger.counts_as_cycle = true;
    input(hx::topics::kCableState, [this](const hx::CableState& s, const hx::Received& r) { on_state(s, r); }, trigger);
    input(hx::topics::kWrenchRequest, [this](const hx::WrenchRequest& w, const hx::Received& r) { on_wrench(w, r); });
    spdlog::info("{}: answers each cable state; waits up to {} us for the wrench answering it", name(),
                 budget_ns_ / 1000);
  }

 private:
  void on_state(const hx::CableState& state, const hx::Received& received) {
    const bool was_silent = state_watchdog_.expired();
    state_watchdog_.feed(received.receive_ns);
    if (was_silent) node().set_state(hx::NodeState::kRunning);
    if (pending_.waiting) {  // a budget longer than the gateway's period: the older state is not answered
      pending_.waiting = false;
      budget_.cancel();
      stale_.increment();
    }
    ht::StringArray lengths;
    for (int i = 0; i < ht::kStringCount; ++i) lengths[i] = state.length_m()[i];
    const ht::EffectorEstimate& e = ht::estimate_effector(model_, data_, lengths, state.header().stamp_ns());
    fk_failures_.set(data_.kinematics_failures);
    residual_.set(e.rms_residual_m * 1e6);
    if (!e.valid) return;  // no pose yet: nothing to command (the gateway holds Tmin)
    pending_ = Pending{true, state.header().seq(), state.header().stamp_ns(), effector_out_.last_seq() + 1,
                       received.receive_ns, received.sample};
    // Free space: nothing to wait for, so the command goes first (the
    // gateway is waiting for it), the estimates after.
    const bool wait_for_wrench = environment_live_ && budget_ns_ > 0;
    if (!wait_for_wrench) answer(false);
    effector_.cable_state_seq(state.header().seq());
    hx::to_msg(e.pose.position_m, e.pose.orientation, effector_.platform_from_effector());
    effector_.grasp_radius_m(e.pose.grasp_radius_m);
    hx::to_msg(e.linear_velocity_mps, effector_.linear_velocity());
    hx::to_msg(e.angular_velocity_rad_s, effector_.angular_velocity());
    effector_.grasp_radius_rate(e.grasp_radius_rate_mps);
    effector_.status(to_idl(e.status));
    effector_.residual_m(e.rms_residual_m);
    if (wait_for_wrench) budget_.arm(received.receive_ns + budget_ns_);
    effector_out_.write(effector_, state.header().stamp_ns());
  }

  void on_wrench(const hx::WrenchRequest& message, const hx::Received& received) {
    ht::from_message(message, received_request_);
    if (!ht::check_wrench_request(received_request_, model_.request_limits, request_).accepted) {
      rejected_.increment();
      return;
    }
    wrench_watchdog_.feed(received.receive_ns);
    environment_live_ = true;
    request_seq_ = message.header().seq();
    if (pending_.waiting && message.effector_seq() == pending_.effector_seq) {
      wrench_wait_.record(received.receive_ns - pending_.receive_ns);
      answer(true);
    }
  }

  void answer(bool fresh) {
    if (!pending_.waiting) return;
    pending_.waiting = false;
    budget_.cancel();
    const int64_t start = hx::monotonic_ns();
    if (!fresh && environment_live_) stale_.increment();
    ht::to_message(ht::solve_tensions(model_, data_, request_), command_);
    solve_.record(hx::monotonic_ns() - start);  // the rest of cycle_work is the command's write
    command_.cable_state_seq(pending_.state_seq);
    command_.cable_state_stamp_ns(pending_.state_stamp_ns);
    command_.wrench_seq(environment_live_ ? request_seq_ : 0);
    command_.wrench_fresh(fresh);
    command_out_.write_answering(command_, pending_.state_sample);
    work_.record(hx::monotonic_ns() - start);
    infeasible_.set(data_.infeasible);
    remote_stops_.set(data_.remote_grasp_stops);
  }

  /// The state waiting for its wrench.
  struct Pending {
    bool waiting = false;
    uint64_t state_seq = 0;
    int64_t state_stamp_ns = 0;
    uint64_t effector_seq = 0;
    int64_t receive_ns = 0;
    eprosima::fastrtps::rtps::SampleIdentity state_sample;  // the command names it: one gateway takes it
  };

  const ht::PlatformSolverModel model_;
  ht::PlatformSolverData data_;
  const int64_t budget_ns_;
  hx::Output<hx::EffectorStatePubSubType>& effector_out_;
  hx::Output<hx::CableCommandPubSubType>& command_out_;
  hx::Timer& budget_;
  hx::Watchdog& state_watchdog_;
  hx::Watchdog& wrench_watchdog_;
  hx::DurationHistogram& work_;   // a command: solved, written
  hx::DurationHistogram& solve_;  // of it, the tension distribution alone
  hx::DurationHistogram& wrench_wait_;
  hx::Counter& fk_failures_;
  hx::Counter& infeasible_;
  hx::Gauge& residual_;
  hx::Counter& remote_stops_;
  hx::Counter& rejected_;
  hx::Counter& stale_;
  bool environment_live_ = false;
  Pending pending_;
  ht::WrenchRequest received_request_, request_;
  uint64_t request_seq_ = 0;
  hx::EffectorState effector_;
  hx::CableCommand command_;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<TensionSolver>(
      argc, argv,
      {"tension_solver",
       "hx_tension_solver: forward kinematics and optimal tension distribution of the 8-string platform.\n"
       "Answers every hx/cable/{platform}/state with hx/cable/{platform}/effector and, once the environment's wrench for that\n"
       "state arrives (or --wrench-budget-us passes), hx/cable/{platform}/command.",
       0.0, hx::kControlPriority, "", hx::kServesPlatform});
}
