#include "hx/dexmo_gateway/driver_plugin.h"

#include "hx/core/config.h"
#include "hx/dexmo_gateway/sim_glove.h"

namespace hx::dexmo_gateway {

namespace {

/// The simulated glove and wearer, built from the gateway's context as a plugin's driver is.
class BuiltinSimGlove final : public GloveDriver {
 public:
  explicit BuiltinSimGlove(GloveDriverContext&) : sim_(SimGloveConfig{}) {}
  ConfigureResult configure(const ConfigNode& section) override { return sim_.configure(section); }
  DriverStatus activate(std::int64_t now_ns) override { return sim_.activate(now_ns); }
  DriverStatus read(std::int64_t now_ns, GloveReading& reading) override { return sim_.read(now_ns, reading); }
  DriverStatus write(std::int64_t now_ns, const GloveCommand& command) override { return sim_.write(now_ns, command); }
  DriverStatus deactivate(std::int64_t now_ns) override { return sim_.deactivate(now_ns); }
  const GloveTruth* ground_truth() const override { return sim_.ground_truth(); }
  GloveSimInput* sim_input() override { return sim_.sim_input(); }

 private:
  SimGlove sim_;
};

const hx_driver_info* sim_entry() {
  return hx::driver_info<GloveDriverKind, BuiltinSimGlove>("sim", HX_DRIVER_SIMULATED);
}

}  // namespace

const std::vector<hx::BuiltinDriver>& builtin_glove_drivers() {
  static const std::vector<hx::BuiltinDriver> drivers = {{"sim", &sim_entry}};
  return drivers;
}

std::unique_ptr<hx::ContainedDriver<GloveDriver>> make_glove_driver(const ConfigNode& root) {
  hx::DriverSource source;
  const ConfigNode section = hx::parse_driver_key(root.child("driver"), root, builtin_glove_drivers(), source);
  GloveDriverContext context;
  std::unique_ptr<hx::ContainedDriver<GloveDriver>> driver =
      hx::load_driver<GloveDriverKind>(source, builtin_glove_drivers(), context, "hx_dexmo_gateway");
  const ConfigureResult configured = driver->configure(section);
  if (!configured.ok)
    throw ConfigError(source.where + ": " + driver->label() + ": configure failed: " + configured.message);
  return driver;
}

}  // namespace hx::dexmo_gateway
