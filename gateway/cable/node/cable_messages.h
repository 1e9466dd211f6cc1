// Conversions between the cable gateway library's types and hx/cable/{platform}/command
// (node side only: the library has no DDS). A plain field copy: every field
// is then checked once, by the command family's validation unit
// (hx/cable_gateway/command_validation.h), inside CommandGuard::submit.
#pragma once

#include "hx/cablePubSubTypes.h"
#include "hx/cable_gateway/cable_driver.h"

namespace hx::cable_gateway {

/// Every field of hx/cable/{platform}/command the gateway uses, copied as it came
/// (the mode octet is copied raw, so that an unknown value is rejected by
/// the check rather than mapped to a known one). Never allocates.
void from_message(const hx::CableCommand& message, CableSetpoint& out);

}  // namespace hx::cable_gateway
