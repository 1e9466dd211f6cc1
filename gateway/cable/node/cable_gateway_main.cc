// hx_cable_gateway — the 8 actuating units of the string platform. A device
// gateway: it owns the platform's clock (cycle_rate_hz, 1 kHz).
//
// Reads                                  Writes
//   hx/cable/{platform}/command  control_fast, 1 kHz  hx/cable/{platform}/state      control_fast, every cycle
//                                          hx/cable/{platform}/sim_truth  control_fast, every cycle (sim driver only)
//                                          hx/diagnostics/status 1 Hz
//
// Each cycle: take the newest command (through the safety guard: every
// field checked, clamped to its range, slew limited, non-finite rejected and
// counted; no command for command_timeout_ms → ramp to Tmin), read the
// units, write the guarded setpoint, publish the state. The driver runs the
// inner hybrid position/force loop (sim: PID on tension + encoder feed-forward).
//
// Loop latency and order: each command names the state it answers
// (cable_state_seq). Which commands are taken (one of the last 64 states,
// none older than one taken), the answer and haptic latencies
// (answer_latency_*, haptic_latency_*), the stale cycles (stale_cycles,
// stale_permille) and the counters' report are the gateway core's
// (hx/core/gateway_core.h), shared with the glove gateway. The command
// handler converts a taken command once, into the pending setpoint; the
// cycle hands that to the guard. commanded_n in the state is what the
// units' inner loops were set to (CableReading::commanded_tensions_n).
//
// gateway.clock: lockstep (sim driver): while commands flow, a cycle first
// waits (up to lockstep_wait_ms) for the command answering the previous
// state; the cycle's time (the guard's timeout and slew, the state's stamp)
// is the simulation's, start + cycles * period. A stalled host pauses the
// simulated platform instead of starving its loop. realtime (the default):
// the wall clock, as a real device.
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>

#include "cable_messages.h"
#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/driver_plugin.h"
#include "hx/cable_gateway/hand_trajectory.h"
#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/gateway_core.h"
#include "hx/core/msg_eigen.h"

namespace {

namespace gw = hx::cable_gateway;

void to_pose(const hx::tension::EffectorPose& in, hx::Pose& out) { hx::to_msg(in.position_m, in.orientation, out); }

class CableGatewayNode final : public hx::Component {
 public:
  struct Options {
    std::string config_file = hx::default_config_path("cable/gateway.yaml");
    std::string mode = "hybrid";
    std::string trajectory_file;
  };
  struct Config {
    gw::GatewayConfig gateway;
    gw::ControlMode mode;
    std::string config_file;
    /// The platform the driver was made on (its context's; lives as long as the node).
    std::shared_ptr<const gw::Platform> platform;
    /// Loaded (built in, or the plugin's), created, not yet configured.
    std::unique_ptr<hx::ContainedDriver<gw::CableDriver>> driver;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_file, "Gateway configuration (YAML)")->capture_default_str();
    app.add_option("--mode", o.mode, "Inner loop: hybrid (the paper's position/force) or position_only")
        ->capture_default_str()
        ->is_member({"hybrid", "position_only"});
    app.add_option("--trajectory", o.trajectory_file,
                   "Sim driver: the simulated hand's trajectory from this YAML file (a sim.hand.trajectory mapping, "
                   "e.g. config/cable/trajectories/reach_book.yaml) instead of the config's")
        ->existing_file();
  }
  /// The file read and the driver loaded (a plugin refused, or one that
  /// cannot be loaded, is a configuration error: exit 2, never restarted).
  static Config configure(const Options& o, hx::NodeOptions& node) {
    Config c{gw::load_gateway_config(o.config_file),
             o.mode == "position_only" ? gw::ControlMode::position_only : gw::ControlMode::hybrid, o.config_file,
             nullptr, nullptr};
    c.platform = std::make_shared<const gw::Platform>(c.gateway.platform);
    gw::CableDriverContext context{c.platform.get(), nullptr};
    if (!o.trajectory_file.empty()) context.sim_trajectory = gw::load_hand_trajectory(hx::load_config(o.trajectory_file));
    c.driver = gw::load_cable_driver(c.gateway.driver, context);
    if (!o.trajectory_file.empty() && !c.driver->simulated())
      throw hx::ConfigError("--trajectory " + o.trajectory_file + ": only a simulated driver has a simulated hand (" +
                            o.config_file + " names driver " + c.driver->label() + ")");
    if (c.gateway.lockstep && !c.driver->simulated())
      throw hx::ConfigError(o.config_file + ": gateway.clock: lockstep needs a simulated driver (a real device does "
                            "not wait); " + c.driver->label() + " is not one");
    node.rate_hz = c.gateway.cycle_rate_hz;
    return c;
  }

  CableGatewayNode(hx::NodeRuntime& node, Config& config)
      : Component(node),
        platform_(config.platform),
        driver_(*config.driver),
        gateway_(std::move(config.driver), config.gateway.safety),
        core_(hx::GatewayFigures::on(node, /*haptic_latency=*/true, /*stale_cycles=*/true)),
        watch_(node, config.gateway.driver_budget, driver_.label()),
        state_out_(output(hx::topics::kCableState)),
        driver_errors_(node.counter("driver_errors")),
        lockstep_(config.gateway.lockstep),
        lockstep_wait_ns_(config.gateway.lockstep_wait_ns),
        period_ns_(node.period_ns()),
        lockstep_waits_expired_(node.counter("lockstep_waits_expired")) {
    const gw::ConfigureResult configured = gateway_.configure_driver(config.gateway.driver_section);
    if (!configured.ok)
      throw hx::ConfigError(config.gateway.driver.where + ": " + driver_.label() + ": configure failed: " +
                            configured.message);
    gateway_.set_mode(config.mode);
    mode_ = config.mode;
    // A simulated device also says what only it knows.
    if (gateway_.driver().ground_truth()) truth_out_ = &output(hx::topics::kCableSimTruth);
    input(hx::topics::kCableCommand, [this](const hx::CableCommand& c, const hx::Received& r) { on_command(c, r); });
    // A device that does not start is a fault (restarted), not a bad file.
    const gw::ConfigureResult activated = gateway_.activate(hx::monotonic_ns());
    applied_counters_ = gateway_.safety_counters();
    if (!activated.ok && watch_.call("activate", hx::DriverStatus::hardware_error, driver_.exceptions())) {
      gateway_.deactivate(hx::monotonic_ns());
      return;
    }
    spdlog::info("{} running: driver {}, {} mode, {} Hz, timeout {} ms, {} clock, driver budget {} us", name(),
                 driver_.label(), config.mode == gw::ControlMode::hybrid ? "hybrid" : "position_only",
                 config.gateway.cycle_rate_hz, config.gateway.safety.command_timeout_ns / 1e6,
                 lockstep_ ? "lockstep (simulation)" : "realtime", watch_.health().budget().cycle_ns / 1000);
  }

  bool periodic() const override { return true; }
  /// Every string to Tmin under tension control before the process exits
  /// (done already when the driver faulted).
  void deactivate() override {
    if (!watch_.faulted()) gateway_.deactivate(hx::monotonic_ns());
  }
  int exit_code() const override { return watch_.exit_code(); }

  void cycle(int64_t wall_now) override {
    if (watch_.faulted()) return;  // stopping
    const int64_t now = device_time(wall_now);
    take_command(now, wall_now);
    const int64_t driver_start_ns = hx::monotonic_ns();
    const gw::CycleResult result = gateway_.cycle(now, reading_);
    const int64_t driver_ns = hx::monotonic_ns() - driver_start_ns;
    if (!result.ok()) driver_errors_.increment();
    if (watch_.cycle(result.read_status, result.write_status, driver_.exceptions(), driver_ns)) {
      gateway_.deactivate(hx::monotonic_ns());  // contained: the safe output at once
      return;
    }
    // realtime: stamped now; lockstep: on the simulation's clock.
    const int64_t stamp_ns = lockstep_ ? realtime_start_ns_ + (now - device_start_ns_) : 0;
    publish_state(now, stamp_ns);
    if (truth_out_) publish_truth(stamp_ns);
    ++cycles_;
  }

 private:
  /// Under the strand: (lockstep) wait for the answer to the previous state,
  /// count the cycle stale when it has none, and hand the pending command to the guard.
  void take_command(int64_t now, int64_t wall_now) {
    std::unique_lock<std::mutex> lock(default_strand().mutex());
    const uint64_t previous = state_out_.last_seq();
    if (lockstep_ && core_.commands_seen() && previous > 0 && !gateway_.safety_counters().timed_out) {
      if (!answered_.wait_for(lock, std::chrono::nanoseconds(lockstep_wait_ns_),
                              [&] { return core_.newest_answered() >= previous; }))
        lockstep_waits_expired_.increment();
    }
    if (pending_full_) gateway_.submit_command(pending_, now);
    pending_full_ = false;
    core_.begin_cycle(wall_now, previous, core_.commands_seen() && !gateway_.safety_counters().timed_out);
  }

  /// What the units did over the period just read, as hx/cable/{platform}/state: the
  /// reading, what their loops were set to, and the guard's mode and
  /// counters as of the setpoint they ran (the previous cycle's).
  void publish_state(int64_t now, int64_t stamp_ns) {
    const gw::SafetyCounters& counters = applied_counters_;
    for (int i = 0; i < gw::kStringCount; ++i) {
      state_.length_m()[i] = reading_.lengths_m[i];
      state_.tension_n()[i] = reading_.tensions_n[i];
      state_.commanded_n()[i] = reading_.commanded_tensions_n[i];
      state_.unit_status()[i] = static_cast<uint8_t>(reading_.unit_status[i]);
    }
    state_.grasp_stop_force_n(reading_.grasp_stop_force_n);
    state_.mode(counters.timed_out ? hx::CABLE_SAFE
                                   : (mode_ == gw::ControlMode::hybrid ? hx::CABLE_HYBRID : hx::CABLE_POSITION_ONLY));
    core_.report(counters, state_);
    // Its publication time, before the write: the answer may arrive before write() returns.
    const uint64_t seq = state_out_.last_seq() + 1;
    const int64_t published_ns = hx::monotonic_ns();
    with(default_strand(), [&] { core_.published(seq, published_ns, now); });
    state_out_.write(state_, stamp_ns);
    applied_counters_ = gateway_.safety_counters();  // what the next state's reading ran under
  }

  /// The cycle's time: the wall clock, or (lockstep) the simulation's,
  /// monotonic from the first cycle on at one period per cycle.
  int64_t device_time(int64_t wall_now) {
    if (!lockstep_) return wall_now;
    if (cycles_ == 0) {
      device_start_ns_ = wall_now;
      realtime_start_ns_ = hx::realtime_ns();
    }
    return device_start_ns_ + static_cast<int64_t>(cycles_) * period_ns_;
  }

  /// In the middleware's thread: a command the gateway core takes becomes
  /// the pending setpoint (the newest wins), its position reference dated by
  /// the state it answers.
  void on_command(const hx::CableCommand& command, const hx::Received& received) {
    const uint64_t answered_before = core_.newest_answered();
    int64_t state_device_ns = 0;
    if (!core_.meant_for_this_device(hx::answers_writer(received, state_out_)) ||
        !core_.accept(command.cable_state_seq(), received.receive_ns, command.wrench_fresh(), &state_device_ns))
      return;
    gw::from_message(command, pending_);
    pending_.reference_stamp_ns = state_device_ns;  // the age of its position reference
    pending_full_ = true;
    if (lockstep_ && core_.newest_answered() > answered_before) answered_.notify_one();  // the cycle may wait for it
  }

  void publish_truth(int64_t stamp_ns) {
    const gw::SimDiagnostics& d = *gateway_.driver().ground_truth();
    truth_.sim_time_s(d.sim_time_s);
    to_pose(d.hand_pose, truth_.platform_from_hand());
    truth_.hand_grasp_radius_m(d.hand_pose.grasp_radius_m);
    hx::to_msg(d.hand_velocity_mps, truth_.hand_velocity());
    to_pose(d.reference.pose, truth_.reference_pose());
    truth_.reference_grasp_radius_m(d.reference.pose.grasp_radius_m);
    hx::to_msg(d.felt.force_n, truth_.felt_force_n());
    hx::to_msg(d.felt.moment_nm, truth_.felt_moment_nm());
    truth_.felt_grasp_force_n(d.felt.grasp_force_n);
    for (int i = 0; i < gw::kStringCount; ++i) truth_.true_tension_n()[i] = d.true_tensions_n[i];
    truth_out_->write(truth_, stamp_ns);
  }

  std::shared_ptr<const gw::Platform> platform_;  // the driver's context: outlives it
  hx::ContainedDriver<gw::CableDriver>& driver_;  // owned by gateway_
  gw::CableGateway gateway_;
  gw::ControlMode mode_ = gw::ControlMode::hybrid;
  hx::GatewayCore core_;  // the strand's
  hx::DriverWatch watch_;  // the cycle's
  hx::Output<hx::CableStatePubSubType>& state_out_;
  hx::Output<hx::CableSimTruthPubSubType>* truth_out_ = nullptr;
  hx::Counter& driver_errors_;
  // The strand's (command input and cycle).
  gw::CableSetpoint pending_;
  bool pending_full_ = false;
  std::condition_variable answered_;  // on_command -> a lockstep cycle waiting for its answer
  // Lockstep.
  const bool lockstep_;
  const int64_t lockstep_wait_ns_;
  const int64_t period_ns_;
  hx::Counter& lockstep_waits_expired_;
  uint64_t cycles_ = 0;
  int64_t device_start_ns_ = 0, realtime_start_ns_ = 0;
  // The cycle's.
  gw::CableReading reading_;
  gw::SafetyCounters applied_counters_;
  hx::CableState state_;
  hx::CableSimTruth truth_;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<CableGatewayNode>(
      argc, argv,
      {"cable_gateway",
       "hx_cable_gateway: the 8 cable units (driver 'sim': physical simulation with a mocap-driven hand).\n"
       "Publishes hx/cable/{platform}/state every cycle and applies hx/cable/{platform}/command through the safety guard.",
       1000.0, hx::kDevicePriority, "", hx::kServesPlatform});
}
