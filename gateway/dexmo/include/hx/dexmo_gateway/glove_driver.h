// Device driver interface (ros2_control SystemInterface style): construct
// from a validated configuration, start() opens the link with command =
// state (no force), then read() / write() each cycle return a status and never
// throw. A driver owns hardware: copying is deleted.
#pragma once

#include "hx/dexmo_gateway/glove_types.h"

#include <cstdint>
#include <memory>

namespace hx {
class ConfigNode;
}

namespace hx::dexmo_gateway {

enum class DriverStatus { ok, not_started, error };
const char* to_string(DriverStatus status);

class GloveDriver {
 public:
  GloveDriver() = default;
  virtual ~GloveDriver() = default;
  GloveDriver(const GloveDriver&) = delete;
  GloveDriver& operator=(const GloveDriver&) = delete;

  /// Opens the device at time now_ns; every finger starts with stiffness 0.
  virtual DriverStatus start(std::int64_t now_ns) = 0;
  /// Latest sensor state at now_ns (monotonic clock).
  virtual DriverStatus read(std::int64_t now_ns, GloveReading& reading) = 0;
  /// Hands a command to the device (the device may latch it at its own rate).
  virtual DriverStatus write(std::int64_t now_ns, const GloveCommand& command) = 0;
};

/// Builds the driver named by `driver:` (only "sim" is built in). Throws
/// hx::ConfigError (file:line) for a bad configuration.
std::unique_ptr<GloveDriver> make_glove_driver(const ConfigNode& root);

}  // namespace hx::dexmo_gateway
