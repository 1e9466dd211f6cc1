// Conversions between the tension library's types and the hx/cable/* topic
// types (node side only: the library has no DDS). Plain field copies: the
// request is then checked once, by check_wrench_request
// (hx/tension/wrench_request.h).
#pragma once

#include "hx/cablePubSubTypes.h"
#include "hx/tension/wrench_request.h"

namespace hx::tension {

/// Every field of hx/cable/wrench_request the solver uses, copied as it came.
void from_message(const hx::WrenchRequest& message, WrenchRequest& out);

}  // namespace hx::tension
