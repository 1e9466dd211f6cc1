// hx_dexmo_gateway — the Dexmo glove gateway node: runs a GloveDriver (from
// config: `driver: sim` is the built-in simulated glove and wearer) at the
// device rate and passes commands through CommandSafety. A device gateway:
// it owns the glove's clock (loop_rate_hz).
//
// Reads
//   hx/glove/{glove}/command      GloveCommand control_slow  one per state (lookup service); every sample is
//                                                    submitted to CommandSafety as it arrives
//                                                    (every field checked: γ → [0, 1], a → [0, a_max],
//                                                    non-finite or unknown direction rejected)
//   hx/cable/{platform}/sim_truth    CableSimTruth control_fast (--hand-from-platform only, passive, the
//                                                    newest read each cycle): the platform's simulated
//                                                    hand is the wearer's; the wearer closes the fingers
//                                                    at the end of its reach (sim_person.h)
// Writes
//   hx/glove/{glove}/state        GloveState   control_slow  loop_rate_hz (sim: 100 Hz): readings, the
//                                                    target/stiffness the device applies now, the
//                                                    safety counters and safe_state
//   hx/diagnostics/status ComponentStatus 1 Hz: commands_accepted, commands_rejected,
//                         commands_clamped, command_timeouts, safe_state, device_status,
//                         answer_latency_p50_us / _p99_us (publication of the glove state a
//                         command answers → the command's arrival); with --hand-from-platform
//                         wearer_closing (0 until the platform's hand ended its reach) and
//                         wearer_reach_mm
//
// Each cycle (GloveGateway): driver.write(safety output) (stiffness 0 after
// safety.command_timeout_ms without a command) → driver.read → publish the
// readings, the command the device reports it applies and the safety's
// state. The sim device latches commands at sim.command_rate_hz (100 Hz, one
// per loop period; the paper's Dexmo took 30) and
// applies a release at once. Which commands are taken, their
// answer latency and the counters' report are the gateway core's
// (hx/core/gateway_core.h). On exit every finger is left without force.
#include <spdlog/spdlog.h>

#include <array>
#include <string>

#include "glove_messages.h"
#include "hx/cablePubSubTypes.h"
#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/gateway_core.h"
#include "hx/core/msg_eigen.h"
#include "hx/dexmo_gateway/command_safety.h"
#include "hx/dexmo_gateway/gateway_config.h"
#include "hx/dexmo_gateway/glove_gateway.h"
#include "hx/dexmo_gateway/sim_person.h"

namespace {

namespace gw = hx::dexmo_gateway;

class DexmoGatewayNode final : public hx::Component {
 public:
  struct Options {
    std::string config_path = hx::default_config_path("glove/sim.yaml");
    double rate_hz = 0.0;
    bool hand_from_platform = false;
    double release_after_carry_mm = 0.0;
    std::string side;  // empty: the config's
  };
  struct Config {
    gw::GatewayConfig gateway;
    bool hand_from_platform = false;
    gw::ReachThenGraspConfig person;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_path, "Gateway YAML (driver, side, loop_rate_hz, safety, sim)")
        ->capture_default_str();
    app.add_option("--rate", o.rate_hz, "Loop rate in Hz (default: the config's loop_rate_hz)")
        ->range(1.0, 10000.0);
    app.add_flag("--hand-from-platform", o.hand_from_platform,
                 "The simulated wearer is the platform's simulated person (driver: sim, glove on the platform): "
                 "the fingers stay open until the hand the cable gateway simulates (hx/cable/{platform}/sim_truth) has ended "
                 "its reach (moved 10 mm, then below 5 mm/s for 0.3 s), then close (docs/frames.md)");
    app.add_option("--release-after-carry-mm", o.release_after_carry_mm,
                   "--hand-from-platform: the wearer opens the hand once the closed hand has carried this far and "
                   "then rested 1.5 s (puts the object down: the grasp and lift, docs/scene.md \"Grasp\"); 0: never")
        ->capture_default_str()
        ->range(0.0, 1000.0);
    app.add_option("--side", o.side,
                   "The glove's hand, overriding the config's side (the state's side field; a lab file's glove "
                   "side, docs/deployment.md)")
        ->is_member({"right", "left"});
  }
  static Config configure(const Options& o, hx::NodeOptions& node) {
    Config config{gw::load_gateway_config(o.config_path), o.hand_from_platform, {}};
    config.person.release_after_carry_m = o.release_after_carry_mm * 1e-3;
    if (o.release_after_carry_mm > 0.0 && !o.hand_from_platform)
      throw hx::ConfigError("--release-after-carry-mm needs --hand-from-platform: it is the platform's person who carries");
    if (!o.side.empty()) config.gateway.side = o.side == "left" ? hx::hand::Side::left : hx::hand::Side::right;
    node.rate_hz = o.rate_hz > 0.0 ? o.rate_hz : config.gateway.loop_rate_hz;
    spdlog::info("dexmo gateway: {} hand, {} at {} Hz, command timeout {} ms, a_max {}",
                 config.gateway.side == hx::hand::Side::left ? "left" : "right", o.config_path, node.rate_hz,
                 config.gateway.safety.command_timeout_ns / 1'000'000, config.gateway.safety.max_stiffness);
    if (o.hand_from_platform && config.gateway.driver->sim_input() == nullptr)
      throw hx::ConfigError("--hand-from-platform needs the simulated glove (driver: sim in " + o.config_path + ")");
    return config;
  }

  DexmoGatewayNode(hx::NodeRuntime& node, Config& config)
      : Component(node),
        driver_(*config.gateway.driver),
        gateway_(std::move(config.gateway.driver), config.gateway.safety),
        core_(hx::GatewayFigures::on(node, /*haptic_latency=*/false, /*stale_cycles=*/false)),
        watch_(node, config.gateway.driver_budget, driver_.label()),
        state_out_(output(hx::topics::kGloveState)),
        device_(node.gauge("device_status")),
        person_(config.person) {
    state_.side(config.gateway.side == hx::hand::Side::left ? hx::HAND_LEFT : hx::HAND_RIGHT);
    // A glove that does not start is a fault (restarted), not a bad file.
    const hx::ConfigureResult started = gateway_.configure(hx::monotonic_ns());
    if (!started.ok && watch_.call("activate", hx::DriverStatus::hardware_error, driver_.exceptions()))
      gateway_.deactivate(hx::monotonic_ns());
    input(hx::topics::kGloveCommand, [this](const hx::GloveCommand& c, const hx::Received& r) { on_command(c, r); });
    if (config.hand_from_platform) follow_the_platform(node);
  }

  bool periodic() const override { return true; }
  int exit_code() const override { return watch_.exit_code(); }

  void cycle(int64_t now) override {
    if (watch_.faulted()) return;  // stopping
    if (truth_in_ != nullptr) follow_platform_hand();
    const int64_t driver_start_ns = hx::monotonic_ns();
    const gw::GloveCycleResult result = gateway_.cycle(now, reading_);
    const int64_t driver_ns = hx::monotonic_ns() - driver_start_ns;
    if (watch_.cycle(result.read_status, result.write_status, driver_.exceptions(), driver_ns)) {
      gateway_.deactivate(hx::monotonic_ns());  // contained: every finger without force at once
      return;
    }
    if (result.ok() == degraded_) {
      degraded_ = !result.ok();
      node().set_state(result.ok() ? hx::NodeState::kRunning : hx::NodeState::kDegraded);
    }
    publish_state(result);
  }

  /// Leave the device without force (done already when the driver faulted).
  void deactivate() override {
    if (!watch_.faulted()) gateway_.deactivate(hx::monotonic_ns());
    const gw::SafetyCounters& c = gateway_.safety_counters();
    spdlog::info("dexmo gateway: {} states, {} commands accepted, {} rejected, {} timeouts", state_out_.last_seq(),
                 c.commands_accepted, c.commands_rejected_non_finite, c.timeouts);
  }

 private:
  /// In the middleware's thread: every command the gateway core takes goes
  /// through the safety as it arrives, timed against its glove state.
  void on_command(const hx::GloveCommand& message, const hx::Received& received) {
    if (!core_.meant_for_this_device(hx::answers_writer(received, state_out_)) ||
        !core_.accept(message.glove_state_seq(), received.receive_ns))
      return;
    gw::from_message(message, command_);
    gateway_.submit_command(received.receive_ns, command_);
  }

  /// The device's readings, the command it applies, and the safety's counters.
  void publish_state(const gw::GloveCycleResult& result) {
    for (int f = 0; f < gw::kFingerCount; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      hx::FingerSensors& finger = state_.fingers()[fs];
      finger.bend(reading_.bend[fs]);
      finger.abduction(reading_.abduction[fs]);
      finger.applied_target(reading_.applied_target[fs]);
      finger.applied_stiffness(reading_.applied_stiffness[fs]);
    }
    state_.thumb_cmc_flexion(reading_.thumb_cmc_flex);
    state_.thumb_cmc_abduction(reading_.abduction[0]);
    state_.device_status(static_cast<uint32_t>(result.status()));
    const gw::SafetyCounters& counters = gateway_.safety_counters();
    state_.safe_state(counters.timed_out);
    core_.report(counters, state_);
    device_.set(static_cast<double>(state_.device_status()));
    const uint64_t seq = state_out_.last_seq() + 1;
    const int64_t published_ns = hx::monotonic_ns();
    with(default_strand(), [&] { core_.published(seq, published_ns, published_ns); });
    state_out_.write(state_);
  }

  /// --hand-from-platform: the wearer waits for the platform's simulated hand.
  void follow_the_platform(hx::NodeRuntime& node) {
    gateway_.driver().sim_input()->wearer_closing = false;
    closing_metric_ = &node.gauge("wearer_closing");
    reach_metric_ = &node.gauge("wearer_reach_mm");
    hx::InputOptions passive;  // 1 kHz, read by the 100 Hz loop
    passive.passive = true;
    truth_in_ = &input(hx::topics::kCableSimTruth, [](const hx::CableSimTruth&, const hx::Received&) {}, passive);
    spdlog::info("dexmo gateway: the wearer is the platform's simulated person ({}): the fingers close at the end of "
                 "its hand's reach",
                 hx::topics::kCableSimTruth.of(devices()));
  }

  /// The platform's simulated hand (the newest hx/cable/{platform}/sim_truth): the
  /// wearer closes the fingers at the end of its reach.
  void follow_platform_hand() {
    if (!person_.watching() || !truth_in_->take_newest(truth_)) return;
    const Eigen::Vector3d hand = hx::to_eigen(truth_.platform_from_hand().position());
    const double speed = hx::to_eigen(truth_.hand_velocity()).norm();
    if (!hand.allFinite() || !std::isfinite(truth_.sim_time_s())) return;
    const bool was_closing = person_.closing();
    const bool closing = person_.add(truth_.sim_time_s(), hand, speed);
    reach_metric_->set(person_.reach_m() * 1e3);
    if (was_closing && !closing) {
      gateway_.driver().sim_input()->wearer_closing = false;
      closing_metric_->set(0.0);
      spdlog::info("dexmo gateway: the platform's hand carried {:.1f} mm and rested at [{:.4f}, {:.4f}, {:.4f}] m "
                   "(platform), sim time {:.2f} s: the wearer opens the hand",
                   person_.carry_m() * 1e3, hand.x(), hand.y(), hand.z(), truth_.sim_time_s());
      return;
    }
    if (was_closing || !closing) return;
    gateway_.driver().sim_input()->wearer_closing = true;
    closing_metric_->set(1.0);
    spdlog::info("dexmo gateway: the platform's hand ended its reach ({:.1f} mm) at [{:.4f}, {:.4f}, {:.4f}] m "
                 "(platform), sim time {:.2f} s: the wearer closes the fingers",
                 person_.reach_m() * 1e3, hand.x(), hand.y(), hand.z(), truth_.sim_time_s());
  }

  hx::ContainedDriver<gw::GloveDriver>& driver_;  // owned by gateway_
  gw::GloveGateway gateway_;
  hx::GatewayCore core_;  // the strand's
  hx::DriverWatch watch_;  // the cycle's
  hx::Output<hx::GloveStatePubSubType>& state_out_;
  hx::Gauge& device_;
  gw::GloveCommand command_;  // the strand's
  // The cycle's.
  gw::GloveReading reading_;
  hx::GloveState state_;
  bool degraded_ = false;
  // --hand-from-platform (the loop's thread only)
  hx::Input<hx::CableSimTruthPubSubType>* truth_in_ = nullptr;
  hx::CableSimTruth truth_;
  gw::ReachThenGrasp person_;
  hx::Gauge* closing_metric_ = nullptr;
  hx::Gauge* reach_metric_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<DexmoGatewayNode>(
      argc, argv,
      {"dexmo_gateway",
       "hx_dexmo_gateway: Dexmo glove gateway. Publishes hx/glove/{glove}/state at the device rate and applies\n"
       "hx/glove/{glove}/command through the command safety (clamping, non-finite rejection, 100 ms timeout).\n"
       "Example (simulated glove and wearer):\n"
       "  hx_dexmo_gateway --config config/glove/sim.yaml\n"
       "The glove on the platform, one simulated person (config/deploy/glove_on_platform.yaml):\n"
       "  hx_dexmo_gateway --hand-from-platform",
       0.0, hx::kDevicePriority, "", hx::kServesGlove | hx::kServesPlatform});
}
