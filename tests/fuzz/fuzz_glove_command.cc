// Fuzz target: hx/glove/right/command from the wire to the glove, as the glove
// gateway node runs it. Input: byte 0 is the scenario (bit 0: a good command
// first; bit 1: a run past the command timeout afterwards), the rest is the
// serialized sample as Fast DDS hands it to the type on reception:
// hx::GloveCommandPubSubType::deserialize on a SerializedPayload_t, then
// from_message (gateway/dexmo/node/glove_messages.h) and the product's
// GloveGateway (its CommandSafety: the validation unit; each cycle the
// guarded command written to the project's simulated glove,
// config/glove/sim.yaml, and read back).
//
// Invariants (as gateway/dexmo/test/command_property_test.cc): every
// output target in [0, 1], stiffness in [0, a_max], a known direction; a
// rejected command leaves the output as it was, an accepted one is the
// clamped command exactly; after the timeout every stiffness is 0; what the
// glove reports applying is within the same limits.
#include <cstring>
#include <memory>
#include <optional>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fuzz_support.h"
#include "hx/core/safe_type.h"
#include "glove_messages.h"
#include "hx/core/config.h"
#include "hx/dexmo_gateway/gateway_config.h"
#include "hx/dexmo_gateway/glove_driver.h"
#include "hx/dexmo_gateway/glove_gateway.h"
#include "hx/glovePubSubTypes.h"

namespace gw = hx::dexmo_gateway;
using hx::fuzz::within;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// The project's gateway file, parsed once: each execution builds a fresh
// driver from it (make_glove_driver, as load_gateway_config does).
struct Setup {
  std::optional<hx::ConfigNode> root;
  gw::SafetyConfig safety;
};
Setup& setup() {
  static Setup s;
  return s;
}

bool same(const gw::GloveCommand& a, const gw::GloveCommand& b) {
  for (int f = 0; f < gw::kFingerCount; ++f) {
    const gw::FingerCommand& x = a.fingers[f];
    const gw::FingerCommand& y = b.fingers[f];
    if (x.target_bend != y.target_bend || x.stiffness != y.stiffness || x.direction != y.direction ||
        x.enabled != y.enabled)
      return false;
  }
  return true;
}

void check_output(const gw::GloveCommand& out, double max_stiffness) {
  for (const gw::FingerCommand& f : out.fingers) {
    HX_FUZZ_CHECK(within(f.target_bend, 0.0, 1.0));
    HX_FUZZ_CHECK(within(f.stiffness, 0.0, max_stiffness));
    HX_FUZZ_CHECK(static_cast<std::uint8_t>(f.direction) <= 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  Setup& s = setup();
  s.root = hx::load_config(hx::fuzz::source_dir() + "/config/glove/sim.yaml");
  s.safety = gw::load_gateway_config(hx::fuzz::source_dir() + "/config/glove/sim.yaml").safety;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::uint8_t scenario = data[0];
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
  if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<std::uint32_t>(size - 1);
  hx::SafeType<hx::GloveCommandPubSubType> type;  // as hx::Reader registers it (topic_io.h)
  hx::GloveCommand message;
  if (!type.deserialize(&payload, &message)) return 0;  // Fast DDS drops the sample
  gw::GloveCommand command;
  gw::from_message(message, command);

  const gw::SafetyConfig& safety = setup().safety;
  const double a_max = safety.max_stiffness;
  gw::GloveGateway gateway(gw::make_glove_driver(*setup().root), safety);
  HX_FUZZ_CHECK(gateway.configure(0).ok);
  std::int64_t now = 0;
  // One gateway cycle at `now`: the guarded command within its limits, and
  // what the glove reports applying too.
  auto cycle = [&] {
    gw::GloveReading reading;
    const gw::GloveCycleResult result = gateway.cycle(now, reading);
    check_output(gateway.last_command(), a_max);
    if (result.read_status == gw::DriverStatus::ok) {
      for (int f = 0; f < gw::kFingerCount; ++f) {
        HX_FUZZ_CHECK(within(reading.applied_target[f], 0.0, 1.0));
        HX_FUZZ_CHECK(within(reading.applied_stiffness[f], 0.0, a_max));
        HX_FUZZ_CHECK(within(reading.bend[f], 0.0, 1.0));
      }
    }
  };
  if (scenario & 1) {
    gw::GloveCommand good;
    for (gw::FingerCommand& f : good.fingers) f = gw::FingerCommand{0.5, 1.0, gw::ConstraintDirection::dorsal, true};
    now += 10 * kMs;
    HX_FUZZ_CHECK(gateway.submit_command(now, good));
    cycle();
  }
  const gw::GloveCommand before = gateway.last_command();
  now += 10 * kMs;
  if (gateway.submit_command(now, command)) {
    cycle();
    gw::GloveCommand expected;
    HX_FUZZ_CHECK(gw::check_glove_command(command, gw::GloveCommandLimits{a_max}, expected).accepted);
    HX_FUZZ_CHECK(same(gateway.last_command(), expected));
  } else {
    HX_FUZZ_CHECK(gateway.last_check().rejected_field != nullptr);
    cycle();
    HX_FUZZ_CHECK(same(gateway.last_command(), before));  // before any command: stiffness 0 (the safe output)
  }
  for (int k = 0; k < 3; ++k) {
    now += 10 * kMs;
    cycle();
  }
  if (scenario & 2) {
    now += safety.command_timeout_ns + 10 * kMs;
    cycle();
    HX_FUZZ_CHECK(gateway.safety_counters().timed_out);
    for (const gw::FingerCommand& f : gateway.last_command().fingers) HX_FUZZ_CHECK(f.stiffness == 0.0);
  }
  return 0;
}
