#include "hx/dexmo_gateway/command_safety.h"

#include "hx/core/config.h"


namespace hx::dexmo_gateway {

SafetyConfig load_safety_config(const ConfigNode& node) {
  node.expect_only_keys({"command_timeout_ms", "max_stiffness"});
  SafetyConfig c;
  c.command_timeout_ns =
      static_cast<std::int64_t>(node.get_in_range_or<double>("command_timeout_ms", 1.0, 10000.0, 100.0) * 1e6);
  c.max_stiffness = node.get_in_range_or<double>("max_stiffness", 0.0, 1.5, 1.5);
  return c;
}

CommandSafety::CommandSafety(const SafetyConfig& config) : config_(config) {}

bool CommandSafety::submit(std::int64_t now_ns, const GloveCommand& command) {
  last_check_ = check_glove_command(command, GloveCommandLimits{config_.max_stiffness}, accepted_);
  if (!last_check_.accepted) {
    ++counters_.commands_rejected_non_finite;
    return false;
  }
  counters_.values_clamped += last_check_.clamped_values;
  has_command_ = true;
  last_accept_ns_ = now_ns;
  ++counters_.commands_accepted;
  return true;
}

const GloveCommand& CommandSafety::output(std::int64_t now_ns) {
  const bool expired = !has_command_ || now_ns - last_accept_ns_ > config_.command_timeout_ns;
  if (expired && !timed_out_ && has_command_) ++counters_.timeouts;
  timed_out_ = expired;
  counters_.timed_out = expired;
  output_ = accepted_;
  if (timed_out_) {
    for (FingerCommand& f : output_.fingers) f.stiffness = 0.0;
  }
  return output_;
}

}  // namespace hx::dexmo_gateway
