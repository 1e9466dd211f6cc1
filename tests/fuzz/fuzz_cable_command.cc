// Fuzz target: hx/cable/a/command from the wire to the actuating units, as the
// cable gateway node runs it. Input: byte 0 is the scenario (below), the
// rest is the serialized sample as Fast DDS hands it to the type on
// reception (encapsulation first): hx::CableCommandPubSubType::deserialize
// on a SerializedPayload_t, then from_message (gateway/cable/node/
// cable_messages.h), then the gateway itself (hx::cable_gateway::
// CableGateway: submit_command, the validation unit inside CommandGuard, and
// cycle(), which reads the device, updates the guard, sets the mode and the
// reference's age and writes the setpoint) over a stand-in device that runs
// the product's InnerLoop on the units (the sim driver's loop parameters,
// unit_inner_loop_params) with readings the scenario chooses; the project's
// own limits and gains (config/cable/gateway.yaml and platform.yaml).
//
// Scenario byte: bit 0 the gateway's mode (hybrid / position_only, as its
// --mode; a command's own mode is only checked), bit 1 a good command
// before the fuzzed one (else the guard starts from the measured tensions
// only), bit 2 a run past the command timeout into the safe ramp, bits 3-4
// non-finite readings on some periods.
//
// Invariants after every cycle (as gateway/cable/test/command_property_test.cc):
// the setpoint's tensions finite in [Tmin, Tmax], lengths in [0, diagonal],
// a known mode, every grasp stop value finite and within its limits; the
// motor forces finite in [min_force, max_force], the stop force finite in
// [0, limit], the velocity estimates finite; a rejected command changes
// nothing that a good one set.
#include <cmath>
#include <cstring>
#include <limits>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "cable_messages.h"
#include "fuzz_support.h"
#include "hx/core/safe_type.h"
#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/command_guard.h"
#include "hx/cable_gateway/inner_loop.h"
#include "hx/cable_gateway/sim_driver.h"
#include "hx/core/config.h"
#include "hx/cablePubSubTypes.h"

namespace gw = hx::cable_gateway;
using hx::fuzz::within;

namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Setup {
  gw::SafetyParams safety;
  gw::InnerLoopParams loop;
  hx::ConfigNode device_section = hx::parse_config("{}", "device");  // the stand-in device has no settings
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    const gw::GatewayConfig config = gw::load_gateway_config(hx::fuzz::source_dir() + "/config/cable/gateway.yaml");
    out.safety = config.safety;
    // The loop the sim driver runs on its units (SimCableDriver::configure).
    out.loop = gw::unit_inner_loop_params(gw::load_sim_params(config.driver_section, config.platform));
    return out;
  }();
  return s;
}

bool setpoint_within(const gw::CableSetpoint& out, const gw::CableCommandLimits& l) {
  bool ok = static_cast<std::uint8_t>(out.mode) <= 1;
  const gw::GraspStop& g = out.grasp_stop;
  for (int s = 0; s < gw::kStringCount; ++s) {
    ok = ok && within(out.tensions_n[s], l.tension_min_n, l.tension_max_n) && within(out.lengths_m[s], 0.0, l.length_max_m) &&
         within(g.radius_per_length[s], -l.radius_per_length_max, l.radius_per_length_max) &&
         within(g.tension_per_grasp_n[s], 0.0, l.tension_per_grasp_max);
  }
  const hx::tension::GraspStopLimits& gl = l.grasp_stop;
  const bool radius_ok = within(g.radius_m, gl.radius_min_m, gl.radius_max_m) || (!g.active && g.radius_m == 0.0);
  return ok && radius_ok && within(g.stiffness_n_per_m, 0.0, gl.stiffness_max_n_per_m) &&
         within(g.damping_n_s_per_m, 0.0, gl.damping_max_n_s_per_m) &&
         within(g.integral_n_per_m_s, 0.0, gl.integral_max_n_per_m_s) && within(g.force_limit_n, 0.0, gl.force_limit_max_n) &&
         within(g.reference_radius_m, 0.0, l.length_max_m);
}

// Field by field (the structs have padding).
bool same(const gw::CableSetpoint& a, const gw::CableSetpoint& b) {
  const gw::GraspStop& x = a.grasp_stop;
  const gw::GraspStop& y = b.grasp_stop;
  return a.tensions_n == b.tensions_n && a.lengths_m == b.lengths_m && a.mode == b.mode && x.active == y.active &&
         x.radius_m == y.radius_m && x.stiffness_n_per_m == y.stiffness_n_per_m &&
         x.damping_n_s_per_m == y.damping_n_s_per_m && x.integral_n_per_m_s == y.integral_n_per_m_s &&
         x.force_limit_n == y.force_limit_n && x.reference_radius_m == y.reference_radius_m &&
         x.radius_per_length == y.radius_per_length && x.tension_per_grasp_n == y.tension_per_grasp_n;
}

// The stand-in device: what a unit measures is what the last setpoint
// asked for (NaN on the scenario's faulty periods), the strings creeping out
// by 0.1 mm per period; each write runs the product's inner loop on that
// and checks what it drives the motors with.
class LoopDevice final : public gw::CableDriver {
 public:
  LoopDevice(const gw::InnerLoopParams& params, std::uint8_t scenario) : params_(params), loop_(params), scenario_(scenario) {}
  hx::ConfigureResult configure(const hx::ConfigNode&) override { return {true, ""}; }
  hx::DriverStatus activate(std::int64_t) override {
    tensions_.fill(2.0);
    lengths_.fill(0.8);
    loop_.reset(lengths_);
    return hx::DriverStatus::ok;
  }
  hx::DriverStatus read(std::int64_t now_ns, gw::CableReading& reading) override {
    reading.stamp_ns = now_ns;
    reading.tensions_n = tensions_;
    reading.lengths_m = lengths_;
    return hx::DriverStatus::ok;
  }
  hx::DriverStatus write(std::int64_t, const gw::CableSetpoint& out) override {
    ++period_;
    const int every = (scenario_ >> 3) & 3;
    const bool faulty = every != 0 && period_ % (1 + every) == 0;
    for (int i = 0; i < gw::kStringCount; ++i) {
      tensions_[i] = faulty && i == period_ % gw::kStringCount ? std::numeric_limits<double>::quiet_NaN()
                                                               : out.tensions_n[i];
      lengths_[i] = 0.8 + 1e-4 * period_;
    }
    const gw::StringArray& force = loop_.update(tensions_, lengths_, out);
    for (int i = 0; i < gw::kStringCount; ++i) {
      HX_FUZZ_CHECK(within(force[i], params_.min_force_n, params_.max_force_n));
      HX_FUZZ_CHECK(std::isfinite(loop_.velocity_estimate_mps()[i]));
    }
    HX_FUZZ_CHECK(within(loop_.grasp_stop_force_n(), 0.0, std::max(0.0, out.grasp_stop.force_limit_n)));
    HX_FUZZ_CHECK(std::isfinite(loop_.grasp_stop_radius_estimate_m()));
    return hx::DriverStatus::ok;
  }
  hx::DriverStatus deactivate(std::int64_t) override { return hx::DriverStatus::ok; }

 private:
  const gw::InnerLoopParams params_;
  gw::InnerLoop loop_;
  const std::uint8_t scenario_;
  gw::StringArray tensions_{}, lengths_{};
  int period_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setup();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::uint8_t scenario = data[0];
  const Setup& s = setup();
  const gw::CableCommandLimits& limits = s.safety.command;

  // Reception: the payload as the RTPS layer fills it, the type's deserialize.
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
  if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<std::uint32_t>(size - 1);
  hx::SafeType<hx::CableCommandPubSubType> type;  // as hx::Reader registers it (topic_io.h)
  hx::CableCommand message;
  if (!type.deserialize(&payload, &message)) return 0;  // Fast DDS drops the sample

  gw::CableSetpoint command;
  gw::from_message(message, command);

  gw::CableGateway gateway(std::make_unique<LoopDevice>(s.loop, scenario), s.safety);
  gateway.set_mode((scenario & 1) ? gw::ControlMode::position_only : gw::ControlMode::hybrid);
  HX_FUZZ_CHECK(gateway.configure(s.device_section, 0).ok);
  gw::CableReading reading;
  auto cycle = [&](std::int64_t now) {
    gateway.cycle(now, reading);
    HX_FUZZ_CHECK(setpoint_within(gateway.last_setpoint(), limits));
  };
  // The guard's output at `now` without changing the gateway's guard.
  auto guard_output = [&](std::int64_t now) { return gw::CommandGuard(gateway.guard()).update(now); };

  std::int64_t now = 0;
  if (scenario & 2) {
    gw::CableSetpoint good;
    good.tensions_n.fill(5.0);
    good.lengths_m.fill(0.8);
    now += kMs;
    HX_FUZZ_CHECK(gateway.submit_command(good, now));
    for (int k = 0; k < 3; ++k) cycle(now += kMs);
  }
  // The command arrives every cycle, as the solver sends it (a single one
  // would time out after command_timeout_ms).
  gw::CommandGuard without = gateway.guard();  // the same guard, never given the fuzzed command
  bool accepted = false;
  for (int k = 0; k < 12; ++k) {  // the slew limit reaches any target in 10
    now += kMs;
    accepted = gateway.submit_command(command, now);
    if (!accepted) {
      // A rejected command changes nothing: the output is what it would have been.
      HX_FUZZ_CHECK(gateway.guard().last_check().rejected_field != nullptr);
      HX_FUZZ_CHECK(same(guard_output(now), without.update(now)));
    }
    cycle(now);
  }
  if (accepted) {
    // The output is the clamped command exactly.
    gw::CableSetpoint expected;
    HX_FUZZ_CHECK(gw::check_cable_command(command, limits, expected).accepted);
    HX_FUZZ_CHECK(same(guard_output(now), expected));
  }
  if (scenario & 4) {
    // Silence past the timeout: the ramp to Tmin, then held.
    const std::int64_t end = now + s.safety.command_timeout_ns + s.safety.safe_ramp_ns + 3 * kMs;
    while (now < end) cycle(now += kMs);
    const gw::CableSetpoint& safe = gateway.last_setpoint();
    HX_FUZZ_CHECK(gateway.safety_counters().timed_out);
    for (double t : safe.tensions_n) HX_FUZZ_CHECK(t == limits.tension_min_n);
    HX_FUZZ_CHECK(!safe.grasp_stop.active);
  }
  return 0;
}
