// Conversions between the lookup library's types and the hx/lookup/* and
// hx/scene/{glove}/curve_hits topic types (node side only: the library has no DDS).
// Geometry (Pose, Vector3) converts with hx/core/msg_eigen.h.
#pragma once

#include "hx/core/msg_eigen.h"
#include "hx/lookupPubSubTypes.h"
#include "hx/scenePubSubTypes.h"
#include "hx/lookup/lookup_table.h"
#include "hx/lookup/world_query.h"

#include <Eigen/Geometry>

namespace hx::lookup {

/// Tables to hx::LookupTables (palm_from_curve and the power-grasp radius per
/// finger are given by the caller, from the hand model). Throws
/// std::invalid_argument when a curve exceeds the topic's bounds.
void to_message(const LookupTables& tables, const std::array<Eigen::Isometry3d, hand::kFingerCount>& palm_from_curve,
                const std::array<double, hand::kFingerCount>& power_grasp_radius_m, hx::LookupTables& out);
/// hx::LookupTables back to tables (version = model_version). Throws
/// std::invalid_argument for a malformed sample (no beta first, sizes disagree).
LookupTables from_message(const hx::LookupTables& message);

}  // namespace hx::lookup
