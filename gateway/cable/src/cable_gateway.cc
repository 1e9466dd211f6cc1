#include "hx/cable_gateway/cable_gateway.h"

#include <algorithm>

#include "hx/cable_gateway/driver_plugin.h"
#include "hx/cable_gateway/sim_driver.h"

namespace hx::cable_gateway {

Platform load_platform(const hx::ConfigNode& node) {
  Platform platform;
  platform.geometry = tension::load_geometry(node);
  platform.encoder = tension::load_length_encoder(node);
  return platform;
}

GatewayConfig load_gateway_config(const std::string& path) {
  const hx::ConfigNode root = hx::load_config(path);
  const hx::ConfigNode gateway = root.child("gateway");
  gateway.expect_only_keys(
      {"platform", "driver", "cycle_rate_hz", "clock", "lockstep_wait_ms", "safety", "driver_budget"});
  const std::string platform_path = hx::resolve_relative_to(path, gateway.get<std::string>("platform"));
  const hx::ConfigNode platform_node = hx::load_config(platform_path);
  Platform platform = load_platform(platform_node);
  hx::DriverSource source;
  const hx::ConfigNode driver_section = hx::parse_driver_key(gateway.child("driver"), root, builtin_cable_drivers(), source);
  const std::string driver_name = source.builtin.empty() ? source.plugin_path : source.builtin;
  GatewayConfig config{platform,
                       gateway.has("safety") ? load_safety_params(gateway.child("safety"), platform.geometry)
                                             : load_safety_params(hx::parse_config("{}", path), platform.geometry),
                       gateway.get_in_range_or<double>("cycle_rate_hz", 10.0, 10000.0, 1000.0), driver_name,
                       driver_section, source, hx::DriverBudget{}};
  const std::optional<hx::ConfigNode> budget = gateway.optional_child("driver_budget");
  config.driver_budget = hx::load_driver_budget(budget ? &*budget : nullptr, config.cycle_rate_hz);
  const std::string clock = gateway.get_or<std::string>("clock", "realtime");
  if (clock != "realtime" && clock != "lockstep")
    gateway.child("clock").fail("unknown clock '" + clock + "' (known: realtime, lockstep)");
  config.lockstep = clock == "lockstep";
  config.lockstep_wait_ns =
      static_cast<std::int64_t>(gateway.get_in_range_or<double>("lockstep_wait_ms", 1.0, 10000.0, 100.0) * 1e6);
  return config;
}

std::unique_ptr<CableDriver> make_driver(const std::string& name, const Platform& platform) {
  if (name == "sim") return std::make_unique<SimCableDriver>(platform);
  return nullptr;
}

CableGateway::CableGateway(std::unique_ptr<CableDriver> driver, const SafetyParams& safety)
    : driver_(std::move(driver)), guard_(safety) {}

ConfigureResult CableGateway::configure(const hx::ConfigNode& driver_section, std::int64_t now_ns) {
  ConfigureResult result = configure_driver(driver_section);
  if (!result.ok) return result;
  return activate(now_ns);
}

ConfigureResult CableGateway::activate(std::int64_t now_ns) {
  const DriverStatus activated = driver_->activate(now_ns);
  if (activated != DriverStatus::ok)
    return {false, std::string("driver: activate failed: ") + hx::to_string(activated)};
  CableReading reading;
  const DriverStatus read = driver_->read(now_ns, reading);
  if (read != DriverStatus::ok) return {false, std::string("driver: first read failed: ") + hx::to_string(read)};
  guard_.reset(reading.tensions_n, now_ns);
  last_setpoint_ = guard_.update(now_ns);
  return {true, ""};
}

CycleResult CableGateway::cycle(std::int64_t now_ns, CableReading& reading) {
  CycleResult result;
  result.read_status = driver_->read(now_ns, reading);
  last_setpoint_ = guard_.update(now_ns);
  // The safe state is tension control at Tmin: a position reference from a
  // command that no longer comes would be stale.
  last_setpoint_.mode = guard_.counters().timed_out ? ControlMode::hybrid : mode_;
  last_setpoint_.reference_age_s =
      last_setpoint_.reference_stamp_ns > 0
          ? std::clamp((now_ns - last_setpoint_.reference_stamp_ns) * 1e-9, 0.0, kMaxReferenceAgeS)
          : 0.0;
  result.write_status = driver_->write(now_ns, last_setpoint_);
  return result;
}

}  // namespace hx::cable_gateway
