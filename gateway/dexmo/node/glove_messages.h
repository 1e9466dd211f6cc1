// Conversions between the glove gateway library's types and hx/glove/{glove}/command
// (node side only: the library has no DDS). A plain field copy: every field
// is then checked once, by check_glove_command
// (hx/dexmo_gateway/command_validation.h), inside CommandSafety::submit.
#pragma once

#include "hx/dexmo_gateway/glove_types.h"
#include "hx/glovePubSubTypes.h"

namespace hx::dexmo_gateway {

/// Every field of hx/glove/{glove}/command, copied as it came (the direction octet
/// raw, so that an unknown value is rejected by the check rather than mapped
/// to a known one).
void from_message(const hx::GloveCommand& message, GloveCommand& out);

}  // namespace hx::dexmo_gateway
