// HX_SCENARIO_SECURITY=1: a scenario test's runs with DDS Security on every
// participant (ctest -L security: cable_scenario_secure_test,
// glove_scenario_secure_test). A fresh security directory with one identity
// per node, through `hx security init|add` as a lab would make it; the test
// process's own participants read as the recorder (every topic), and each
// node uses its own name (ChildProcess clears HX_SECURITY_IDENTITY).
//
// The test process then observes at SCHED_FIFO 40, above the nodes (20-30):
// the secure platform loop takes about 180 % of this 2-core machine (the
// solver 75 %, the gateway 62 %, the environment 42 %, against about 25 %
// each without security; docs/performance.md). Under normal scheduling the
// test's own readers were starved and lost 60-90 % of the samples it judges,
// and at FIFO 5 still up to 45 %. Preempting the nodes changes none of the
// figures: the gateway runs on its lockstep clock (cable_scenario_test.cc),
// and the observer only wakes for samples. Its children start under normal
// scheduling again (ChildProcess); each node sets its own priority.
#pragma once

#include <sched.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "support/child_process.h"

namespace hx::test {

class SecureRunIfAsked : public ::testing::Environment {
 public:
  /// identity -> role of every node the scenario starts.
  explicit SecureRunIfAsked(std::string name, std::vector<std::pair<std::string, std::string>> identities)
      : name_(std::move(name)), identities_(std::move(identities)) {}
  void SetUp() override {
    const char* on = std::getenv("HX_SCENARIO_SECURITY");
    if (!on || std::string(on) != "1") return;
    const std::string dir = scratch_dir(name_ + "_security") + "/lab";
    const std::string hx = binary_dir() + "/hx security ";
    std::vector<std::string> commands = {hx + "init " + dir, hx + "add " + dir + " recorder --role recorder"};
    for (const auto& [identity, role] : identities_) commands.push_back(hx + "add " + dir + " " + identity + " --role " + role);
    for (const std::string& c : commands) {
      int code = -1;
      const std::string out = run_capture(c + " 2>&1", &code);
      ASSERT_EQ(code, 0) << c << "\n" << out;
    }
    setenv("HX_SECURITY_DIR", dir.c_str(), 1);
    setenv("HX_SECURITY_IDENTITY", "recorder", 1);
    sched_param priority{};
    priority.sched_priority = 40;
    const bool fifo = sched_setscheduler(0, SCHED_FIFO, &priority) == 0;
    std::printf("[%s] DDS Security on every participant: %s; this process observes %s\n", name_.c_str(), dir.c_str(),
                fifo ? "at SCHED_FIFO 40" : "under normal scheduling (SCHED_FIFO refused: not root?)");
  }

 private:
  std::string name_;
  std::vector<std::pair<std::string, std::string>> identities_;
};

}  // namespace hx::test
