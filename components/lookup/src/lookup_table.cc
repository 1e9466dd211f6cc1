#include "hx/lookup/lookup_table.h"

#include "hx/hand/forward_kinematics.h"

#include <stdexcept>

namespace hx::lookup {

std::uint64_t lookup_version(const hand::HandModel& model, const LookupOptions& options) {
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&h](std::uint64_t value) {
    for (int i = 0; i < 8; ++i) {
      h ^= (value >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  mix(model.hash());
  mix(static_cast<std::uint64_t>(options.samples));
  mix(options.joint_angle_attributes ? 1u : 0u);
  return h;
}

LookupTables build_lookup_tables(const hand::HandModel& model, const LookupOptions& options) {
  if (options.samples < 2) throw std::invalid_argument("lookup: samples must be >= 2");
  LookupTables tables;
  tables.options = options;
  tables.side = model.side();
  tables.model_hash = model.hash();
  tables.version = lookup_version(model, options);
  const int n = options.samples;
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const hand::FingerModel& finger = model.finger(f);
    FingerCurve& curve = tables.fingers[static_cast<std::size_t>(f)];
    curve.attribute_names = {"bend"};
    if (options.joint_angle_attributes) {
      for (std::size_t j = static_cast<std::size_t>(finger.first_driven); j < finger.joints.size(); ++j) {
        curve.attribute_names.push_back(finger.joints[j].name + "_rad");
      }
    }
    curve.attribute_count = static_cast<int>(curve.attribute_names.size());
    curve.points_curve.resize(static_cast<std::size_t>(n));
    curve.attributes.resize(static_cast<std::size_t>(n * curve.attribute_count));
    for (int v = 0; v < n; ++v) {
      const double bend = static_cast<double>(v) / static_cast<double>(n - 1);
      curve.points_curve[static_cast<std::size_t>(v)] = hand::fingertip_in_curve_frame(model, f, bend);
      double* attributes = &curve.attributes[static_cast<std::size_t>(v * curve.attribute_count)];
      attributes[0] = bend;
      if (options.joint_angle_attributes) {
        int k = 1;
        for (std::size_t j = static_cast<std::size_t>(finger.first_driven); j < finger.joints.size(); ++j) {
          attributes[k++] = hand::driven_angle_rad(finger.joints[j], bend);
        }
      }
    }
  }
  return tables;
}

bool rebuild_if_changed(const hand::HandModel& model, const LookupOptions& options, LookupTables& tables) {
  if (tables.version == lookup_version(model, options) && tables.model_hash == model.hash()) return false;
  tables = build_lookup_tables(model, options);
  return true;
}

}  // namespace hx::lookup
