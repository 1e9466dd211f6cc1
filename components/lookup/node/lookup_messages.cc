#include "lookup_messages.h"

#include <stdexcept>
#include <string>

namespace hx::lookup {

void to_message(const LookupTables& tables, const std::array<Eigen::Isometry3d, hand::kFingerCount>& palm_from_curve,
                const std::array<double, hand::kFingerCount>& power_grasp_radius_m, hx::LookupTables& out) {
  out.model_version(tables.version);
  out.side(tables.side == hand::Side::right ? 0u : 1u);
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const FingerCurve& curve = tables.fingers[fs];
    if (curve.vertex_count() > 256 || curve.attribute_count > 4 ||
        curve.vertex_count() * curve.attribute_count > 1024) {
      throw std::invalid_argument("lookup tables: " + std::to_string(curve.vertex_count()) + " samples x " +
                                  std::to_string(curve.attribute_count) +
                                  " attributes exceed hx/lookup/{glove}/tables (256 points, 4 attributes, 1024 values)");
    }
    hx::LookupCurve& c = out.curves()[fs];
    c.points().clear();
    for (const Eigen::Vector3d& p : curve.points_curve) {
      hx::Vector3 point;
      hx::to_msg(p, point);
      c.points().push_back(point);
    }
    c.attribute_names().clear();
    for (const std::string& name : curve.attribute_names) c.attribute_names().push_back(eprosima::fastrtps::fixed_string<16>(name.substr(0, 16)));
    c.attribute_values(curve.attributes);
    hx::to_msg(palm_from_curve[fs], c.palm_from_curve());
    c.power_grasp_radius_m(power_grasp_radius_m[fs]);
  }
}

LookupTables from_message(const hx::LookupTables& message) {
  LookupTables tables;
  tables.version = message.model_version();
  tables.model_hash = message.model_version();
  tables.side = message.side() == 0 ? hand::Side::right : hand::Side::left;
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const hx::LookupCurve& c = message.curves()[fs];
    FingerCurve& curve = tables.fingers[fs];
    const std::size_t n = c.points().size();
    const std::size_t k = c.attribute_names().size();
    if (n < 2 || k == 0 || c.attribute_values().size() != n * k) {
      throw std::invalid_argument("hx/lookup/{glove}/tables: finger " + std::to_string(f) + " has " + std::to_string(n) +
                                  " points, " + std::to_string(k) + " attributes and " +
                                  std::to_string(c.attribute_values().size()) + " values");
    }
    curve.points_curve.clear();
    for (const hx::Vector3& p : c.points()) curve.points_curve.push_back(hx::to_eigen(p));
    curve.attribute_names.clear();
    for (const auto& name : c.attribute_names()) curve.attribute_names.push_back(name.to_string());
    curve.attribute_count = static_cast<int>(k);
    curve.attributes = c.attribute_values();
  }
  tables.options.samples = tables.fingers[0].vertex_count();
  tables.options.joint_angle_attributes = tables.fingers[0].attribute_count > 1;
  return tables;
}

}  // namespace hx::lookup
