// hx_cable_gateway — the 8 actuating units of the string platform.
//
// Reads                                  Writes
//   hx/cable/command  control_fast, 1 kHz  hx/cable/state      control_fast, 1 kHz
//                                          hx/cable/sim_truth  control_fast, 1 kHz (sim driver only)
//                                          hx/diagnostics/status 1 Hz
//
// Each 1 ms cycle: take the newest command (through the safety guard:
// clamped to [Tmin, Tmax], slew limited, non-finite rejected and counted;
// no command for command_timeout_ms → ramp to Tmin), read the units, write
// the guarded setpoint, publish the state. The driver runs its own inner
// hybrid position/force loop (sim: PID on tension + encoder feed-forward).
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cable_messages.h"
#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/sim_driver.h"
#include "hx/cablePubSubTypes.h"
#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/loop.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"

#ifndef HX_CONFIG_DIR
#define HX_CONFIG_DIR "config"
#endif

namespace {

namespace gw = hx::cable_gateway;

void to_pose(const hx::tension::EffectorPose& in, hx::Pose& out) { hx::to_msg(in.position_m, in.orientation, out); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hx_cable_gateway: the 8 cable units (driver 'sim': physical simulation with a mocap-driven hand)"};
  hx::NodeOptions node_options;
  node_options.name = "cable_gateway";
  node_options.rate_hz = 1000.0;
  hx::add_node_options(app, node_options);
  std::string config_file = std::string(HX_CONFIG_DIR) + "/cable/gateway.yaml";
  std::string mode_name = "hybrid";
  app.add_option("--config", config_file, "Gateway configuration (YAML)")->capture_default_str();
  app.add_option("--mode", mode_name, "Inner loop: hybrid (the paper's position/force) or position_only")
      ->capture_default_str()
      ->check(CLI::IsMember({"hybrid", "position_only"}));
  CLI11_PARSE(app, argc, argv);

  hx::run_node_main("hx_cable_gateway", [&]() -> int {
    const gw::GatewayConfig config = gw::load_gateway_config(config_file);
    node_options.rate_hz = config.cycle_rate_hz;
    std::unique_ptr<gw::CableDriver> driver = gw::make_driver(config.driver_name);
    if (!driver) throw hx::ConfigError(config_file + ": unknown driver '" + config.driver_name + "' (known: sim)");
    hx::NodeRuntime node(node_options);
    gw::CableGateway gateway(std::move(driver), config.safety);
    const gw::ConfigureResult configured = gateway.configure(config.driver_section, config.platform, hx::monotonic_ns());
    if (!configured.ok) throw hx::ConfigError(configured.message);
    auto* sim = dynamic_cast<gw::SimCableDriver*>(&gateway.driver());
    const gw::ControlMode mode = mode_name == "position_only" ? gw::ControlMode::position_only : gw::ControlMode::hybrid;

    hx::Participant& p = node.participant();
    hx::Reader<hx::CableCommandPubSubType> command_in(p, "hx/cable/command", "control_fast", nullptr,
                                                      node.input_deadline_sink());
    hx::Writer<hx::CableStatePubSubType> state_out(p, "hx/cable/state", "control_fast", node.name());
    std::unique_ptr<hx::Writer<hx::CableSimTruthPubSubType>> truth_out;
    if (sim) truth_out = std::make_unique<hx::Writer<hx::CableSimTruthPubSubType>>(p, "hx/cable/sim_truth", "control_fast", node.name());

    hx::CableCommand command;
    hx::CableState state;
    hx::CableSimTruth truth;
    gw::CableReading reading;
    gw::CableSetpoint setpoint;
    gateway.set_mode(mode);
    std::atomic<double>& timeouts_metric = node.metric("timeouts");
    std::atomic<double>& rejected_metric = node.metric("rejected");
    std::atomic<double>& driver_errors_metric = node.metric("driver_errors");
    uint64_t driver_errors = 0;
    node.set_state(hx::NodeState::kRunning);
    spdlog::info("{} running: driver {}, {} mode, {} Hz, timeout {} ms", node.name(), config.driver_name, mode_name,
                 config.cycle_rate_hz, config.safety.command_timeout_ns / 1e6);
    hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
    while (loop.wait_next(node.stop_flag())) {
      const int64_t now = hx::monotonic_ns();
      if (command_in.take_latest(command)) {
        gw::from_message(command, setpoint);
        gateway.submit_command(setpoint, now);
      }
      const gw::CycleResult result = gateway.cycle(now, reading);
      if (!result.ok()) driver_errors_metric.store(static_cast<double>(++driver_errors));
      const gw::SafetyCounters& counters = gateway.safety_counters();
      for (int i = 0; i < gw::kStringCount; ++i) {
        state.length_m()[i] = reading.lengths_m[i];
        state.tension_n()[i] = reading.tensions_n[i];
        // What the inner loop applies: the set point plus the local grasp stop.
        state.commanded_n()[i] = gateway.last_setpoint().tensions_n[i] +
                                 reading.grasp_stop_force_n * gateway.last_setpoint().grasp_stop.tension_per_grasp_n[i];
        state.unit_status()[i] = static_cast<uint8_t>(reading.unit_status[i]);
      }
      state.grasp_stop_force_n(reading.grasp_stop_force_n);
      state.mode(counters.timed_out ? hx::CABLE_SAFE
                                    : (mode == gw::ControlMode::hybrid ? hx::CABLE_HYBRID : hx::CABLE_POSITION_ONLY));
      state.commands_accepted(counters.commands_accepted);
      state.commands_rejected(counters.commands_rejected_non_finite);
      state.commands_clamped(counters.values_clamped);
      state.command_timeouts(counters.timeouts);
      state_out.write(state);
      timeouts_metric.store(static_cast<double>(counters.timeouts));
      rejected_metric.store(static_cast<double>(counters.commands_rejected_non_finite));
      if (truth_out) {
        const gw::SimDiagnostics& d = sim->diagnostics();
        truth.sim_time_s(d.sim_time_s);
        to_pose(d.hand_pose, truth.world_from_hand());
        truth.hand_grasp_radius_m(d.hand_pose.grasp_radius_m);
        hx::to_msg(d.hand_velocity_mps, truth.hand_velocity());
        to_pose(d.reference.pose, truth.reference_pose());
        truth.reference_grasp_radius_m(d.reference.pose.grasp_radius_m);
        hx::to_msg(d.felt.force_n, truth.felt_force_n());
        hx::to_msg(d.felt.moment_nm, truth.felt_moment_nm());
        truth.felt_grasp_force_n(d.felt.grasp_force_n);
        for (int i = 0; i < gw::kStringCount; ++i) truth.true_tension_n()[i] = d.true_tensions_n[i];
        truth_out->write(truth);
      }
    }
    return 0;
  });
}
