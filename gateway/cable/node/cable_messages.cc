#include "cable_messages.h"

namespace hx::cable_gateway {

void from_message(const hx::CableCommand& message, CableSetpoint& out) {
  for (int i = 0; i < kStringCount; ++i) {
    out.tensions_n[i] = message.tension_n()[i];
    out.lengths_m[i] = message.length_m()[i];
  }
  out.mode = static_cast<ControlMode>(message.mode());
  const hx::CableGraspStop& stop = message.grasp_stop();
  GraspStop& local = out.grasp_stop;
  local.active = stop.active();
  local.radius_m = stop.radius_m();
  local.stiffness_n_per_m = stop.stiffness_n_per_m();
  local.damping_n_s_per_m = stop.damping_n_s_per_m();
  local.integral_n_per_m_s = stop.integral_n_per_m_s();
  local.force_limit_n = stop.force_limit_n();
  local.reference_radius_m = message.grasp_reference_radius_m();
  for (int i = 0; i < kStringCount; ++i) {
    local.radius_per_length[i] = message.grasp_radius_per_length()[i];
    local.tension_per_grasp_n[i] = message.grasp_tension_per_n()[i];
  }
}

}  // namespace hx::cable_gateway
