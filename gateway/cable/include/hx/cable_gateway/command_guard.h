// Safety of the cable gateway: every tension command that reaches the
// actuating units passes through here.
//  - every field is checked by the command family's validation unit
//    (command_validation.h): a command with a non-finite value or an unknown
//    mode is rejected and counted, and the last good one is kept; every
//    value outside its documented range is clamped (counted per value)
//  - the output moves towards the target at most slew_rate_n_per_s
//  - when no good command arrived for longer than command_timeout_ns, every
//    string ramps to Tmin (minimum taut tension, hybrid mode, no grasp stop)
//    along a raised-cosine ramp of safe_ramp_ns from where it was (timed
//    from the expiry of the timeout, not from the cycle that noticed it; a
//    grasp stop's force limit follows the same ramp to 0); flagged
//    and counted. Why a smooth ramp of fixed length and not the slew limit:
//    a string and its motor pulley are a spring-mass (EA / l against the
//    reflected inertia: ~150 Hz, period ~6.6 ms at 0.5 m). A release much
//    shorter than that period throws the pulley outward, the string goes
//    slack and snaps taut again (measured: 0 N, then 5-7 N spikes for ~30 ms
//    after a 3 ms release of 10 N). A raised cosine lasting about one period
//    leaves almost no residual swing over the platform's range of lengths.
#pragma once

#include <cstdint>

#include "hx/cable_gateway/cable_driver.h"
#include "hx/cable_gateway/command_validation.h"

namespace hx::cable_gateway {

struct SafetyParams {
  CableCommandLimits command;  // Tmin, Tmax and every other field's range
  double slew_rate_n_per_s = 3000.0;  // (30 - 1) N in < 10 ms
  std::int64_t command_timeout_ns = 5'000'000;
  std::int64_t safe_ramp_ns = 7'000'000;  // timeout + ramp = 12 ms to Tmin
};

/// Reads a `safety` section; the command limits come from the platform
/// geometry, the grasp stop's gain limits optionally from `grasp_stop_limits`.
SafetyParams load_safety_params(const hx::ConfigNode& node, const tension::Geometry& geometry);

using SafetyCounters = hx::DeviceCounters;

class CommandGuard {
 public:
  explicit CommandGuard(const SafetyParams& params) : params_(params) {}

  /// Command = state: the output starts at the measured tensions (clamped)
  /// and the timeout clock starts at now_ns.
  void reset(const StringArray& measured_tensions_n, std::int64_t now_ns);
  /// A new command, checked field by field (check_cable_command); false
  /// (and counted) when rejected. The result of the last check stays
  /// readable (last_check(): which field rejected it).
  bool submit(const CableSetpoint& command, std::int64_t now_ns);
  const CheckResult& last_check() const { return last_check_; }
  /// The setpoint for the cycle at now_ns.
  const CableSetpoint& update(std::int64_t now_ns);

  const SafetyCounters& counters() const { return counters_; }
  const SafetyParams& params() const { return params_; }

 private:
  SafetyParams params_;
  CableSetpoint target_;
  CableSetpoint output_;
  std::int64_t last_command_ns_ = 0;
  std::int64_t last_update_ns_ = 0;
  std::int64_t safe_start_ns_ = 0;  // when the ramp to Tmin began
  StringArray safe_from_n_{};       // the output tensions then
  GraspStop safe_grasp_stop_;       // and the grasp stop (its force limit ramps down too)
  SafetyCounters counters_;
  CheckResult last_check_;
};

}  // namespace hx::cable_gateway
