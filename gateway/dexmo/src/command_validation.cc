#include "hx/dexmo_gateway/command_validation.h"

namespace hx::dexmo_gateway {

CheckResult check_glove_command(const GloveCommand& in, const GloveCommandLimits& limits, GloveCommand& out) {
  static constexpr const char* kTarget[kFingerCount] = {"fingers[0].target", "fingers[1].target", "fingers[2].target",
                                                        "fingers[3].target", "fingers[4].target"};
  static constexpr const char* kStiffness[kFingerCount] = {"fingers[0].stiffness", "fingers[1].stiffness",
                                                           "fingers[2].stiffness", "fingers[3].stiffness",
                                                           "fingers[4].stiffness"};
  static constexpr const char* kDirection[kFingerCount] = {"fingers[0].direction", "fingers[1].direction",
                                                           "fingers[2].direction", "fingers[3].direction",
                                                           "fingers[4].direction"};
  FieldCheck check;
  GloveCommand checked;
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerCommand& finger = in.fingers[static_cast<std::size_t>(f)];
    FingerCommand& to = checked.fingers[static_cast<std::size_t>(f)];
    to.target_bend = check.clamp(finger.target_bend, 0.0, 1.0, kTarget[f]);
    to.stiffness = check.clamp(finger.stiffness, 0.0, limits.max_stiffness, kStiffness[f]);
    if (check.known(static_cast<std::uint8_t>(finger.direction), 2, kDirection[f])) to.direction = finger.direction;
    to.enabled = finger.enabled;
  }
  if (check.accepted()) out = checked;
  return check.result();
}

}  // namespace hx::dexmo_gateway
