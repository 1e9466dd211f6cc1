// Conversions between the tension library's types and the hx/cable/* topic
// types (node side only: the library has no DDS). Plain field copies: the
// request is then checked once, by check_wrench_request
// (hx/tension/wrench_request.h); the command, by the cable gateway's
// check_cable_command.
#pragma once

#include "hx/cablePubSubTypes.h"
#include "hx/tension/platform_solver.h"
#include "hx/tension/wrench_request.h"

namespace hx::tension {

/// Every field of hx/cable/{platform}/wrench_request the solver uses, copied as it came.
void from_message(const hx::WrenchRequest& message, WrenchRequest& out);

/// A grasp stop as hx/cable/{platform}/command and hx/cable/{platform}/wrench_request carry it.
void to_message(const GraspStopParams& stop, hx::CableGraspStop& out);

/// What hx/cable/{platform}/command carries of an answer: tensions, reference lengths,
/// the grasp stop and its terms, feasibility, mode hybrid. The fields that
/// say which state and wrench it answers are the node's to set.
void to_message(const TensionAnswer& answer, hx::CableCommand& out);

}  // namespace hx::tension
