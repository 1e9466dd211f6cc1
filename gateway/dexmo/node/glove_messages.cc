#include "glove_messages.h"

namespace hx::dexmo_gateway {

void from_message(const hx::GloveCommand& message, GloveCommand& out) {
  for (int f = 0; f < kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const hx::FingerCommand& in = message.fingers()[fs];
    out.fingers[fs] = FingerCommand{in.target(), in.stiffness(), static_cast<ConstraintDirection>(in.direction()),
                                    in.enabled()};
  }
}

}  // namespace hx::dexmo_gateway
