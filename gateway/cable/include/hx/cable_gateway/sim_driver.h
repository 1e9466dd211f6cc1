// `sim` driver: a physical simulation of the 8 actuating units, the strings
// and a simulated user's hand, with the inner hybrid loop running on the
// simulated sensors as it would on the unit electronics.
//
// One write() advances one gateway cycle (1 / cycle_rate_hz). Inside it the
// inner loop runs at controller.rate_hz (sensors sampled, motor forces held
// for the period) and the physics integrates at physics_rate_hz
// (semi-implicit Euler):
//   motor i (string coordinates, payout x_i = free string length):
//     m_i x_i'' = T_i - u_i - c sat(x_i'/1 mm/s) - b x_i'
//   string i: T_i = EA (l_i - x_i) / x_i + damping (l_i' - x_i') / x_i, >= 0,
//     zero when slack; l_i = |A_i P_i(pose)| (hx_tension)
//   hand (impedance of the user's arm, tracking a HandTrajectory):
//     M p'' = K (p_ref - p) + D (p_ref' - p') + push + f_strings
//     I w'  = K_r rotvec(q_ref q^-1) - D_r w + m_strings
//     m_g r'' = K_g (r_ref - r) - D_g r' + g_strings, r kept in the
//     exoskeleton's [r_min, r_max]
// The "felt" wrench is the strings' wrench on the hand (diagnostics()).
#pragma once

#include <cstdint>
#include <memory>
#include <random>

#include "hx/cable_gateway/actuating_unit.h"
#include "hx/cable_gateway/cable_driver.h"
#include "hx/cable_gateway/hand_trajectory.h"
#include "hx/cable_gateway/inner_loop.h"
#include "hx/cable_gateway/string_wrench.h"

namespace hx::cable_gateway {

/// Impedance of the simulated user. Sources / reasons: hand + exoskeleton
/// mass ~1 kg (the paper's exoskeleton is < 500 g, plus the hand); arm
/// endpoint stiffness 2 kN/m with damping 60 N s/m (damping ratio 0.67) is
/// the upper range of measured human arm impedance during voluntary motion,
/// chosen so the hand follows the mocap reference closely; the rotational
/// and finger values give the same ~7 Hz bandwidth.
struct HandImpedance {
  double mass_kg = 1.0;
  double stiffness_n_per_m = 2000.0;
  double damping_n_s_per_m = 60.0;
  double rotational_inertia_kg_m2 = 2.0e-3;
  double rotational_stiffness_nm_per_rad = 4.0;
  double rotational_damping_nm_s_per_rad = 0.12;
  double grasp_mass_kg = 0.05;
  double grasp_stiffness_n_per_m = 1000.0;
  double grasp_damping_n_s_per_m = 10.0;
};

struct SimParams {
  std::uint64_t seed = 1;
  double cycle_rate_hz = 1000.0;
  double physics_rate_hz = 10000.0;
  /// Reported lengths: encoder length * (1 + T_meas / EA) (the string's
  /// stretch beyond the encoder) instead of the raw encoder length.
  bool stretch_compensation = true;
  ActuatingUnitModel unit;
  InnerLoopParams controller;
  HandImpedance hand;
};

class SimCableDriver final : public CableDriver {
 public:
  /// The units of `platform`. Uses `trajectory` for the hand when given;
  /// otherwise configure() reads hand.trajectory from the config.
  explicit SimCableDriver(const Platform& platform, std::unique_ptr<HandTrajectory> trajectory = nullptr);

  /// The sim section (config/cable/gateway.yaml): places the hand at rest at
  /// its reference's first pose with every string taut at Tmin.
  ConfigureResult configure(const hx::ConfigNode& driver_config) override;
  /// Command = state: Tmin on every string, tension control.
  DriverStatus activate(std::int64_t now_ns) override;
  /// One write() advances one gateway cycle (1 / cycle_rate_hz of simulated
  /// time, whatever now_ns says: the simulation is its own clock).
  DriverStatus read(std::int64_t now_ns, CableReading& reading) override;
  DriverStatus write(std::int64_t now_ns, const CableSetpoint& setpoint) override;
  /// Every string to Tmin, tension control, for one cycle.
  DriverStatus deactivate(std::int64_t now_ns) override;
  const SimDiagnostics* ground_truth() const override { return &diagnostics_; }

  /// Configures from parsed parameters (tests); never throws.
  ConfigureResult configure(const SimParams& params);
  const SimDiagnostics& diagnostics() const { return diagnostics_; }
  const SimParams& params() const { return params_; }

 private:
  void sample_sensors();
  void physics_step(double dt_s);

  std::unique_ptr<HandTrajectory> trajectory_;
  SimParams params_;
  Platform platform_;
  bool configured_ = false;
  std::unique_ptr<InnerLoop> loop_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  int inner_steps_per_cycle_ = 1;
  int substeps_per_inner_ = 10;
  std::int64_t step_count_ = 0;  // physics steps since configure

  // Physical state.
  StringArray payout_m_{}, payout_velocity_mps_{}, home_payout_m_{};
  StringArray previous_geometric_m_{};
  Eigen::Vector3d hand_velocity_mps_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d hand_angular_velocity_ = Eigen::Vector3d::Zero();
  double grasp_rate_mps_ = 0.0;
  tension::EffectorPose hand_pose_;
  tension::EffectorPose previous_reference_pose_;

  // Latest sensor sample.
  StringArray encoder_lengths_m_{}, measured_tensions_n_{}, sensor_readings_n_{};
  CableSetpoint setpoint_;
  StringArray commanded_tensions_n_{};  // the inner loop's tension set points of the last period
  SimDiagnostics diagnostics_;
};

/// Reads a sim driver section (see config/cable/gateway.yaml).
SimParams load_sim_params(const hx::ConfigNode& node, const Platform& platform);

/// The inner loop the sim driver runs on its units: the section's
/// controller with the units' motor limit, string stiffness and stretch
/// compensation (it runs on their sensors).
InnerLoopParams unit_inner_loop_params(const SimParams& params);

}  // namespace hx::cable_gateway
