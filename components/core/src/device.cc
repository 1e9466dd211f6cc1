#include "hx/core/device.h"

namespace hx {

const char* to_string(DriverStatus status) {
  switch (status) {
    case DriverStatus::ok: return "ok";
    case DriverStatus::not_configured: return "not_configured";
    case DriverStatus::invalid_command: return "invalid_command";
    case DriverStatus::hardware_error: return "hardware_error";
  }
  return "unknown";
}

}  // namespace hx
