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

}  // namespace hx::tension
