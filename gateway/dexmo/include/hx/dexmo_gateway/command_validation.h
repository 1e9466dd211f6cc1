// The validation unit of the glove command family: every field of a glove
// command is checked here, once, by CommandSafety::submit (the gateway's
// only entry for commands).
//
//   field (per finger)   non-finite   range (clamped, counted)
//   target_bend          reject       [0, 1]        (γ, normalised like the sensor)
//   stiffness            reject       [0, a_max]    (a; a_max 1.5, the Dexmo API's
//                                                    range fitted in seed 000, eq. 1)
//   direction            reject when not palmar / dorsal
//   enabled              (a boolean: any value is valid)
#pragma once

#include "hx/core/field_check.h"
#include "hx/dexmo_gateway/glove_types.h"

namespace hx::dexmo_gateway {

struct GloveCommandLimits {
  double max_stiffness = 1.5;
};

/// Checks every field of `in`; when accepted, `out` holds the clamped
/// command. `out` is untouched when rejected. Never allocates.
CheckResult check_glove_command(const GloveCommand& in, const GloveCommandLimits& limits, GloveCommand& out);

}  // namespace hx::dexmo_gateway
