// The Dexmo gateway's driver plugins (hx/core/driver_plugin.h): what a glove
// driver is built with, and the macro that makes a shared object of it.
//
//   class MyGlove final : public hx::dexmo_gateway::GloveDriver {
//    public:
//     explicit MyGlove(hx::dexmo_gateway::GloveDriverContext& context);
//     ...configure / activate / read / write / deactivate (hx/core/device.h)
//   };
//   HX_DEXMO_DRIVER_PLUGIN(MyGlove, "my_glove")
//
// and in the gateway file:  driver: {plugin: libmy_glove.so, ...its settings}
// (docs/drivers.md).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "hx/core/driver_plugin.h"
#include "hx/dexmo_gateway/glove_driver.h"

namespace hx::dexmo_gateway {

/// What the gateway gives a glove driver at construction (nothing yet: the
/// glove's settings are its section's).
struct GloveDriverContext {
  std::uint32_t reserved = 0;
};

struct GloveDriverKind {
  using Interface = GloveDriver;
  using Context = GloveDriverContext;
  static constexpr const char* kName = "dexmo";
};

/// The drivers hx_dexmo_gateway has built in (`driver: sim`), registered as plugins are.
const std::vector<hx::BuiltinDriver>& builtin_glove_drivers();

}  // namespace hx::dexmo_gateway

/// The entry point of a glove driver plugin (one per shared object).
#define HX_DEXMO_DRIVER_PLUGIN(DRIVER, NAME) HX_DRIVER_PLUGIN(::hx::dexmo_gateway::GloveDriverKind, DRIVER, NAME, 0u)
/// ... of a simulated glove (--hand-from-platform allowed).
#define HX_DEXMO_SIM_DRIVER_PLUGIN(DRIVER, NAME) \
  HX_DRIVER_PLUGIN(::hx::dexmo_gateway::GloveDriverKind, DRIVER, NAME, HX_DRIVER_SIMULATED)
