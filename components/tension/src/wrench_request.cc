#include "hx/tension/wrench_request.h"

namespace hx::tension {

WrenchRequestLimits wrench_request_limits(const Geometry& geometry) {
  WrenchRequestLimits limits;
  limits.force_max_n = kStringCount * geometry.tension_max_n;
  limits.moment_max_nm = kStringCount * geometry.tension_max_n * geometry.grasp_radius_max_m;
  limits.grasp_force_max_n = kStringCount * geometry.tension_max_n;
  limits.grasp_stop = grasp_stop_limits(geometry);
  return limits;
}

CheckResult check_wrench_request(const WrenchRequest& in, const WrenchRequestLimits& limits, WrenchRequest& out) {
  static constexpr const char* kNames[7] = {"force_n.x",   "force_n.y",   "force_n.z",    "moment_nm.x",
                                            "moment_nm.y", "moment_nm.z", "grasp_force_n"};
  FieldCheck check;
  WrenchRequest checked;
  for (int i = 0; i < 3; ++i) checked.wrench[i] = check.clamp(in.wrench[i], -limits.force_max_n, limits.force_max_n, kNames[i]);
  for (int i = 3; i < 6; ++i) {
    checked.wrench[i] = check.clamp(in.wrench[i], -limits.moment_max_nm, limits.moment_max_nm, kNames[i]);
  }
  checked.wrench[6] = check.clamp(in.wrench[6], 0.0, limits.grasp_force_max_n, kNames[6]);
  checked.grasp_enabled = in.grasp_enabled;
  check_grasp_stop(in.grasp_stop, limits.grasp_stop, check, checked.grasp_stop);
  if (check.accepted()) out = checked;
  return check.result();
}

}  // namespace hx::tension
