// Roles and ports agree (issue 22, point 5). Every real node is started with
// --list-ports (run_component: the component constructed from its default
// configuration, its ports printed, no loop run) and what it declares is
// compared with the grants of its security role (hx::security::roles(),
// components/core/src/topics.cc), both ways:
//   - every declared port is granted (run_component also refuses to start a
//     component with an ungranted port, so this direction holds at every
//     start of every node, not only here);
//   - every topic a component's role grants by name (not by pattern) is
//     declared by that component in one of the configurations below (a
//     grant nobody uses would widen what a stolen identity may do).
// Domain 119.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hx/core/security.h"
#include "support/child_process.h"

namespace hx {
namespace {

using test::binary_dir;
using test::source_dir;

constexpr int kDomain = 119;

/// One way to start a node: its program, the role it runs under, its arguments.
struct NodeRun {
  std::string program;
  std::string role;
  std::vector<std::string> args;
};

std::vector<NodeRun> node_runs() {
  const std::string scene = source_dir() + "/config/scenes/small.yaml";
  return {
      {"hx_cable_gateway", "cable_gateway", {}},  // the sim driver: hx/cable/a/sim_truth too
      {"hx_dexmo_gateway", "dexmo_gateway", {}},
      {"hx_dexmo_gateway", "dexmo_gateway", {"--hand-from-platform"}},  // reads hx/cable/a/sim_truth
      {"hx_tension_solver", "tension_solver", {}},
      {"hx_lookup_service", "lookup_service", {}},
      {"hx_frames", "frames", {}},
      {"hx_scene_service", "scene_service", {"--scene", scene}},
      {"hx_analytic_scene", "scene_service", {}},  // the scene service's stand-in, under its role
      {"hx_view", "view", {"--scene", scene}},
      {"hx_demo_environment", "demo_environment", {}},
      {"hx_demo_environment", "demo_environment", {"--world"}},  // hx_world's boxes: object_wrench
      {"hx_world", "world", {}},
  };
}

struct Listed {
  std::string role;
  std::set<std::string> writes, reads;
};

/// The node's --list-ports output; fails the test when it does not exit 0.
Listed list_ports(const NodeRun& run) {
  std::string command = "HX_DOMAIN=" + std::to_string(kDomain) + " " + binary_dir() + "/" + run.program;
  for (const std::string& a : run.args) command += " '" + a + "'";
  command += " --list-ports --log-level warn";
  int exit_code = -1;
  const std::string out = test::run_capture(command, &exit_code);
  EXPECT_EQ(exit_code, 0) << command << "\n" << out;
  // Only the list's lines: what a node logs in configure(), before its
  // runtime sends the log to stderr, reaches stdout too.
  Listed listed;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string word, topic, extra;
    if (!(words >> word >> topic) || (words >> extra)) continue;
    if (word == "role") listed.role = topic;
    else if (word == "writes") listed.writes.insert(topic);
    else if (word == "reads") listed.reads.insert(topic);
  }
  return listed;
}

bool is_pattern(const std::string& grant) { return grant.find_first_of("*?[") != std::string::npos; }

TEST(Ports, EveryNodeDeclaresExactlyWhatItsRoleGrants) {
  std::map<std::string, Listed> by_role;  // the union over the runs of each role
  for (const NodeRun& run : node_runs()) {
    SCOPED_TRACE(run.program);
    const Listed listed = list_ports(run);
    EXPECT_EQ(listed.role, run.role);
    const security::Role* role = security::find_role(run.role);
    ASSERT_NE(role, nullptr) << run.role;
    EXPECT_EQ(listed.writes.count("hx/diagnostics/status"), 1u);
    for (const std::string& t : listed.writes)
      EXPECT_TRUE(security::may_publish(*role, t)) << run.program << " writes " << t << ", which role " << run.role
                                                   << " does not grant";
    for (const std::string& t : listed.reads)
      EXPECT_TRUE(security::may_subscribe(*role, t)) << run.program << " reads " << t << ", which role " << run.role
                                                     << " does not grant";
    Listed& all = by_role[run.role];
    all.writes.insert(listed.writes.begin(), listed.writes.end());
    all.reads.insert(listed.reads.begin(), listed.reads.end());
  }
  for (const auto& [name, declared] : by_role) {
    const security::Role* role = security::find_role(name);
    ASSERT_NE(role, nullptr) << name;
    for (const std::string& t : role->publishes) {
      if (is_pattern(t)) continue;
      EXPECT_EQ(declared.writes.count(t), 1u) << "role " << name << " grants writing " << t
                                              << ", which none of its nodes declares";
    }
    for (const std::string& t : role->subscribes) {
      if (is_pattern(t)) continue;
      EXPECT_EQ(declared.reads.count(t), 1u) << "role " << name << " grants reading " << t
                                             << ", which none of its nodes declares";
    }
  }
}

TEST(Ports, EveryComponentRoleIsRunHere) {
  // The roles of tools (no hx::Component: they read and write by name) are
  // checked by their own tests; every other role is a component's and must
  // be among the runs above, or its grants would go unchecked.
  std::set<std::string> run_roles;
  for (const NodeRun& run : node_runs()) run_roles.insert(run.role);
  for (const security::Role& r : security::roles()) {
    if (security::is_tool_role(r.name)) continue;
    EXPECT_EQ(run_roles.count(r.name), 1u) << "role " << r.name << " has no node run here";
  }
}

}  // namespace
}  // namespace hx
