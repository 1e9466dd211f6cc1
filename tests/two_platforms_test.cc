// Supervision per instance (issue 23, point 4), between real processes on
// DDS domain 123: a lab file that declares two platforms (devices a and b)
// is started by hx launch, which starts each platform's tension solver and
// cable gateway with --platform (tension_solver and cable_gateway for a,
// tension_solver_b and cable_gateway_b for b). kill -9 of platform a's
// solver makes only a safe: a's gateway times the commands out (every
// string to Tmin, counted in its command_timeouts) until hx launch has
// restarted the solver, and then accepts the new solver's commands; b's
// solver and gateway are the same processes throughout, b's commands go on
// and its gateway times out no more than before the kill.
//
// Both gateways run on the simulated platform's lockstep clock (as
// cable_scenario_test, which says why): two 1 kHz platforms on this 2-core
// machine would otherwise time out on the host's stalls, and the test would
// judge the scheduler instead of the supervision. No environment: each
// solver answers in free space (zero wrench). Nothing here is timed; the
// figures of a lost solver are cable_scenario_test's and docs/reliability.md's.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>

#include "support/child_process.h"
#include "support/lockstep_gateway.h"
#include "support/status.h"

namespace hx::test {
namespace {

constexpr int kDomain = 123;

pid_t pid_of(const YAML::Node& component) { return component["pid"].as<pid_t>(); }

/// The gateways' and solvers' figures, for a failure's message.
std::string figures(const std::map<std::string, YAML::Node>& status) {
  std::string out;
  for (const auto& [name, component] : status) {
    out += name + " pid " + component["pid"].as<std::string>() + ":";
    for (const char* v : {"commands_accepted", "command_timeouts", "safe_state", "second_writer_samples", "restarts"})
      if (component["values"][v]) out += std::string(" ") + v + " " + component["values"][v].as<std::string>();
    out += "\n";
  }
  return out;
}

/// The lockstep gateway configuration with its wait for each state's answer.
std::string write_gateway_config(const std::string& dir, const std::string& name, double lockstep_wait_ms) {
  YAML::Node root = lockstep_gateway_config();
  root["gateway"]["lockstep_wait_ms"] = lockstep_wait_ms;
  return write_yaml(root, dir + "/" + name);
}

/// The lab: two platforms, declared once; the gateways after their solvers.
/// b's gateway waits up to 100 ms for each answer (the default: a stalled
/// host pauses its simulation); a's only 2 ms, so that with its solver gone
/// a's simulated time runs on and its guard times out (5 ms), as a real
/// device's would, instead of pausing until the restarted solver answers.
std::string write_lab(const std::string& dir) {
  const std::string file = dir + "/two_platforms.yaml";
  std::ofstream(file) << "name: two_platforms_test\n"
                         "working_directory: .\n"
                         "devices:\n"
                         "  - name: a\n"
                         "    kind: platform\n"
                         "    nodes:\n"
                         "      cable_gateway: {args: [--config, "
                      << write_gateway_config(dir, "gateway_a.yaml", 2.0)
                      << ", --log-level, warn]}\n"
                         "  - {name: b, kind: platform}\n"
                         "device_nodes:\n"
                         "  tension_solver: {args: [--log-level, warn]}\n"
                         "  cable_gateway: {args: [--config, "
                      << write_gateway_config(dir, "gateway_b.yaml", 100.0) << ", --log-level, warn], start_delay_s: 1.0}\n";
  return file;
}

TEST(TwoPlatforms, KillingPlatformAsSolverMakesOnlyASafeWhileBsCommandsGoOn) {
  const std::string dir = scratch_dir("two_platforms");
  ChildProcess lab("hx", {"launch", write_lab(dir), "--duration", "90"}, kDomain, dir + "/launch.log");
  std::map<std::string, YAML::Node> before;
  ASSERT_TRUE(wait_until(
      [&] {
        before = status_by_name(kDomain);
        for (const char* n : {"tension_solver", "cable_gateway", "tension_solver_b", "cable_gateway_b"})
          if (!before.count(n)) return false;
        return value_of(before["cable_gateway"], "commands_accepted") > 500 &&
               value_of(before["cable_gateway_b"], "commands_accepted") > 500;
      },
      40.0))
      << read_file(dir + "/launch.log");
  // (A gateway may count one timeout at its start, before its solver's
  // commands flow: b's count must not change from here on.)
  const double b_timeouts_before = value_of(before["cable_gateway_b"], "command_timeouts");
  const double a_timeouts_before = value_of(before["cable_gateway"], "command_timeouts");
  const pid_t solver_a = pid_of(before["tension_solver"]);
  const pid_t solver_b = pid_of(before["tension_solver_b"]);
  const pid_t gateway_a = pid_of(before["cable_gateway"]);
  const pid_t gateway_b = pid_of(before["cable_gateway_b"]);
  ASSERT_EQ(kill(solver_a, SIGKILL), 0);

  // a: safe (its commands timed out: Tmin), the solver restarted, a's
  // commands accepted again from the new solver.
  std::map<std::string, YAML::Node> after;
  ASSERT_TRUE(wait_until(
      [&] {
        after = status_by_name(kDomain);
        return after.count("tension_solver") && after.count("cable_gateway") &&
               pid_of(after["tension_solver"]) != solver_a &&
               value_of(after["cable_gateway"], "command_timeouts") > a_timeouts_before &&
               value_of(after["cable_gateway"], "safe_state") == 0.0 &&
               value_of(after["cable_gateway"], "commands_accepted") >
                   value_of(before["cable_gateway"], "commands_accepted") + 500;
      },
      30.0))
      << figures(after) << read_file(dir + "/launch.log");
  EXPECT_EQ(value_of(after["tension_solver"], "restarts"), 1.0);
  EXPECT_EQ(pid_of(after["cable_gateway"]), gateway_a);
  // b: the same processes, its commands went on, never a timeout.
  ASSERT_TRUE(after.count("cable_gateway_b") && after.count("tension_solver_b"));
  EXPECT_EQ(pid_of(after["tension_solver_b"]), solver_b);
  EXPECT_EQ(pid_of(after["cable_gateway_b"]), gateway_b);
  EXPECT_GT(value_of(after["cable_gateway_b"], "commands_accepted"),
            value_of(before["cable_gateway_b"], "commands_accepted"));
  EXPECT_EQ(value_of(after["cable_gateway_b"], "command_timeouts"), b_timeouts_before) << figures(after);
  EXPECT_EQ(value_of(after["cable_gateway_b"], "safe_state"), 0.0);
  EXPECT_EQ(value_of(after["tension_solver_b"], "restarts"), 0.0);
  const std::string log = read_file(dir + "/launch.log");
  EXPECT_NE(log.find("tension_solver ended (killed by signal 9 (Killed)); restarting it"), std::string::npos) << log;
  EXPECT_EQ(log.find("tension_solver_b ended"), std::string::npos) << log;
  EXPECT_EQ(log.find("cable_gateway_b ended"), std::string::npos) << log;
  std::printf("[two platforms] a: command_timeouts %.0f -> %.0f; b: %.0f commands accepted, command_timeouts %.0f "
              "before the kill and after\n",
              a_timeouts_before, value_of(after["cable_gateway"], "command_timeouts"),
              value_of(after["cable_gateway_b"], "commands_accepted"), b_timeouts_before);

  lab.signal(SIGINT);
  EXPECT_EQ(lab.wait(std::chrono::seconds(15)), 0) << read_file(dir + "/launch.log");
}

}  // namespace
}  // namespace hx::test
