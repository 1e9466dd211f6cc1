// Fuzz target: the glove gateway's file (config/glove/sim.yaml) as the node
// reads it: hx::dexmo_gateway::load_gateway_config(path), the function the
// node calls, which also builds the driver from its section, then what the
// node does next: the driver started, a few loop cycles (read, command
// safety, write) with a command at the limits. Input: the YAML text, written
// to a scratch directory as glove/sim.yaml.
//
// A bad file ends in an exception (hx::ConfigError; std::exception from
// yaml-cpp's conversions); an accepted one must give a driver whose
// readings are finite and normalised, and a safety whose output is within
// its limits (target in [0, 1], stiffness in [0, a_max]).
#include <exception>
#include <string>

#include "fuzz_support.h"
#include "hx/core/config.h"
#include "hx/dexmo_gateway/gateway_config.h"

namespace gw = hx::dexmo_gateway;
using hx::fuzz::within;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = hx::fuzz::scratch_dir() + "/glove/sim.yaml";
  hx::fuzz::write_file(path, data, size);
  try {
    // A plugin (driver: {plugin: ...}) would be dlopen()ed: this target never
    // opens a shared object a fuzzed file names (the built-in driver only).
    if (hx::load_config(path).yaml()["driver"].IsMap()) return 0;
    gw::GatewayConfig config = gw::load_gateway_config(path);
    HX_FUZZ_CHECK(config.driver != nullptr);
    HX_FUZZ_CHECK(within(config.loop_rate_hz, 1.0, 10000.0));
    HX_FUZZ_CHECK(config.safety.command_timeout_ns > 0);
    HX_FUZZ_CHECK(within(config.safety.max_stiffness, 0.0, 1.5));
    gw::CommandSafety safety(config.safety);
    const std::int64_t period_ns = 10'000'000;
    if (config.driver->activate(0) != gw::DriverStatus::ok) return 0;
    gw::GloveCommand wanted;
    for (gw::FingerCommand& f : wanted.fingers) f = gw::FingerCommand{1.0, 1.5, gw::ConstraintDirection::palmar, true};
    gw::GloveReading reading;
    for (int cycle = 1; cycle <= 4; ++cycle) {
      const std::int64_t now = cycle * period_ns;
      if (config.driver->read(now, reading) == gw::DriverStatus::ok) {
        for (int f = 0; f < gw::kFingerCount; ++f) {
          HX_FUZZ_CHECK(within(reading.bend[f], 0.0, 1.0));
          HX_FUZZ_CHECK(within(reading.abduction[f], 0.0, 1.0));
          HX_FUZZ_CHECK(std::isfinite(reading.applied_target[f]) && std::isfinite(reading.applied_stiffness[f]));
        }
        HX_FUZZ_CHECK(within(reading.thumb_cmc_flex, 0.0, 1.0));
      }
      safety.submit(now, wanted);
      const gw::GloveCommand& out = safety.output(now);
      for (const gw::FingerCommand& f : out.fingers) {
        HX_FUZZ_CHECK(within(f.target_bend, 0.0, 1.0));
        HX_FUZZ_CHECK(within(f.stiffness, 0.0, config.safety.max_stiffness));
      }
      config.driver->write(now, out);
    }
  } catch (const std::exception&) {
  }
  return 0;
}
