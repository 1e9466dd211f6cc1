#include "hx/cable_gateway/inner_loop.h"

#include <algorithm>
#include <cmath>

#include "hx/core/field_check.h"

namespace hx::cable_gateway {

namespace {

/// First-order low-pass coefficient for a cutoff at `rate_hz` sampling.
double low_pass_alpha(double cutoff_hz, double rate_hz) {
  const double dt = 1.0 / rate_hz;
  const double tau = 1.0 / (2.0 * M_PI * cutoff_hz);
  return dt / (tau + dt);
}

}  // namespace

InnerLoopParams load_inner_loop_params(const hx::ConfigNode& node) {
  node.expect_only_keys({"rate_hz", "hybrid", "position_only", "velocity_filter_hz", "acceleration_filter_hz",
                         "min_force_n"});
  InnerLoopParams p;
  p.rate_hz = node.get_in_range_or<double>("rate_hz", 500.0, 100000.0, p.rate_hz);
  p.velocity_filter_hz = node.get_in_range_or<double>("velocity_filter_hz", 1.0, p.rate_hz / 2.0, p.velocity_filter_hz);
  p.acceleration_filter_hz =
      node.get_in_range_or<double>("acceleration_filter_hz", 1.0, p.rate_hz / 2.0, p.acceleration_filter_hz);
  p.min_force_n = node.get_in_range_or<double>("min_force_n", -1000.0, 1000.0, p.min_force_n);
  if (auto h = node.optional_child("hybrid")) {
    h->expect_only_keys({"p", "i", "d", "integral_limit_n", "inertia_feedforward_kg", "viscous_feedforward_n_s_per_m",
                         "coulomb_feedforward_n", "coulomb_velocity_epsilon_mps"});
    HybridGains& g = p.hybrid;
    g.p = h->get_in_range_or<double>("p", 0.0, 100.0, g.p);
    g.i = h->get_in_range_or<double>("i", 0.0, 100.0, g.i);
    g.d = h->get_in_range_or<double>("d", 0.0, 100.0, g.d);
    g.integral_limit_n = h->get_in_range_or<double>("integral_limit_n", 0.0, 1000.0, g.integral_limit_n);
    g.inertia_feedforward_kg = h->get_in_range_or<double>("inertia_feedforward_kg", 0.0, 10.0, g.inertia_feedforward_kg);
    g.viscous_feedforward_n_s_per_m =
        h->get_in_range_or<double>("viscous_feedforward_n_s_per_m", 0.0, 100.0, g.viscous_feedforward_n_s_per_m);
    g.coulomb_feedforward_n = h->get_in_range_or<double>("coulomb_feedforward_n", 0.0, 10.0, g.coulomb_feedforward_n);
    g.coulomb_velocity_epsilon_mps =
        h->get_in_range_or<double>("coulomb_velocity_epsilon_mps", 1e-5, 1.0, g.coulomb_velocity_epsilon_mps);
  }
  if (auto q = node.optional_child("position_only")) {
    q->expect_only_keys({"stiffness_n_per_m", "damping_n_s_per_m"});
    p.position.stiffness_n_per_m = q->get_in_range_or<double>("stiffness_n_per_m", 0.0, 1e7, p.position.stiffness_n_per_m);
    p.position.damping_n_s_per_m = q->get_in_range_or<double>("damping_n_s_per_m", 0.0, 1e5, p.position.damping_n_s_per_m);
  }
  return p;
}

InnerLoop::InnerLoop(const InnerLoopParams& params)
    : params_(params),
      dt_s_(1.0 / params.rate_hz),
      velocity_alpha_(low_pass_alpha(params.velocity_filter_hz, params.rate_hz)),
      acceleration_alpha_(low_pass_alpha(params.acceleration_filter_hz, params.rate_hz)) {}

double InnerLoop::grasp_stop_force(const StringArray& measured_tensions_n, const StringArray& encoder_lengths_m,
                                   const CableSetpoint& setpoint) {
  const GraspStop& stop = setpoint.grasp_stop;
  grasp_stop_force_n_ = 0.0;
  grasp_stop_radius_estimate_m_ = 0.0;
  if (!stop.active || setpoint.mode != ControlMode::hybrid) {
    grasp_stop_integral_m_s_ = 0.0;
    return 0.0;
  }
  double radius = stop.reference_radius_m, radius_rate = 0.0;
  for (int s = 0; s < kStringCount; ++s) {
    const double stretch =
        params_.stretch_compensation ? 1.0 + std::max(0.0, measured_tensions_n[s]) / params_.axial_stiffness_n : 1.0;
    radius += stop.radius_per_length[s] * (encoder_lengths_m[s] * stretch - setpoint.lengths_m[s]);
    radius_rate += stop.radius_per_length[s] * velocity_mps_[s];
  }
  // A reading that is not finite (a sensor fault; inf - inf) gives no
  // estimate: no stop force this period, and the integrator keeps its value
  // rather than taking a NaN it could never lose.
  if (!std::isfinite(radius) || !std::isfinite(radius_rate)) {
    grasp_estimate_failed_ = true;
    return 0.0;
  }
  grasp_stop_radius_estimate_m_ = radius;
  const double penetration = stop.radius_m - radius;
  // Integral of the penetration, never negative and bounded by the force
  // limit: it drains when the fingers leave the object (a stop never pulls).
  if (stop.integral_n_per_m_s > 0.0) {
    const double bound = stop.force_limit_n / stop.integral_n_per_m_s;
    grasp_stop_integral_m_s_ = clamp_finite(grasp_stop_integral_m_s_ + penetration * dt_s_, 0.0, bound, 0.0);
  } else {
    grasp_stop_integral_m_s_ = 0.0;
  }
  const double integral_n = stop.integral_n_per_m_s * grasp_stop_integral_m_s_;
  if (!(penetration > 0.0) && !(integral_n > 0.0)) return 0.0;
  const double spring_n = penetration > 0.0 ? stop.stiffness_n_per_m * penetration : 0.0;
  double force =
      clamp_finite(spring_n + integral_n - stop.damping_n_s_per_m * radius_rate, 0.0, stop.force_limit_n, 0.0);
  for (int s = 0; s < kStringCount; ++s) {  // no set point above what the motor gives
    const double d = stop.tension_per_grasp_n[s];
    if (d > 0.0) force = std::min(force, std::max(0.0, params_.max_force_n - setpoint.tensions_n[s]) / d);
  }
  grasp_stop_force_n_ = force;
  return force;
}

void InnerLoop::reset(const StringArray& encoder_lengths_m) {
  error_sum_.fill(0.0);
  grasp_stop_integral_m_s_ = 0.0;
  previous_error_.fill(0.0);
  velocity_mps_.fill(0.0);
  acceleration_mps2_.fill(0.0);
  force_n_.fill(0.0);
  tension_setpoint_n_.fill(0.0);
  saturated_.fill(false);
  previous_length_m_ = encoder_lengths_m;
  have_reference_ = false;
}

const StringArray& InnerLoop::update(const StringArray& measured_tensions_n, const StringArray& encoder_lengths_m,
                                     const CableSetpoint& setpoint) {
  const HybridGains& g = params_.hybrid;
  const bool position_mode = setpoint.mode == ControlMode::position_only;
  if (setpoint.mode != previous_mode_) {
    error_sum_.fill(0.0);
    have_reference_ = false;
    previous_mode_ = setpoint.mode;
  }
  // Every value carried from one period to the next (filters, sums) is
  // updated only from finite readings: a string whose sensor reports a
  // non-finite value keeps its state and gets its set point as feed-forward
  // for that period (counted in non_finite_periods()).
  for (int s = 0; s < kStringCount; ++s) {
    reading_ok_[s] = std::isfinite(measured_tensions_n[s]) && std::isfinite(encoder_lengths_m[s]);
    if (!reading_ok_[s]) continue;
    // String motion from the encoder (payout positive), filtered.
    const double raw_velocity = (encoder_lengths_m[s] - previous_length_m_[s]) / dt_s_;
    const double velocity = velocity_mps_[s] + velocity_alpha_ * (raw_velocity - velocity_mps_[s]);
    const double raw_acceleration = (velocity - velocity_mps_[s]) / dt_s_;
    const double acceleration = acceleration_mps2_[s] + acceleration_alpha_ * (raw_acceleration - acceleration_mps2_[s]);
    if (!std::isfinite(velocity) || !std::isfinite(acceleration)) {  // a finite but absurd jump
      reading_ok_[s] = false;
      continue;
    }
    previous_length_m_[s] = encoder_lengths_m[s];
    velocity_mps_[s] = velocity;
    acceleration_mps2_[s] = acceleration;
  }
  grasp_estimate_failed_ = false;
  const double stop_force = grasp_stop_force(measured_tensions_n, encoder_lengths_m, setpoint);
  bool any_bad_reading = false;
  for (int s = 0; s < kStringCount; ++s) {
    const double set = setpoint.tensions_n[s] + stop_force * setpoint.grasp_stop.tension_per_grasp_n[s];
    tension_setpoint_n_[s] = set;
    double force = set;
    if (!reading_ok_[s]) {
      any_bad_reading = true;
    } else if (!position_mode) {
      const double error = set - measured_tensions_n[s];
      if (g.i > 0.0) {
        const double sum_limit = g.integral_limit_n / g.i;
        error_sum_[s] = std::clamp(error_sum_[s] + error, -sum_limit, sum_limit);
      }
      force = set + g.p * error + g.i * error_sum_[s] + g.d * (error - previous_error_[s]);
      previous_error_[s] = error;
      const double v = velocity_mps_[s];
      force -= g.inertia_feedforward_kg * acceleration_mps2_[s] + g.viscous_feedforward_n_s_per_m * v +
               g.coulomb_feedforward_n * std::clamp(v / g.coulomb_velocity_epsilon_mps, -1.0, 1.0);
    } else {
      // The reference moved on by the string's measured velocity over its age.
      const double reference = setpoint.lengths_m[s] + velocity_mps_[s] * setpoint.reference_age_s;
      const double reference_velocity = have_reference_ ? (reference - previous_reference_m_[s]) / dt_s_ : 0.0;
      previous_reference_m_[s] = reference;
      // The free length that, stretched to `reference`, carries `set`.
      const double free_reference = reference / (1.0 + set / params_.axial_stiffness_n);
      force = set + params_.position.stiffness_n_per_m * (encoder_lengths_m[s] - free_reference) +
              params_.position.damping_n_s_per_m * (velocity_mps_[s] - reference_velocity);
    }
    saturated_[s] = !(std::abs(force) <= params_.max_force_n);
    force_n_[s] = clamp_finite(force, params_.min_force_n, params_.max_force_n,
                               std::clamp(setpoint.tensions_n[s], params_.min_force_n, params_.max_force_n));
  }
  if (any_bad_reading || grasp_estimate_failed_) ++non_finite_periods_;
  have_reference_ = position_mode;
  return force_n_;
}

}  // namespace hx::cable_gateway
