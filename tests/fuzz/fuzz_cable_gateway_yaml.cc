// Fuzz target: the cable gateway's file (config/cable/gateway.yaml) as the
// node reads it at start: hx::cable_gateway::load_gateway_config(path),
// which loads the platform file named inside (relative to the gateway
// file), then make_driver() and CableGateway::configure() with the driver's
// section (the sim driver's physical model and hand trajectory), and a few
// cycles of the configured gateway.
//
// Input: the gateway file's text, optionally followed by a line
// "#---- platform.yaml" and the platform file's text (without it, the
// platform file is the project's config/cable/platform.yaml). Both are
// written to a scratch directory (cable/gateway.yaml, cable/platform.yaml)
// with a small BVH clip beside them (cable/hand.bvh) for `trajectory:
// {type: bvh, file: hand.bvh}`.
//
// A bad file ends in an exception (hx::ConfigError; std::exception from
// yaml-cpp's conversions) or a configure() result that is not ok; an
// accepted one must give a gateway whose cycles read finite values and
// write tensions within [Tmin, Tmax].
#include <exception>
#include <memory>
#include <string>

#include "fuzz_support.h"
#include "hx/cable_gateway/cable_gateway.h"

namespace gw = hx::cable_gateway;
using hx::fuzz::within;

namespace {

// Two joints, three frames: the hand moves 1 unit along x per frame.
constexpr const char* kSmallBvh =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT RightHand\n"
    "  {\n"
    "    OFFSET 1 0 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 1 0 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 3\n"
    "Frame Time: 0.0083333\n"
    "0 0 0 0 0 0 0 0 0\n"
    "1 0 0 0 0 0 5 0 0\n"
    "2 0 0 0 0 0 10 0 0\n";

std::string& default_platform() {
  static std::string text;
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  default_platform() = hx::fuzz::read_file(hx::fuzz::source_dir() + "/config/cable/platform.yaml");
  hx::fuzz::write_file(hx::fuzz::scratch_dir() + "/cable/hand.bvh", std::string(kSmallBvh));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const hx::fuzz::SplitInput input =
      hx::fuzz::split_at_marker(std::string(reinterpret_cast<const char*>(data), size), "#---- platform.yaml");
  const std::string dir = hx::fuzz::scratch_dir() + "/cable";
  hx::fuzz::write_file(dir + "/gateway.yaml", input.first);
  hx::fuzz::write_file(dir + "/platform.yaml", input.found ? input.second : default_platform());
  try {
    const gw::GatewayConfig config = gw::load_gateway_config(dir + "/gateway.yaml");
    const hx::tension::Geometry& g = config.platform.geometry;
    const gw::SafetyParams& s = config.safety;
    HX_FUZZ_CHECK(within(config.cycle_rate_hz, 10.0, 10000.0));
    HX_FUZZ_CHECK(within(g.tension_min_n, 1e-3, 1e4) && g.tension_min_n < g.tension_max_n);
    HX_FUZZ_CHECK(s.command.tension_min_n == g.tension_min_n && s.command.tension_max_n == g.tension_max_n);
    HX_FUZZ_CHECK(within(s.slew_rate_n_per_s, 1.0, 1e6) && s.command_timeout_ns > 0 && s.safe_ramp_ns >= 0);
    HX_FUZZ_CHECK(within(s.command.length_max_m, 0.0, 100.0));

    // A plugin (driver: {plugin: ...}) is loaded by the gateway, not here:
    // this target never opens a shared object a fuzzed file names.
    if (config.driver.builtin.empty()) return 0;
    std::unique_ptr<gw::CableDriver> driver = gw::make_driver(config.driver_name, config.platform);
    HX_FUZZ_CHECK(driver != nullptr);  // load_gateway_config accepts known built-in drivers only
    gw::CableGateway gateway(std::move(driver), config.safety);
    const gw::ConfigureResult configured = gateway.configure(config.driver_section, 0);
    if (!configured.ok) return 0;
    gw::CableReading reading;
    for (int cycle = 1; cycle <= 3; ++cycle) {
      const std::int64_t now = cycle * 1'000'000;
      gateway.cycle(now, reading);
      for (int i = 0; i < gw::kStringCount; ++i) {
        HX_FUZZ_CHECK(within(gateway.last_setpoint().tensions_n[i], g.tension_min_n, g.tension_max_n));
        HX_FUZZ_CHECK(std::isfinite(reading.lengths_m[i]) && std::isfinite(reading.tensions_n[i]));
      }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
