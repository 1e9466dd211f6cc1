// hx_dexmo_gateway — the Dexmo glove gateway node: runs a GloveDriver (from
// config: `driver: sim` is the built-in simulated glove and wearer) at the
// device rate and passes commands through CommandSafety.
//
// Reads
//   hx/glove/command      GloveCommand control_slow  30 Hz (lookup service); every sample is
//                                                    submitted to CommandSafety (γ → [0, 1],
//                                                    a → [0, a_max], non-finite rejected)
// Writes
//   hx/glove/state        GloveState   control_slow  loop_rate_hz (sim: 100 Hz): readings, the
//                                                    target/stiffness the device applies now, the
//                                                    safety counters and safe_state
//   hx/diagnostics/status ComponentStatus 1 Hz: commands_accepted, commands_rejected,
//                         commands_clamped, command_timeouts, safe_state, device_status
//
// Each cycle: take the new commands → safety.submit; driver.write(safety.output(now))
// (stiffness 0 after safety.command_timeout_ms without a command); driver.read → publish.
// The sim device latches commands at sim.command_rate_hz (30 Hz).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/loop.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "glove_messages.h"
#include "hx/dexmo_gateway/command_safety.h"
#include "hx/dexmo_gateway/gateway_config.h"
#include "hx/dexmo_gateway/glove_driver.h"
#include "hx/glovePubSubTypes.h"

namespace {

namespace gw = hx::dexmo_gateway;

int run(hx::NodeRuntime& node, gw::GatewayConfig& config) {
  hx::Participant& p = node.participant();
  hx::Reader<hx::GloveCommandPubSubType> command_in(p, "hx/glove/command", "control_slow", nullptr,
                                                    node.input_deadline_sink());
  hx::Writer<hx::GloveStatePubSubType> state_out(p, "hx/glove/state", "control_slow", node.name());
  std::atomic<double>& accepted_metric = node.metric("commands_accepted");
  std::atomic<double>& rejected_metric = node.metric("commands_rejected");
  std::atomic<double>& clamped_metric = node.metric("commands_clamped");
  std::atomic<double>& timeouts_metric = node.metric("command_timeouts");
  std::atomic<double>& safe_metric = node.metric("safe_state");
  std::atomic<double>& device_metric = node.metric("device_status");

  gw::GloveDriver& driver = *config.driver;
  gw::CommandSafety safety(config.safety);
  const gw::DriverStatus started = driver.start(hx::monotonic_ns());
  if (started != gw::DriverStatus::ok) {
    node.report_error(std::string("driver start failed: ") + gw::to_string(started));
    return 3;
  }
  hx::GloveCommand command_message;
  gw::GloveCommand command;
  hx::GloveState state;
  state.side(config.side == hx::hand::Side::left ? hx::HAND_LEFT : hx::HAND_RIGHT);
  gw::GloveReading reading;
  hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
  node.set_state(hx::NodeState::kRunning);
  bool degraded = false;
  while (loop.wait_next(node.stop_flag())) {
    const int64_t now = hx::monotonic_ns();
    while (command_in.take_next(command_message)) {
      gw::from_message(command_message, command);
      safety.submit(now, command);
    }
    const gw::DriverStatus wrote = driver.write(now, safety.output(now));
    const gw::DriverStatus read = driver.read(now, reading);
    const bool ok = wrote == gw::DriverStatus::ok && read == gw::DriverStatus::ok;
    if (ok == degraded) {
      degraded = !ok;
      node.set_state(ok ? hx::NodeState::kRunning : hx::NodeState::kDegraded);
    }
    for (int f = 0; f < gw::kFingerCount; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      hx::FingerSensors& finger = state.fingers()[fs];
      finger.bend(reading.bend[fs]);
      finger.abduction(reading.abduction[fs]);
      finger.applied_target(reading.applied_target[fs]);
      finger.applied_stiffness(reading.applied_stiffness[fs]);
    }
    state.thumb_cmc_flexion(reading.thumb_cmc_flex);
    state.thumb_cmc_abduction(reading.abduction[0]);
    state.device_status(ok ? 0u : static_cast<uint32_t>(read != gw::DriverStatus::ok ? read : wrote));
    const gw::SafetyCounters& counters = safety.counters();
    state.commands_accepted(counters.accepted);
    state.commands_rejected(counters.rejected_non_finite);
    state.commands_clamped(counters.clamped_fields);
    state.command_timeouts(counters.timeouts);
    state.safe_state(safety.timed_out());
    state_out.write(state);

    accepted_metric.store(static_cast<double>(counters.accepted));
    rejected_metric.store(static_cast<double>(counters.rejected_non_finite));
    clamped_metric.store(static_cast<double>(counters.clamped_fields));
    timeouts_metric.store(static_cast<double>(counters.timeouts));
    safe_metric.store(safety.timed_out() ? 1.0 : 0.0);
    device_metric.store(static_cast<double>(state.device_status()));
  }
  // Leave the device without force.
  gw::GloveCommand off;
  for (gw::FingerCommand& f : off.fingers) f.stiffness = 0.0;
  driver.write(hx::monotonic_ns(), off);
  spdlog::info("dexmo gateway: {} states, {} commands accepted, {} rejected, {} timeouts", state_out.last_seq(),
               safety.counters().accepted, safety.counters().rejected_non_finite, safety.counters().timeouts);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hx_dexmo_gateway: Dexmo glove gateway. Publishes hx/glove/state at the device rate and applies\n"
      "hx/glove/command through the command safety (clamping, non-finite rejection, 100 ms timeout).\n"
      "Example (simulated glove and wearer):\n"
      "  hx_dexmo_gateway --config config/glove/sim.yaml"};
  hx::NodeOptions node_options;
  node_options.name = "dexmo_gateway";
  std::string config_path = std::string(HX_SOURCE_DIR) + "/config/glove/sim.yaml";
  hx::add_node_options(app, node_options);
  app.add_option("--config", config_path, "Gateway YAML (driver, side, loop_rate_hz, safety, sim)")
      ->capture_default_str();
  double rate_override = 0.0;
  app.add_option("--rate", rate_override, "Loop rate in Hz (default: the config's loop_rate_hz)")
      ->check(CLI::Range(1.0, 10000.0));
  CLI11_PARSE(app, argc, argv);
  int code = 0;
  try {
    gw::GatewayConfig config = gw::load_gateway_config(config_path);
    node_options.rate_hz = rate_override > 0.0 ? rate_override : config.loop_rate_hz;
    hx::NodeRuntime node(node_options);
    spdlog::info("dexmo gateway: {} at {} Hz, command timeout {} ms, a_max {}", config_path, node_options.rate_hz,
                 config.safety.command_timeout_ns / 1'000'000, config.safety.max_stiffness);
    code = run(node, config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hx_dexmo_gateway: %s\n", e.what());
    code = 2;
  }
  hx::exit_process(code);
}
