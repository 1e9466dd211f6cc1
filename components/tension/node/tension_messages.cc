#include "tension_messages.h"

namespace hx::tension {

void from_message(const hx::WrenchRequest& message, WrenchRequest& out) {
  out.wrench << message.force_n().x(), message.force_n().y(), message.force_n().z(), message.moment_nm().x(),
      message.moment_nm().y(), message.moment_nm().z(), message.grasp_force_n();
  out.grasp_enabled = message.grasp_enabled();
  const hx::CableGraspStop& in = message.grasp_stop();
  out.grasp_stop = {in.active(),          in.radius_m(),           in.stiffness_n_per_m(),
                    in.damping_n_s_per_m(), in.integral_n_per_m_s(), in.force_limit_n()};
}

void to_message(const GraspStopParams& stop, hx::CableGraspStop& out) {
  out.active(stop.active);
  out.radius_m(stop.radius_m);
  out.stiffness_n_per_m(stop.stiffness_n_per_m);
  out.damping_n_s_per_m(stop.damping_n_s_per_m);
  out.integral_n_per_m_s(stop.integral_n_per_m_s);
  out.force_limit_n(stop.force_limit_n);
}

void to_message(const TensionAnswer& answer, hx::CableCommand& out) {
  for (int i = 0; i < kStringCount; ++i) {
    out.tension_n()[i] = answer.tension_n[i];
    out.length_m()[i] = answer.reference_length_m[i];
    out.grasp_radius_per_length()[i] = answer.grasp_terms.radius_per_length[i];
    out.grasp_tension_per_n()[i] = answer.grasp_terms.tension_per_grasp_n[i];
  }
  out.mode(hx::CABLE_HYBRID);
  to_message(answer.grasp_stop, out.grasp_stop());
  out.grasp_reference_radius_m(answer.grasp_reference_radius_m);
  out.feasible(answer.distribution.status == TensionStatus::kOptimal);
  out.wrench_scale(answer.distribution.wrench_scale);
}

}  // namespace hx::tension
