// The cable gateway's driver plugins (hx/core/driver_plugin.h): what a
// driver of the 8 actuating units is built with, and the macro that makes a
// shared object of it.
//
//   class MyUnits final : public hx::cable_gateway::CableDriver {
//    public:
//     explicit MyUnits(hx::cable_gateway::CableDriverContext& context);  // context.platform: the geometry
//     ...configure / activate / read / write / deactivate (hx/core/device.h)
//   };
//   HX_CABLE_DRIVER_PLUGIN(MyUnits, "my_units")
//
// and in the gateway file:  gateway: {driver: {plugin: libmy_units.so, ...its settings}}
// (docs/drivers.md, examples/cable_driver/).
#pragma once

#include <memory>

#include "hx/cable_gateway/cable_driver.h"
#include "hx/cable_gateway/hand_trajectory.h"
#include "hx/core/driver_plugin.h"

namespace hx::cable_gateway {

/// What the gateway gives a cable driver at construction.
struct CableDriverContext {
  /// The platform of config/cable/platform.yaml (frame, Tmin/Tmax, grasp
  /// radius, encoder): valid for the driver's lifetime.
  const Platform* platform = nullptr;
  /// hx_cable_gateway --trajectory: the simulated hand's trajectory, for a
  /// simulated driver to take (HX_DRIVER_SIMULATED); null otherwise.
  std::unique_ptr<HandTrajectory> sim_trajectory;
};

struct CableDriverKind {
  using Interface = CableDriver;
  using Context = CableDriverContext;
  static constexpr const char* kName = "cable";
};

/// The drivers hx_cable_gateway has built in (`driver: sim`), registered
/// as plugins are.
const std::vector<hx::BuiltinDriver>& builtin_cable_drivers();

/// The driver of a gateway file (load_gateway_config's driver source), created
/// on `context` and not yet configured. Throws hx::ConfigError naming the
/// file and the reason (cannot load, no entry point, another version or
/// kind, a factory that failed).
std::unique_ptr<hx::ContainedDriver<CableDriver>> load_cable_driver(const hx::DriverSource& source,
                                                                    CableDriverContext& context);

}  // namespace hx::cable_gateway

/// The entry point of a cable driver plugin (one per shared object).
#define HX_CABLE_DRIVER_PLUGIN(DRIVER, NAME) HX_DRIVER_PLUGIN(::hx::cable_gateway::CableDriverKind, DRIVER, NAME, 0u)
/// ... of a simulated platform (lockstep clock and --trajectory allowed).
#define HX_CABLE_SIM_DRIVER_PLUGIN(DRIVER, NAME) \
  HX_DRIVER_PLUGIN(::hx::cable_gateway::CableDriverKind, DRIVER, NAME, HX_DRIVER_SIMULATED)
