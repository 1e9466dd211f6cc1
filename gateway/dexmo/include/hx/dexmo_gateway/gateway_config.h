// The glove gateway's configuration file (config/glove/sim.yaml): the
// driver and its section, the hand side, the loop rate and the command safety.
#pragma once

#include <memory>
#include <string>

#include "hx/dexmo_gateway/command_safety.h"
#include "hx/core/driver_health.h"
#include "hx/dexmo_gateway/glove_driver.h"
#include "hx/hand/hand_model.h"

namespace hx::dexmo_gateway {

struct GatewayConfig {
  std::unique_ptr<hx::ContainedDriver<GloveDriver>> driver;  // loaded and configured from the file
  hx::DriverBudget driver_budget;  // driver_budget: {cycle_us, overruns_to_fault} (hx/core/driver_health.h)
  SafetyConfig safety;
  hand::Side side = hand::Side::right;
  double loop_rate_hz = 100.0;
};

/// Reads a gateway file: `driver`, `side`, `loop_rate_hz`, `safety`, `driver_budget` and the
/// driver's own section. Throws hx::ConfigError naming file:line:key. The
/// node and tests/fuzz/fuzz_glove_gateway_yaml.cc both call it.
GatewayConfig load_gateway_config(const std::string& path);

}  // namespace hx::dexmo_gateway
