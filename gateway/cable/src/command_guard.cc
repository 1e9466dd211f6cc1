#include "hx/cable_gateway/command_guard.h"

#include <algorithm>
#include <cmath>

namespace hx::cable_gateway {

SafetyParams load_safety_params(const hx::ConfigNode& node, const tension::Geometry& geometry) {
  node.expect_only_keys({"slew_rate_n_per_s", "command_timeout_ms", "safe_ramp_ms", "grasp_stop_limits"});
  SafetyParams p;
  p.command = cable_command_limits(geometry);
  if (auto limits = node.optional_child("grasp_stop_limits")) {
    limits->expect_only_keys({"stiffness_max_n_per_m", "damping_max_n_s_per_m", "integral_max_n_per_m_s"});
    tension::GraspStopLimits& g = p.command.grasp_stop;
    g.stiffness_max_n_per_m = limits->get_in_range_or<double>("stiffness_max_n_per_m", 0.0, 1e6, g.stiffness_max_n_per_m);
    g.damping_max_n_s_per_m = limits->get_in_range_or<double>("damping_max_n_s_per_m", 0.0, 1e4, g.damping_max_n_s_per_m);
    g.integral_max_n_per_m_s =
        limits->get_in_range_or<double>("integral_max_n_per_m_s", 0.0, 1e8, g.integral_max_n_per_m_s);
  }
  p.slew_rate_n_per_s = node.get_in_range_or<double>("slew_rate_n_per_s", 1.0, 1e6, p.slew_rate_n_per_s);
  const double timeout_ms = node.get_in_range_or<double>("command_timeout_ms", 0.1, 10000.0, 5.0);
  p.command_timeout_ns = static_cast<std::int64_t>(std::llround(timeout_ms * 1e6));
  const double ramp_ms = node.get_in_range_or<double>("safe_ramp_ms", 0.0, 1000.0, p.safe_ramp_ns * 1e-6);
  p.safe_ramp_ns = static_cast<std::int64_t>(std::llround(ramp_ms * 1e6));
  return p;
}

void CommandGuard::reset(const StringArray& measured_tensions_n, std::int64_t now_ns) {
  output_ = CableSetpoint{};
  for (int s = 0; s < kStringCount; ++s) {
    const double t = std::isfinite(measured_tensions_n[s]) ? measured_tensions_n[s] : params_.command.tension_min_n;
    output_.tensions_n[s] = std::clamp(t, params_.command.tension_min_n, params_.command.tension_max_n);
  }
  target_ = output_;
  last_command_ns_ = now_ns;
  last_update_ns_ = now_ns;
  counters_ = SafetyCounters{};
}

bool CommandGuard::submit(const CableSetpoint& command, std::int64_t now_ns) {
  last_check_ = check_cable_command(command, params_.command, target_);
  if (!last_check_.accepted) {
    ++counters_.commands_rejected_non_finite;
    return false;
  }
  counters_.values_clamped += last_check_.clamped_values;
  last_command_ns_ = now_ns;
  ++counters_.commands_accepted;
  return true;
}

const CableSetpoint& CommandGuard::update(std::int64_t now_ns) {
  const bool timed_out = now_ns - last_command_ns_ > params_.command_timeout_ns;
  const double dt_s = std::max<std::int64_t>(0, now_ns - last_update_ns_) * 1e-9;
  last_update_ns_ = now_ns;
  if (timed_out && !counters_.timed_out) {
    ++counters_.timeouts;
    // The ramp runs on the clock from the moment the timeout expired, so a
    // late cycle does not delay the arrival at Tmin.
    safe_start_ns_ = last_command_ns_ + params_.command_timeout_ns;
    safe_from_n_ = output_.tensions_n;
    safe_grasp_stop_ = output_.grasp_stop;
  }
  counters_.timed_out = timed_out;
  if (timed_out) {  // the safe state: minimum taut tension, hybrid mode
    ++counters_.cycles_timed_out;
    const double phase = params_.safe_ramp_ns > 0
                             ? std::clamp(static_cast<double>(now_ns - safe_start_ns_) / params_.safe_ramp_ns, 0.0, 1.0)
                             : 1.0;
    const double remaining = 0.5 * (1.0 + std::cos(M_PI * phase));  // 1 -> 0, zero slope at both ends
    // The outputs are in [Tmin, Tmax] (reset and submit clamp): the ramp only goes down.
    for (int s = 0; s < kStringCount; ++s) {
      output_.tensions_n[s] = params_.command.tension_min_n + remaining * (safe_from_n_[s] - params_.command.tension_min_n);
    }
    output_.mode = ControlMode::hybrid;
    // A held object's stop fades out with the same ramp (a pause of a few
    // milliseconds under load must not let the fingers sink into it).
    output_.grasp_stop = safe_grasp_stop_;
    output_.grasp_stop.force_limit_n *= remaining;
    output_.grasp_stop.active = safe_grasp_stop_.active && remaining > 0.0;
    return output_;  // submit() sets the whole target again when commands return
  }
  const double max_step = params_.slew_rate_n_per_s * dt_s;
  bool limited = false;
  for (int s = 0; s < kStringCount; ++s) {
    const double step = target_.tensions_n[s] - output_.tensions_n[s];
    if (std::abs(step) > max_step) {
      limited = true;
      output_.tensions_n[s] += std::copysign(max_step, step);
    } else {
      output_.tensions_n[s] = target_.tensions_n[s];
    }
  }
  if (limited) ++counters_.cycles_slew_limited;
  output_.mode = target_.mode;
  output_.lengths_m = target_.lengths_m;
  output_.reference_stamp_ns = target_.reference_stamp_ns;
  output_.grasp_stop = target_.grasp_stop;
  return output_;
}

}  // namespace hx::cable_gateway
