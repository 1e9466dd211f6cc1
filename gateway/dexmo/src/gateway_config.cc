#include "hx/dexmo_gateway/gateway_config.h"

#include "hx/core/config.h"

namespace hx::dexmo_gateway {

GatewayConfig load_gateway_config(const std::string& path) {
  const ConfigNode root = load_config(path);
  root.expect_only_keys({"driver", "side", "loop_rate_hz", "safety", "sim", "driver_budget"});
  GatewayConfig c;
  const std::string side = root.get_or<std::string>("side", "right");
  if (side == "left") c.side = hand::Side::left;
  else if (side != "right") root.child("side").fail("expected 'right' or 'left', got '" + side + "'");
  c.loop_rate_hz = root.get_in_range_or<double>("loop_rate_hz", 1.0, 10000.0, 100.0);
  if (auto safety = root.optional_child("safety")) c.safety = load_safety_config(*safety);
  const std::optional<ConfigNode> budget = root.optional_child("driver_budget");
  c.driver_budget = load_driver_budget(budget ? &*budget : nullptr, c.loop_rate_hz);
  c.driver = make_glove_driver(root);
  return c;
}

}  // namespace hx::dexmo_gateway
