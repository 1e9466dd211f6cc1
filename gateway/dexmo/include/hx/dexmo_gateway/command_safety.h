// Safety filter between the lookup service's commands and the driver:
// every field checked by the glove command's validation unit
// (command_validation.h: γ clamped to [0, 1], stiffness to [0, a_max], a
// command with a non-finite value or an unknown direction rejected, the
// previous command kept, and counted); when no command was accepted for
// longer than the timeout, every finger's stiffness goes to 0 (flagged and
// counted). Before the first command the output is stiffness 0.
#pragma once

#include "hx/core/device.h"
#include "hx/dexmo_gateway/command_validation.h"
#include "hx/dexmo_gateway/glove_types.h"

#include <cstdint>

namespace hx {
class ConfigNode;
}

namespace hx::dexmo_gateway {

struct SafetyConfig {
  std::int64_t command_timeout_ns = 100'000'000;
  double max_stiffness = 1.5;
};
/// Parses the `safety:` section (command_timeout_ms, max_stiffness).
SafetyConfig load_safety_config(const ConfigNode& node);

/// The gateway's counters (one struct for every gateway, hx/core/device.h).
using SafetyCounters = hx::DeviceCounters;

class CommandSafety {
 public:
  explicit CommandSafety(const SafetyConfig& config);
  /// Checks (check_glove_command) and stores a command; false when rejected
  /// (last_check() names the field).
  bool submit(std::int64_t now_ns, const GloveCommand& command);
  const CheckResult& last_check() const { return last_check_; }
  /// The command to send now (stiffness 0 everywhere after a timeout).
  const GloveCommand& output(std::int64_t now_ns);
  bool timed_out() const { return timed_out_; }
  const SafetyCounters& counters() const { return counters_; }

 private:
  SafetyConfig config_;
  GloveCommand accepted_{};
  GloveCommand output_{};
  bool has_command_ = false;
  bool timed_out_ = true;
  std::int64_t last_accept_ns_ = 0;
  SafetyCounters counters_;
  CheckResult last_check_;
};

}  // namespace hx::dexmo_gateway
