// The cable gateway's library core: one driver behind the safety guard.
// The node (main.cc, DDS) calls submit_command() when an hx/cable/{platform}/command
// sample arrives (on its own thread, see conventions.md 9) and cycle() at
// cycle_rate_hz, publishing the reading as hx/cable/{platform}/state.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "hx/cable_gateway/cable_driver.h"
#include "hx/cable_gateway/command_guard.h"
#include "hx/core/driver_health.h"
#include "hx/core/driver_plugin.h"

namespace hx::cable_gateway {

struct GatewayConfig {
  Platform platform;
  SafetyParams safety;
  double cycle_rate_hz = 1000.0;
  std::string driver_name;          // "sim", or the plugin's file (for messages)
  hx::ConfigNode driver_section;    // the top-level section of a built-in, or the plugin's driver: mapping
  hx::DriverSource driver;          // built-in or plugin (hx/core/driver_plugin.h)
  hx::DriverBudget driver_budget;   // gateway.driver_budget (hx/core/driver_health.h)
  /// clock: lockstep (sim driver only). The gateway's clock is the
  /// simulation's: while commands flow, each cycle waits (up to
  /// lockstep_wait_ns of wall time) for the command answering the previous
  /// state, and the cycle's time (guard, stamps) is start + cycles * period.
  /// A stalled host then pauses the simulated device instead of starving its
  /// loop; closed-loop physics (the scenario tests) do not depend on the
  /// machine's load. clock: realtime (the default) is a real device's clock.
  bool lockstep = false;
  std::int64_t lockstep_wait_ns = 100'000'000;
};

/// Reads config/cable/gateway.yaml: `gateway: {platform, driver,
/// cycle_rate_hz, clock, lockstep_wait_ms, safety, driver_budget}` and the driver's section
/// (`driver: sim` and a top-level `sim:`, or `driver: {plugin: FILE, ...its settings}`, the plugin
/// found now). The platform path is relative to the gateway file. Throws hx::ConfigError naming file:line.
GatewayConfig load_gateway_config(const std::string& path);

/// "sim" -> SimCableDriver on `platform`; nullptr for an unknown name. The
/// library's own tests and fuzzers; the gateway loads its driver through
/// load_cable_driver (hx/cable_gateway/driver_plugin.h).
std::unique_ptr<CableDriver> make_driver(const std::string& name, const Platform& platform);

struct CycleResult {
  DriverStatus read_status = DriverStatus::not_configured;
  DriverStatus write_status = DriverStatus::not_configured;
  bool ok() const { return read_status == DriverStatus::ok && write_status == DriverStatus::ok; }
};

class CableGateway {
 public:
  /// A position reference older than this is not moved on further (the
  /// command timeout ends position control well before).
  static constexpr double kMaxReferenceAgeS = 0.02;
  /// Takes ownership of a driver (configured by configure()).
  CableGateway(std::unique_ptr<CableDriver> driver, const SafetyParams& safety);
  CableGateway(const CableGateway&) = delete;
  CableGateway& operator=(const CableGateway&) = delete;

  /// Configures and activates the driver, reads the state once and starts
  /// the guard with command = state at now_ns.
  ConfigureResult configure(const hx::ConfigNode& driver_section, std::int64_t now_ns);
  /// The two halves of configure(): the driver's configure() (a bad file:
  /// the configuration error of the gateway), then activate and the first
  /// read (a device that does not start: a fault, started again).
  ConfigureResult configure_driver(const hx::ConfigNode& driver_section) { return driver_->configure(driver_section); }
  ConfigureResult activate(std::int64_t now_ns);
  /// The device's safe output (every string at Tmin) before the process exits.
  DriverStatus deactivate(std::int64_t now_ns) { return driver_->deactivate(now_ns); }
  /// The inner loop's mode (the gateway's --mode; default hybrid). A
  /// command's own mode is checked (a known value) but not obeyed: which
  /// loop runs the units is the gateway's choice, and the safe state is
  /// always hybrid.
  void set_mode(ControlMode mode) { mode_ = mode; }
  /// A command from the tension solver, checked field by field; false when
  /// rejected (guard().last_check() names the field).
  bool submit_command(const CableSetpoint& command, std::int64_t now_ns) { return guard_.submit(command, now_ns); }
  const CommandGuard& guard() const { return guard_; }
  /// One cycle: read the units into `reading`, then write the guarded
  /// setpoint. Never throws, never allocates.
  CycleResult cycle(std::int64_t now_ns, CableReading& reading);

  const SafetyCounters& safety_counters() const { return guard_.counters(); }
  /// The setpoint written in the last cycle (after the guard).
  const CableSetpoint& last_setpoint() const { return last_setpoint_; }
  CableDriver& driver() { return *driver_; }

 private:
  std::unique_ptr<CableDriver> driver_;
  CommandGuard guard_;
  CableSetpoint last_setpoint_;
  ControlMode mode_ = ControlMode::hybrid;
};

}  // namespace hx::cable_gateway
