#include "hx/cable_gateway/driver_plugin.h"

#include "hx/cable_gateway/sim_driver.h"

namespace hx::cable_gateway {

namespace {

/// The simulation, built from the gateway's context as a plugin's driver is.
class BuiltinSimDriver final : public CableDriver {
 public:
  explicit BuiltinSimDriver(CableDriverContext& context) : sim_(*context.platform, std::move(context.sim_trajectory)) {}
  ConfigureResult configure(const hx::ConfigNode& section) override { return sim_.configure(section); }
  DriverStatus activate(std::int64_t now_ns) override { return sim_.activate(now_ns); }
  DriverStatus read(std::int64_t now_ns, CableReading& reading) override { return sim_.read(now_ns, reading); }
  DriverStatus write(std::int64_t now_ns, const CableSetpoint& setpoint) override { return sim_.write(now_ns, setpoint); }
  DriverStatus deactivate(std::int64_t now_ns) override { return sim_.deactivate(now_ns); }
  const SimDiagnostics* ground_truth() const override { return sim_.ground_truth(); }

 private:
  SimCableDriver sim_;
};

const hx_driver_info* sim_entry() {
  return hx::driver_info<CableDriverKind, BuiltinSimDriver>("sim", HX_DRIVER_SIMULATED);
}

}  // namespace

const std::vector<hx::BuiltinDriver>& builtin_cable_drivers() {
  static const std::vector<hx::BuiltinDriver> drivers = {{"sim", &sim_entry}};
  return drivers;
}

std::unique_ptr<hx::ContainedDriver<CableDriver>> load_cable_driver(const hx::DriverSource& source,
                                                                    CableDriverContext& context) {
  return hx::load_driver<CableDriverKind>(source, builtin_cable_drivers(), context, "hx_cable_gateway");
}

}  // namespace hx::cable_gateway
