// Lookup tables: the forward model F sampled over each finger's bend β,
// stored as a polyline in the finger's curve frame (the frame after the
// sensed-only joints, i.e. the parent of the first actuated joint) with the
// driver parameters as vertex attributes (seed 000, sections VI and VIII-B).
#pragma once

#include "hx/hand/hand_model.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hx::lookup {

struct LookupOptions {
  int samples = 128;                     ///< vertices per finger, >= 2, β uniform in [0, 1]
  bool joint_angle_attributes = false;   ///< also store every driven joint angle (rad) per vertex
};

/// One sampled curve. Attribute 0 is always β ("bend").
struct FingerCurve {
  std::vector<Eigen::Vector3d> points_curve;  ///< fingertip in the curve frame, one per vertex
  std::vector<std::string> attribute_names;   ///< size attribute_count
  int attribute_count = 1;
  std::vector<double> attributes;             ///< vertex-major: attributes[v * attribute_count + k]

  int vertex_count() const { return static_cast<int>(points_curve.size()); }
  int segment_count() const { return vertex_count() - 1; }
  double attribute(int vertex, int k) const {
    return attributes[static_cast<std::size_t>(vertex * attribute_count + k)];
  }
  double bend(int vertex) const { return attribute(vertex, 0); }
};

struct LookupTables {
  std::array<FingerCurve, hand::kFingerCount> fingers;
  LookupOptions options;
  hand::Side side = hand::Side::right;
  std::uint64_t model_hash = 0;  ///< HandModel::hash() the tables were built from
  std::uint64_t version = 0;     ///< hash of model_hash and options: changes whenever either does
};

/// Samples F for every finger (sensed-only DOFs do not enter: the curve frame
/// is after them). Throws std::invalid_argument for samples < 2.
LookupTables build_lookup_tables(const hand::HandModel& model, const LookupOptions& options = {});

/// Version of the tables that build_lookup_tables(model, options) would produce.
std::uint64_t lookup_version(const hand::HandModel& model, const LookupOptions& options);

/// Rebuilds `tables` when the model or the options changed; returns true when rebuilt.
bool rebuild_if_changed(const hand::HandModel& model, const LookupOptions& options, LookupTables& tables);

}  // namespace hx::lookup
