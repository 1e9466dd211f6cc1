// Device drivers as plugins (hx/core/driver_plugin.h, docs/drivers.md),
// between real processes on domains 155-159:
// - refused at load (155): a plugin of another interface version, one
//   without the entry point, one for the other device kind, a file that is
//   not a shared object, a driver whose configure fails: the gateway names
//   the file and the reason and exits 2 (a configuration error);
// - contained (156, cable; 159, glove): a driver that throws in read, write
//   or activate, returns hardware_error, or overruns its cycle budget: the
//   gateway names the fault, goes to its safe output (the driver's
//   deactivate() runs) and exits 75 (a driver fault);
// - under hx launch (157): the faulting gateway is restarted by its policy,
//   and hx status shows its restarts and driver_faults; a refused plugin is
//   never restarted;
// - the example driver (examples/cable_driver), found by name in
//   build/lib/hx/drivers, drives the platform loop (158): the unmodified
//   hx_cable_gateway with the tension solver and the demo environment, its
//   commands taken and its driver never faulted.
// The misbehaving plugins are tests/plugins/ (their behaviour: misbehaviour.h).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <string>

#include "support/child_process.h"
#include "support/status.h"

namespace hx::test {
namespace {

std::string test_plugin(const std::string& name) {
  return std::string(std::getenv("HX_BINARY_DIR") ? std::getenv("HX_BINARY_DIR") : ".") + "/lib/hx/test_drivers/lib" +
         name + ".so";
}

/// A cable gateway file on the repository's platform whose driver: mapping is `driver`.
std::string cable_gateway_file(const std::string& dir, const std::string& driver, const std::string& extra = "") {
  const std::string file = dir + "/gateway.yaml";
  std::ofstream(file) << "gateway:\n  platform: " << source_dir() << "/config/cable/platform.yaml\n"
                      << "  driver:\n" << driver << extra;
  return file;
}

/// A glove gateway file whose driver: mapping is `driver`.
std::string glove_gateway_file(const std::string& dir, const std::string& driver) {
  const std::string file = dir + "/glove.yaml";
  std::ofstream(file) << "driver:\n" << driver << "side: right\nloop_rate_hz: 100\n";
  return file;
}

struct GatewayRun {
  int code = -1;
  std::string log;
};

/// Runs a gateway to its end (at most `seconds`).
GatewayRun run_gateway(const std::string& program, const std::string& config, int domain, const std::string& dir,
                double seconds = 20.0) {
  const std::string log = dir + "/" + program + ".log";
  ChildProcess gateway(program, {"--config", config, "--duration", "15"}, domain, log);
  GatewayRun run;
  run.code = gateway.wait(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  run.log = read_file(log);
  return run;
}

TEST(DriverPlugin, ARefusedPluginNamesTheFileAndTheReasonAndIsAConfigurationError) {
  constexpr int kDomain = 155;
  const std::string dir = scratch_dir("driver_plugin_refused");
  struct Case {
    std::string plugin;
    std::string settings;
    std::string expected;
  };
  std::ofstream(dir + "/libnot_elf.so") << "not a shared object\n";
  const std::string wrong_version = test_plugin("hx_test_wrong_version_cable");
  const std::string no_entry = test_plugin("hx_test_no_entry_cable");
  const std::string glove_plugin = test_plugin("hx_test_misbehaving_dexmo");
  const std::string misbehaving = test_plugin("hx_test_misbehaving_cable");
  const Case cases[] = {
      {wrong_version, "",
       wrong_version + ": built for driver interface version 999, but this hx_cable_gateway has version 1"},
      {no_entry, "", no_entry + ": not an hx driver plugin: it has no hx_driver_entry() entry point"},
      {glove_plugin, "",
       glove_plugin + ": driver 'misbehaving_glove' is a dexmo driver; hx_cable_gateway drives cable devices"},
      {"./libnot_elf.so", "", dir + "/./libnot_elf.so: cannot load the driver plugin: "},
      {"libno_such_driver.so", "", "gateway.driver.plugin: no driver plugin 'libno_such_driver.so' in "},
      {misbehaving, "    configure_fails: true\n",
       misbehaving + ": configure failed: " + dir + "/gateway.yaml:4: misbehaving: configure_fails is set"},
      {misbehaving, "    configure_throws: true\n", misbehaving + ": configure failed: configure threw: misbehaving"},
  };
  for (const Case& c : cases) {
    const std::string config = cable_gateway_file(dir, "    plugin: " + c.plugin + "\n" + c.settings);
    const GatewayRun run = run_gateway("hx_cable_gateway", config, kDomain, dir);
    EXPECT_EQ(run.code, 2) << c.plugin << "\n" << run.log;
    EXPECT_NE(run.log.find(c.expected), std::string::npos) << "expected: " << c.expected << "\n" << run.log;
    EXPECT_NE(run.log.find(dir + "/gateway.yaml:4: gateway.driver"), std::string::npos) << run.log;  // file:line: key
  }
  // The glove gateway likewise: the cable's plugin is of the other kind.
  const std::string glove = glove_gateway_file(dir, "  plugin: " + misbehaving + "\n");
  const GatewayRun run = run_gateway("hx_dexmo_gateway", glove, kDomain, dir);
  EXPECT_EQ(run.code, 2) << run.log;
  EXPECT_NE(run.log.find(misbehaving + ": driver 'misbehaving' is a cable driver; hx_dexmo_gateway drives dexmo devices"),
            std::string::npos)
      << run.log;
}

TEST(DriverPlugin, AMisbehavingCableDriverIsContainedSafeAndExitsForARestart) {
  constexpr int kDomain = 156;
  const std::string plugin = test_plugin("hx_test_misbehaving_cable");
  struct Case {
    std::string settings;
    std::string expected;
  };
  const Case cases[] = {
      {"    throw_in_read_after: 300\n", "faulted in the cycle: threw: misbehaving: read 300 throws"},
      {"    throw_in_write_after: 300\n", "faulted in the cycle: threw: misbehaving: write 300 throws"},
      {"    hardware_error_after: 300\n", "faulted in the cycle: returned hardware_error"},
      {"    overrun_us: 3000\n    overrun_after: 300\n",
       "faulted in the cycle: overran its cycle budget of 500 us in 10 consecutive cycles"},
      {"    throw_in_activate: true\n", "faulted in activate: threw: misbehaving: activate throws"},
      {"    hardware_error_in_activate: true\n", "faulted in activate: returned hardware_error"},
  };
  int index = 0;
  for (const Case& c : cases) {
    const std::string dir = scratch_dir("driver_plugin_cable_" + std::to_string(index++));
    const std::string marker = dir + "/deactivated";
    const std::string config =
        cable_gateway_file(dir, "    plugin: " + plugin + "\n" + c.settings + "    deactivate_marker: " + marker + "\n");
    const GatewayRun run = run_gateway("hx_cable_gateway", config, kDomain, dir);
    EXPECT_EQ(run.code, 75) << c.settings << run.log;
    EXPECT_NE(run.log.find("driver " + plugin + " " + c.expected), std::string::npos) << c.expected << "\n" << run.log;
    EXPECT_NE(run.log.find("safe output, exiting (status 75) to be restarted"), std::string::npos) << run.log;
    // Its safe output, once: the driver's deactivate() ran.
    const std::string deactivated = read_file(marker);
    EXPECT_EQ(std::count(deactivated.begin(), deactivated.end(), '\n'), 1) << c.settings << deactivated;
  }
  // A budget of its own: 5 ms a cycle tolerates the 3 ms overruns.
  const std::string dir = scratch_dir("driver_plugin_cable_budget");
  const std::string config = cable_gateway_file(
      dir, "    plugin: " + plugin + "\n    overrun_us: 3000\n", "  driver_budget: {cycle_us: 5000, overruns_to_fault: 3}\n");
  ChildProcess gateway("hx_cable_gateway", {"--config", config, "--duration", "1.5"}, kDomain,
                       dir + "/gateway.log");
  EXPECT_EQ(gateway.wait(std::chrono::seconds(20)), 0) << read_file(dir + "/gateway.log");
}

TEST(DriverPlugin, AMisbehavingGloveDriverIsContainedSafeAndExitsForARestart) {
  constexpr int kDomain = 159;
  const std::string plugin = test_plugin("hx_test_misbehaving_dexmo");
  const std::string cases[][2] = {
      {"  throw_in_read_after: 50\n", "faulted in the cycle: threw: misbehaving: read 50 throws"},
      {"  hardware_error_after: 50\n", "faulted in the cycle: returned hardware_error"},
      {"  overrun_us: 20000\n  overrun_after: 50\n",
       "faulted in the cycle: overran its cycle budget of 5000 us in 10 consecutive cycles"},
  };
  int index = 0;
  for (const auto& c : cases) {
    const std::string dir = scratch_dir("driver_plugin_glove_" + std::to_string(index++));
    const std::string marker = dir + "/deactivated";
    const std::string config =
        glove_gateway_file(dir, "  plugin: " + plugin + "\n" + c[0] + "  deactivate_marker: " + marker + "\n");
    const GatewayRun run = run_gateway("hx_dexmo_gateway", config, kDomain, dir);
    EXPECT_EQ(run.code, 75) << c[0] << run.log;
    EXPECT_NE(run.log.find("driver " + plugin + " " + c[1]), std::string::npos) << c[1] << "\n" << run.log;
    const std::string deactivated = read_file(marker);
    EXPECT_EQ(std::count(deactivated.begin(), deactivated.end(), '\n'), 1) << c[0] << deactivated;
  }
}

TEST(DriverPlugin, TheSupervisorRestartsAFaultedGatewayAndHxStatusCountsItsFaults) {
  constexpr int kDomain = 157;
  const std::string dir = scratch_dir("driver_plugin_supervised");
  const std::string faulty = cable_gateway_file(
      dir, "    plugin: " + test_plugin("hx_test_misbehaving_cable") + "\n    hardware_error_after: 1500\n");
  const std::string refused = dir + "/refused.yaml";
  std::ofstream(refused) << "gateway:\n  platform: " << source_dir() << "/config/cable/platform.yaml\n"
                         << "  driver: {plugin: " << test_plugin("hx_test_wrong_version_cable") << "}\n";
  const std::string file = dir + "/deployment.yaml";
  std::ofstream(file) << "name: plugins\nworking_directory: .\nnodes:\n"
                      << "  - name: cable_gateway\n    command: hx_cable_gateway\n"
                      << "    args: [--name, cable_gateway, --config, " << faulty << "]\n"
                      << "    max_restarts: 20\n"
                      << "  - name: refused_gateway\n    command: hx_cable_gateway\n"
                      << "    args: [--name, refused_gateway, --platform, b, --config, " << refused << "]\n"
                      << "    restart: always\n";
  ChildProcess lab("hx", {"launch", file, "--duration", "40"}, kDomain, dir + "/launch.log");
  std::map<std::string, YAML::Node> status;
  ASSERT_TRUE(wait_until(
      [&] {
        status = status_by_name(kDomain);
        return status.count("cable_gateway") && value_of(status["cable_gateway"], "restarts") >= 2 &&
               value_of(status["cable_gateway"], "driver_faults") >= 2;
      },
      30.0))
      << read_file(dir + "/launch.log");
  const std::string log = read_file(dir + "/launch.log");
  EXPECT_NE(log.find("cable_gateway ended (exit status 75 (a driver fault)); restarting it in"), std::string::npos)
      << log;
  EXPECT_NE(log.find("refused_gateway ended (exit status 2), not restarted: a configuration error"), std::string::npos)
      << log;
  EXPECT_EQ(log.find("restarted refused_gateway"), std::string::npos) << log;
  std::printf("[plugins] supervised faulting gateway: restarts %.0f, driver_faults %.0f\n",
              value_of(status["cable_gateway"], "restarts"), value_of(status["cable_gateway"], "driver_faults"));
  lab.signal(SIGINT);
  EXPECT_EQ(lab.wait(std::chrono::seconds(15)), 0) << read_file(dir + "/launch.log");
}

TEST(DriverPlugin, TheExampleDriverDrivesThePlatformLoop) {
  constexpr int kDomain = 158;
  const std::string dir = scratch_dir("driver_plugin_example");
  // Found by name: build/bin/../lib/hx/drivers, as <prefix>/lib/hx/drivers when installed.
  const std::string config = cable_gateway_file(dir, "    plugin: libhx_example_cable_units.so\n    watchdog_ms: 20\n");
  ChildProcess scene("hx_demo_environment",
                     {"--config", source_dir() + "/config/cable/demo_env.yaml", "--log-level", "warn"}, kDomain,
                     dir + "/demo_env.log");
  ChildProcess solver("hx_tension_solver", {"--log-level", "warn"}, kDomain, dir + "/solver.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ChildProcess gateway("hx_cable_gateway", {"--config", config}, kDomain, dir + "/gateway.log");
  auto logs = [&] {
    return "--- gateway\n" + read_file(dir + "/gateway.log") + "--- solver\n" + read_file(dir + "/solver.log") +
           "--- demo_env\n" + read_file(dir + "/demo_env.log");
  };
  std::map<std::string, YAML::Node> status;
  ASSERT_TRUE(wait_until(
      [&] {
        status = status_by_name(kDomain);
        return status.count("cable_gateway") && status.count("tension_solver") &&
               value_of(status["cable_gateway"], "commands_accepted") > 2000;
      },
      30.0))
      << logs();
  const YAML::Node& g = status["cable_gateway"];
  EXPECT_EQ(g["state"].as<std::string>(), "running");
  EXPECT_EQ(value_of(g, "driver_faults"), 0.0);
  EXPECT_EQ(value_of(g, "driver_exceptions"), 0.0);
  EXPECT_EQ(value_of(g, "commands_rejected"), 0.0);
  EXPECT_GT(value_of(g, "answer_latency_p50_us"), 0.0) << "the solver's commands answer the gateway's states";
  EXPECT_NE(read_file(dir + "/gateway.log").find("driver " + std::string(std::getenv("HX_BINARY_DIR")) +
                                                 "/lib/hx/drivers/libhx_example_cable_units.so"),
            std::string::npos)
      << logs();
  std::printf("[plugins] example driver: commands accepted %.0f, answer latency p50 %.0f us, driver max cycle %.1f us\n",
              value_of(g, "commands_accepted"), value_of(g, "answer_latency_p50_us"), value_of(g, "driver_max_cycle_us"));
  for (ChildProcess* p : {&gateway, &solver, &scene}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(std::chrono::seconds(5)), 0) << logs();
  }
}

}  // namespace
}  // namespace hx::test
