// Inner hybrid position/force loop of the 8 actuating units (paper sec. 4,
// Fig. 8), run at the inner rate (>= 1 kHz) on the force sensor and
// encoder readings. Output: the force each motor pulls its string with
// (N at the string; the motor torque is that times the pulley radius).
//
// Hybrid mode, per string, discrete at the loop period (the paper tunes P,
// I, D as plain numbers; we give them units so that they are dimensionless
// per sample):
//   e_n   = T_set - T_meas                     (N; T_meas = sensor / 2)
//   S_n   = clamp(S_{n-1} + e_n, +-integral_limit_n / I)
//   u_n   = T_set + P e_n + I S_n + D (e_n - e_{n-1})          (N, N/N)
//         - m_ff a_hat - b_ff v_hat - c_ff sat(v_hat / v_eps)   (encoder)
// where v_hat, a_hat are the string velocity and acceleration (payout
// positive) from the encoder, low-pass filtered. The tension reference goes
// straight to the motor (feed-forward, the "reference of force" of Fig. 8),
// the PID removes what friction, inertia and the string dynamics make of
// it, and the encoder terms are the position branch of Fig. 8: they cancel
// the motor's reflected inertia and friction that the user would otherwise
// drag along (they are feed-forward of the string's motion, not a position
// servo, so they add no stiffness). P = 0.8, I = 0.3, D = 0 are the paper's
// optimum (sec. 4).
//
// Position-only mode (the paper's first controller, Fig. 7): a stiff servo
// on the encoder length towards the reference length minus the stretch the
// set tension would cause, plus the tension set point as feed-forward:
//   u = T_set + k_pos (l_enc - l_free_ref) + d_pos (v_hat - v_ref)
// where the reference l_ref = l_cmd + v_hat * age is the commanded length
// moved on by the string's own velocity over the age of the state it was
// solved from (setpoint.reference_age_s; 0 in process).
// The tension is then whatever the string's elasticity makes of the length
// error; no force feedback.
//
// Grasp stop (hybrid mode, setpoint.grasp_stop.active; see
// hx/tension/grasp_stop.h): each period the loop estimates the grasp radius
// from its own encoders, r_hat = r_0 + sum dr/dl_i (l_i - l_0,i) with l_i the
// encoder length stretch-compensated as the driver reports it and l_0 the
// setpoint's lengths (the solved pose's), and its rate
// from the filtered string velocities; below the stop radius R it adds
//   g = clamp(k max(R - r_hat, 0) + k_i I - c r_hat', 0, limit),
//   I = clamp(I + (R - r_hat) dt, 0, limit / k_i)
// times the no-net-wrench pattern d to the tension set points (g limited so
// that no set point exceeds max_force_n). The stop is stiff because it is
// closed here, at the loop rate and without the DDS round trip.
#pragma once

#include <array>
#include <cstdint>

#include "hx/cable_gateway/cable_driver.h"
#include "hx/core/config.h"

namespace hx::cable_gateway {

struct HybridGains {
  double p = 0.8;  // N per N of tension error
  double i = 0.3;  // N per N of accumulated (summed per sample) error
  double d = 0.0;  // N per N of error change per sample
  double integral_limit_n = 1.0;          // |I S| bound (anti wind-up; larger winds up while slack)
  double inertia_feedforward_kg = 0.044;  // m_ff: the motor's reflected mass
  double viscous_feedforward_n_s_per_m = 0.2;
  double coulomb_feedforward_n = 0.10;
  double coulomb_velocity_epsilon_mps = 0.05;  // > encoder velocity noise
};

struct PositionGains {
  double stiffness_n_per_m = 5000.0;  // k_pos
  double damping_n_s_per_m = 20.0;    // d_pos
};

struct InnerLoopParams {
  double rate_hz = 1000.0;
  HybridGains hybrid;
  PositionGains position;
  double velocity_filter_hz = 50.0;
  double acceleration_filter_hz = 10.0;
  double max_force_n = 30.0;             // motor limit (saturation is reported)
  /// Lowest motor force (N). A string cannot be pushed: a motor force below
  /// zero only throws the pulley outward, and on a fast step-down of the set
  /// tension that overshoot slackened the strings (then snapped them taut).
  double min_force_n = 0.0;
  double axial_stiffness_n = 20000.0;    // EA, for the position-mode stretch offset
  /// The driver reports encoder * (1 + T / EA): the grasp stop's lengths do too.
  bool stretch_compensation = true;
};

/// Reads a `controller` section (all keys optional).
InnerLoopParams load_inner_loop_params(const hx::ConfigNode& node);

/// Per-string state of the inner loop. Allocation free.
class InnerLoop {
 public:
  explicit InnerLoop(const InnerLoopParams& params);

  /// Starts with command = state: no accumulated error, filters at rest at
  /// the given encoder lengths.
  void reset(const StringArray& encoder_lengths_m);
  /// One loop period: returns the motor force for each string (N, clamped to
  /// +-max_force_n); `saturated[i]` tells whether string i was clamped.
  const StringArray& update(const StringArray& measured_tensions_n, const StringArray& encoder_lengths_m,
                            const CableSetpoint& setpoint);
  const std::array<bool, kStringCount>& saturated() const { return saturated_; }
  /// The tension each string was set to in the last period: the setpoint's
  /// tension plus the grasp stop's share (g d_i). What the loop regulated
  /// towards, the value a state reports as commanded.
  const StringArray& tension_setpoints_n() const { return tension_setpoint_n_; }
  const StringArray& velocity_estimate_mps() const { return velocity_mps_; }
  /// Grasp stop of the last period: force (N, >= 0) and estimated radius (m; 0 when inactive).
  double grasp_stop_force_n() const { return grasp_stop_force_n_; }
  double grasp_stop_radius_estimate_m() const { return grasp_stop_radius_estimate_m_; }
  const InnerLoopParams& params() const { return params_; }
  /// Periods in which a reading was not finite (a sensor fault): the loop's
  /// state was kept and the string got its set point as feed-forward.
  std::uint64_t non_finite_periods() const { return non_finite_periods_; }

 private:
  double grasp_stop_force(const StringArray& measured_tensions_n, const StringArray& encoder_lengths_m,
                          const CableSetpoint& setpoint);

  InnerLoopParams params_;
  double dt_s_;
  double velocity_alpha_, acceleration_alpha_;
  StringArray error_sum_{}, previous_error_{}, previous_length_m_{}, velocity_mps_{}, acceleration_mps2_{};
  StringArray previous_reference_m_{};
  bool have_reference_ = false;
  ControlMode previous_mode_ = ControlMode::hybrid;
  StringArray force_n_{};
  StringArray tension_setpoint_n_{};
  std::array<bool, kStringCount> saturated_{};
  std::array<bool, kStringCount> reading_ok_{};
  std::uint64_t non_finite_periods_ = 0;
  bool grasp_estimate_failed_ = false;
  double grasp_stop_force_n_ = 0.0;
  double grasp_stop_integral_m_s_ = 0.0;
  double grasp_stop_radius_estimate_m_ = 0.0;
};

}  // namespace hx::cable_gateway
