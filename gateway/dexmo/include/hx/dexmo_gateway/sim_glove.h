// `sim` driver: a simulated Dexmo and its wearer.
//
// Per finger the bar angle θ = β · bar_range obeys
//   J θ̈ = τ_user − τ_device − b θ̇,
// the user closes toward goal_bend with a bounded torque
//   τ_user = clamp(k (goal − β) · bar_range, −τ_max, τ_max),
// and the inner admittance loop (seed 000 section V) applies the constant
// holding torque τ(a) (eq. 1) whenever the finger is past its target γ
// (palmar: β ≥ γ; dorsal: β ≤ γ); it holds the finger at γ (velocity 0) while
// τ(a) exceeds the user's torque. Sensor readings are quantized to
// sensor_bits. Commands are latched at command_rate_hz (the latest written
// command is taken at each tick). Physics runs in fixed steps up to the time
// given to read().
#pragma once

#include "hx/dexmo_gateway/glove_driver.h"

#include <random>

namespace hx::dexmo_gateway {

struct SimUserConfig {
  double goal_bend = 1.0;
  double max_torque_nm = 0.15;     ///< bounded finger effort (≈1.6 N at a 9.5 cm radius)
  double gain_nm_per_rad = 0.5;
};

struct SimGloveConfig {
  std::int64_t physics_step_ns = 1'000'000;
  double command_rate_hz = 100.0;  ///< one per 100 Hz device period; the paper's Dexmo: 30
  int sensor_bits = 12;
  double sensor_noise = 0.0;       ///< normalised std of additive noise (before quantization)
  unsigned seed = 1;
  double bar_range_rad = 1.5707963267948966;
  double inertia_kg_m2 = 2.0e-4;
  double damping_nm_s_per_rad = 0.05;
  double initial_bend = 0.0;
  std::array<double, kFingerCount> abduction{0.5, 0.5, 0.5, 0.5, 0.5};
  double thumb_cmc_flex = 0.5;
  std::array<SimUserConfig, kFingerCount> user{};
};

/// Parses the `sim:` section (config/glove/sim.yaml).
SimGloveConfig load_sim_glove_config(const ConfigNode& node);

struct SimGloveCounters {
  std::uint64_t commands_written = 0;
  std::uint64_t commands_latched = 0;     ///< taken at a command tick
  std::uint64_t commands_superseded = 0;  ///< overwritten before a tick
};

class SimGlove final : public GloveDriver {
 public:
  /// A simulated glove and wearer (configured: configure() may replace the parameters).
  explicit SimGlove(const SimGloveConfig& config);

  /// The `sim:` section (config/glove/sim.yaml).
  ConfigureResult configure(const ConfigNode& section) override;
  /// Opens the device at time now_ns; every finger starts with stiffness 0.
  DriverStatus activate(std::int64_t now_ns) override;
  DriverStatus read(std::int64_t now_ns, GloveReading& reading) override;
  DriverStatus write(std::int64_t now_ns, const GloveCommand& command) override;
  /// Every finger without force, at once.
  DriverStatus deactivate(std::int64_t now_ns) override;
  const GloveTruth* ground_truth() const override { return &truth_; }
  /// Whether the wearer closes toward user.goal_bend or holds the fingers
  /// open at initial_bend.
  GloveSimInput* sim_input() override { return &sim_input_; }

  /// Ground truth for tests: the simulated (unquantized) bend of finger f.
  double true_bend(int finger) const { return state_[static_cast<std::size_t>(finger)].bend; }
  /// Torque the device applied on finger f in the last step (N·m, >= 0).
  double device_torque_nm(int finger) const { return state_[static_cast<std::size_t>(finger)].device_torque_nm; }
  const GloveCommand& active_command() const { return active_; }
  const SimGloveCounters& counters() const { return counters_; }

 private:
  struct FingerState {
    double bend = 0.0;
    double velocity_rad_s = 0.0;  // bar angular velocity
    double device_torque_nm = 0.0;
  };
  void advance_to(std::int64_t now_ns);
  void step_finger(int finger, double dt_s);
  double quantize(double normalised);

  SimGloveConfig config_;
  std::int64_t command_period_ns_;
  bool started_ = false;
  std::int64_t time_ns_ = 0;
  std::int64_t next_command_tick_ns_ = 0;
  std::array<FingerState, kFingerCount> state_{};
  GloveCommand active_{};
  GloveCommand pending_{};
  bool has_pending_ = false;
  GloveSimInput sim_input_;
  SimGloveCounters counters_;
  GloveTruth truth_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace hx::dexmo_gateway
