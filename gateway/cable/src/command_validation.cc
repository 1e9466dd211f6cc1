#include "hx/cable_gateway/command_validation.h"

#include <cmath>

namespace hx::cable_gateway {

CableCommandLimits cable_command_limits(const tension::Geometry& geometry) {
  CableCommandLimits limits;
  limits.tension_min_n = geometry.tension_min_n;
  limits.tension_max_n = geometry.tension_max_n;
  limits.length_max_m = 2.0 * std::sqrt(geometry.half_width_x_m * geometry.half_width_x_m +
                                        geometry.half_width_y_m * geometry.half_width_y_m +
                                        geometry.half_width_z_m * geometry.half_width_z_m);
  limits.grasp_stop = tension::grasp_stop_limits(geometry);
  return limits;
}

CheckResult check_cable_command(const CableSetpoint& in, const CableCommandLimits& limits, CableSetpoint& out) {
  static constexpr const char* kTension[kStringCount] = {"tension_n[0]", "tension_n[1]", "tension_n[2]", "tension_n[3]",
                                                         "tension_n[4]", "tension_n[5]", "tension_n[6]", "tension_n[7]"};
  static constexpr const char* kLength[kStringCount] = {"length_m[0]", "length_m[1]", "length_m[2]", "length_m[3]",
                                                        "length_m[4]", "length_m[5]", "length_m[6]", "length_m[7]"};
  FieldCheck check;
  CableSetpoint checked;
  for (int s = 0; s < kStringCount; ++s) {
    checked.tensions_n[s] = check.clamp(in.tensions_n[s], limits.tension_min_n, limits.tension_max_n, kTension[s]);
    checked.lengths_m[s] = check.clamp(in.lengths_m[s], 0.0, limits.length_max_m, kLength[s]);
  }
  if (check.known(static_cast<std::uint8_t>(in.mode), 2, "mode")) checked.mode = in.mode;
  checked.reference_stamp_ns = in.reference_stamp_ns;  // the gateway's own clock, not the wire's

  const GraspStop& stop = in.grasp_stop;
  GraspStop& out_stop = checked.grasp_stop;
  tension::check_grasp_stop(stop, limits.grasp_stop, check, out_stop);
  if (stop.active) {
    out_stop.reference_radius_m =
        check.clamp(stop.reference_radius_m, 0.0, limits.length_max_m, "grasp_reference_radius_m");
    for (int s = 0; s < kStringCount; ++s) {
      out_stop.radius_per_length[s] = check.clamp(stop.radius_per_length[s], -limits.radius_per_length_max,
                                                  limits.radius_per_length_max, "grasp_radius_per_length");
      out_stop.tension_per_grasp_n[s] =
          check.clamp(stop.tension_per_grasp_n[s], 0.0, limits.tension_per_grasp_max, "grasp_tension_per_n");
    }
  } else {  // unused: finite or rejected, and zero in the copy
    check.finite(stop.reference_radius_m, "grasp_reference_radius_m");
    for (int s = 0; s < kStringCount; ++s) {
      check.finite(stop.radius_per_length[s], "grasp_radius_per_length");
      check.finite(stop.tension_per_grasp_n[s], "grasp_tension_per_n");
    }
  }
  if (check.accepted()) out = checked;
  return check.result();
}

}  // namespace hx::cable_gateway
