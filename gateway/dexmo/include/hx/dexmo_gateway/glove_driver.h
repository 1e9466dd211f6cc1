// Driver interface of the glove: the device lifecycle every gateway shares
// (hx/core/device.h: configure → activate → read / write each cycle →
// deactivate), on the glove's reading and command types.
#pragma once

#include "hx/core/device.h"
#include "hx/core/driver_plugin.h"
#include "hx/dexmo_gateway/glove_types.h"

#include <cstdint>
#include <memory>

namespace hx::dexmo_gateway {

using hx::ConfigureResult;
using hx::DriverStatus;

/// What only a simulated glove knows: each finger's true (unquantized) bend
/// and the torque the device applied in the last step.
struct GloveTruth {
  std::array<double, kFingerCount> bend{};
  std::array<double, kFingerCount> device_torque_nm{};
};

/// What a simulated glove takes from the simulated world: whether its
/// wearer closes the hand toward each finger's goal (true from the start) or
/// holds the fingers open (the glove on the platform waits for the end of the
/// hand's reach: sim_person.h).
struct GloveSimInput {
  bool wearer_closing = true;
};

/// A glove driver. activate() starts with every finger at stiffness 0;
/// write() hands a command to the device (which may latch it at its own
/// rate); deactivate() leaves every finger without force.
using GloveDriver = hx::DeviceDriver<GloveReading, GloveCommand, GloveTruth, GloveSimInput>;

/// Loads the driver named by `driver:` (`sim`, built in, with the file's
/// `sim:` section; or `{plugin: FILE, ...its settings}`: hx/core/driver_plugin.h)
/// and configures it with its section. Throws hx::ConfigError (file:line, or
/// the plugin's file and why it was refused) for a bad configuration.
std::unique_ptr<hx::ContainedDriver<GloveDriver>> make_glove_driver(const ConfigNode& root);

}  // namespace hx::dexmo_gateway
