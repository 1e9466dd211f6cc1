#include "hx/cable_gateway/command_guard.h"

#include <algorithm>
#include <cmath>

namespace hx::cable_gateway {

SafetyParams load_safety_params(const hx::ConfigNode& node, const tension::Geometry& geometry) {
  node.expect_only_keys({"slew_rate_n_per_s", "command_timeout_ms", "safe_ramp_ms"});
  SafetyParams p;
  p.tension_min_n = geometry.tension_min_n;
  p.tension_max_n = geometry.tension_max_n;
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
    const double t = std::isfinite(measured_tensions_n[s]) ? measured_tensions_n[s] : params_.tension_min_n;
    output_.tensions_n[s] = std::clamp(t, params_.tension_min_n, params_.tension_max_n);
  }
  target_ = output_;
  last_command_ns_ = now_ns;
  last_update_ns_ = now_ns;
  counters_ = SafetyCounters{};
}

bool CommandGuard::submit(const CableSetpoint& command, std::int64_t now_ns) {
  const bool uses_lengths = command.mode == ControlMode::position_only;
  for (int s = 0; s < kStringCount; ++s) {
    if (!std::isfinite(command.tensions_n[s]) || (uses_lengths && !std::isfinite(command.lengths_m[s]))) {
      ++counters_.commands_rejected_non_finite;
      return false;
    }
  }
  const GraspStop& stop = command.grasp_stop;
  if (stop.active) {
    bool finite = std::isfinite(stop.radius_m) && std::isfinite(stop.stiffness_n_per_m) &&
                  std::isfinite(stop.damping_n_s_per_m) && std::isfinite(stop.force_limit_n) &&
                  std::isfinite(stop.reference_radius_m);
    for (int s = 0; s < kStringCount; ++s) {
      finite = finite && std::isfinite(stop.reference_lengths_m[s]) && std::isfinite(stop.radius_per_length[s]) &&
               std::isfinite(stop.tension_per_grasp_n[s]);
    }
    if (!finite) {
      ++counters_.commands_rejected_non_finite;
      return false;
    }
  }
  target_.mode = command.mode;
  target_.lengths_m = command.lengths_m;
  target_.grasp_stop = stop;
  if (stop.active) {  // a stop only adds tension: bounded like the tensions themselves
    GraspStop& bounded = target_.grasp_stop;
    bounded.stiffness_n_per_m = std::max(0.0, bounded.stiffness_n_per_m);
    bounded.damping_n_s_per_m = std::max(0.0, bounded.damping_n_s_per_m);
    bounded.force_limit_n = std::clamp(bounded.force_limit_n, 0.0, params_.tension_max_n);
    for (double& d : bounded.tension_per_grasp_n) d = std::max(0.0, d);
  }
  for (int s = 0; s < kStringCount; ++s) {
    const double t = command.tensions_n[s];
    if (t < params_.tension_min_n || t > params_.tension_max_n) ++counters_.values_clamped;
    target_.tensions_n[s] = std::clamp(t, params_.tension_min_n, params_.tension_max_n);
  }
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
      output_.tensions_n[s] = params_.tension_min_n + remaining * (safe_from_n_[s] - params_.tension_min_n);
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
  output_.grasp_stop = target_.grasp_stop;
  return output_;
}

}  // namespace hx::cable_gateway
