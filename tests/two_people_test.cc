// Two people, two platforms, across hosts (issue 23, point 5; ctest -L
// multihost, root), DDS domain 150: config/deploy/two_people.yaml in four
// network namespaces (support/netns_lab.h: a bridge of their own, the
// addresses 10.88.0.21-24 only inside them, removed in every case).
// Platform a's gateway runs on device-a, b's on device-b; the frames, each
// platform's demo scene (hx_demo_environment: walls 300 mm apart) and both
// tension solvers on compute; the recorder on the workstation. Each
// simulated person pushes 10 N into the +x wall of their platform's scene
// (config/cable/trajectories/wall_push.yaml, cable_scenario_test's push).
// From the workstation's recording, with the single-platform scenario's
// analysis (support/wall_contact.h), for each of a and b:
//   - steady penetration <= 0.6 mm (one platform: 0.588 mm, the static
//     prediction push / (k_wall + k_arm); docs/performance.md);
//   - no sustained oscillation (x peak-to-peak < 0.5 mm, felt-force std
//     < 0.5 N), the wall pushing back, the radius at its 85 mm stop;
// and the recording holds every loop topic of both platforms (hx info).
//
// The lockstep clock: the four hosts share this machine's 2 cores, and two
// 1 kHz platforms with their loops across hosts overload it (as on one host:
// two_platforms_test), so the simulated platforms run on their lockstep
// clock here (gateway.clock; cable_scenario_test's write_gateway_config says
// why), and the solvers wait for each state's wrench as in
// cable_scenario_test. For the same reason the workstation's recorder runs
// at SCHED_FIFO 10 (below the loops' 20 and 30) and the test's hx status at
// 5: under normal scheduling, beside the loops and whatever else this
// machine runs, the recorder's sockets overflowed (40-86 % of the 1 kHz
// samples lost, counted in the workstation's UDP RcvbufErrors, printed) and
// hx status saw nobody for 90 s, where a workstation of its own has its own
// cores. The shipped lab file keeps the realtime clock and normal
// scheduling for the recorder, for separate machines. Nothing here is
// timed: the loops' latencies across hosts are multihost_test's.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/recorder/mcap_reader.h"
#include "support/child_process.h"
#include "support/lockstep_gateway.h"
#include "support/netns_lab.h"
#include "support/recorded_messages.h"
#include "support/wall_contact.h"

namespace hx::test {
namespace {

constexpr int kDomain = 150;
constexpr double kEndS = 6.0, kSteadyS = 2.0;  // cable_scenario_test's wall run
// SCHED_FIFO for the workstation's recorder and the test's hx status (the header says why).
constexpr int kRecorderPriority = 10, kToolPriority = 5;
const std::vector<std::string> kPlatforms = {"a", "b"};
// Both platforms' loop: state -> effector -> wrench request -> command, and the simulation's truth.
const std::vector<std::string> kLoopTopics = {"state", "effector", "wrench_request", "command", "sim_truth"};

/// The lab file as shipped, with this checkout as working directory, the
/// recordings in `dir`, the gateways on the lockstep clock and the solvers
/// waiting for each state's wrench (cable_scenario_test's settings); its
/// hosts in `hosts`.
std::string write_lab(const std::string& dir, NetLab::Hosts& hosts) {
  YAML::Node lab = YAML::LoadFile(source_dir() + "/config/deploy/two_people.yaml");
  lab["working_directory"] = source_dir();
  for (YAML::Node node : lab["nodes"]) {
    for (YAML::Node arg : node["args"])
      if (arg.as<std::string>() == "recordings") arg = dir + "/recordings";
    // The workstation's own CPU, on a machine shared with the loops: above
    // everything under normal scheduling, below the loops (20, 30).
    if (node["name"].as<std::string>() == "recorder") {
      node["args"].push_back("--priority");
      node["args"].push_back(std::to_string(kRecorderPriority));
    }
  }
  const std::string gateway = write_yaml(lockstep_gateway_config(), dir + "/gateway_lockstep.yaml");
  YAML::Node gateway_args = lab["device_nodes"]["cable_gateway"]["args"];
  for (const std::string& a : {std::string("--config"), gateway, std::string("--log-level"), std::string("warn")})
    gateway_args.push_back(a);
  YAML::Node solver_args(YAML::NodeType::Sequence);
  for (const char* a : {"--wrench-budget-us", "50000", "--wrench-timeout-ms", "1000", "--log-level", "warn"})
    solver_args.push_back(a);
  lab["device_nodes"]["tension_solver"]["args"] = solver_args;
  for (const YAML::Node& h : lab["hosts"])
    hosts.emplace_back(h["name"].as<std::string>(), h["address"].as<std::string>());
  return write_yaml(lab, dir + "/lab.yaml");
}

/// Every one of `names` is seen running.
bool running(const std::map<std::string, YAML::Node>& status, const std::vector<std::string>& names) {
  for (const std::string& n : names)
    if (!status.count(n) || status.at(n)["state"].as<std::string>() != "running") return false;
  return true;
}

double commands_accepted(const std::map<std::string, YAML::Node>& status, const std::string& component) {
  const auto it = status.find(component);
  if (it == status.end() || !it->second["values"]["commands_accepted"]) return 0.0;
  return it->second["values"]["commands_accepted"].as<double>();
}

/// The components seen, with their hosts and loop figures, for a failure's message.
std::string describe(const std::map<std::string, YAML::Node>& status) {
  std::string out = "components seen:\n";
  for (const auto& [name, c] : status) {
    out += "  " + name + " (" + c["host"].as<std::string>() + ", " + c["state"].as<std::string>() + ")";
    for (const char* v : {"commands_accepted", "command_timeouts", "lockstep_waits_expired", "wrench_stale"})
      if (c["values"][v]) out += std::string(" ") + v + " " + c["values"][v].as<std::string>();
    out += "\n";
  }
  return out;
}

/// One platform's loop, as the workstation recorded it, in seq order.
struct PlatformRecording {
  std::vector<hx::CableSimTruth> truths;
  std::vector<hx::CableState> states;
};

std::map<std::string, PlatformRecording> read_recording(const std::string& file) {
  std::map<std::string, PlatformRecording> out;
  recorder::McapReader reader = recorder::McapReader::openFile(file);
  hx::CableSimTruth truth;
  hx::CableState state;
  reader.readMessages(recorder::ReadOrder::kLogTime, [&](const recorder::MessageView& m) {
    for (const std::string& p : kPlatforms) {
      if (m.channel->topic == "hx/cable/" + p + "/sim_truth" && decode<hx::CableSimTruthPubSubType>(m, truth))
        out[p].truths.push_back(truth);
      else if (m.channel->topic == "hx/cable/" + p + "/state" && decode<hx::CableStatePubSubType>(m, state))
        out[p].states.push_back(state);
    }
    return true;
  });
  for (auto& [p, r] : out) {
    std::sort(r.truths.begin(), r.truths.end(),
              [](const auto& x, const auto& y) { return x.header().seq() < y.header().seq(); });
    std::sort(r.states.begin(), r.states.end(),
              [](const auto& x, const auto& y) { return x.header().seq() < y.header().seq(); });
  }
  return out;
}

/// Simulation time at which the gateway first accepted a command, dated by
/// the commands it had accepted by each recorded state: state k with n
/// accepted took its first at cycle k - n + 1 or earlier (at most one a
/// cycle), exactly that when it took one every cycle since (lockstep). So a
/// recording that missed the first states (the recorder matches a gateway's
/// writers some 100 ms to 1 s after they appear) never dates it too early.
/// (One platform observed from its start: cable_scenario_test's first state
/// with a command, the same time.) -1 when none; state k and truth k are one cycle.
double first_command_sim_time_s(const PlatformRecording& r) {
  uint64_t seq = 0;
  for (const hx::CableState& s : r.states) {
    if (s.commands_accepted() == 0 || s.commands_accepted() > s.header().seq()) continue;
    const uint64_t first = s.header().seq() - s.commands_accepted() + 1;
    if (seq == 0 || first < seq) seq = first;
  }
  if (seq == 0) return -1.0;
  for (const hx::CableSimTruth& t : r.truths)
    if (t.header().seq() >= seq) return t.sim_time_s();
  return -1.0;
}

/// The gateway's safety timeouts from `from_s` to `to_s` of simulation (state seq k: k ms).
uint64_t timeouts_between(const PlatformRecording& r, double from_s, double to_s) {
  uint64_t first = 0, last = 0;
  bool any = false;
  for (const hx::CableState& s : r.states) {
    const double t = static_cast<double>(s.header().seq()) * 1e-3;
    if (t < from_s || t > to_s) continue;
    if (!any) first = s.command_timeouts();
    last = s.command_timeouts();
    any = true;
  }
  return last - first;
}

/// One person's wall contact, judged as the single platform's.
WallFigures judge_wall(const std::string& platform, const PlatformRecording& r, const WallSetup& w,
                       const YAML::Node& scene) {
  WallContact contact(w, first_command_sim_time_s(r), kEndS, kSteadyS);
  for (const hx::CableSimTruth& t : r.truths) contact.add(t);
  WallFigures f = contact.figures();
  f.timeouts = timeouts_between(r, f.first_command_s, kEndS);
  const std::string who = "platform " + platform;
  print_wall_figures("two people, " + who, w, f, scene["wall_stiffness_n_per_m"].as<double>(),
                     scene["frame_half_width_m"][0].as<double>(), kSteadyS);
  expect_loop_closed_before_contact(w, f, who);
  expect_wall_holds(f, 0.6e-3, who);
  return f;
}

/// The workstation's file holds each platform's loop topics: at least 5000
/// messages each of the >= 6 s at 1 kHz (hx info's counts, printed).
void expect_both_platforms_recorded(const std::string& file) {
  int code = -1;
  const std::string out = run_capture(binary_dir() + "/hx info --json " + file + " 2>&1", &code);
  ASSERT_EQ(code, 0) << out;
  std::map<std::string, YAML::Node> topics;
  for (const YAML::Node& t : YAML::Load(out)["topics"]) topics[t["topic"].as<std::string>()] = t;
  for (const std::string& p : kPlatforms) {
    std::string line = "[two people] recorded on the workstation, platform " + p + ":";
    for (const std::string& name : kLoopTopics) {
      const std::string topic = "hx/cable/" + p + "/" + name;
      ASSERT_TRUE(topics.count(topic)) << topic << " is not in the recording\n" << out;
      const long messages = topics[topic]["messages"].as<long>();
      const long missing = topics[topic]["seq_missing"] ? topics[topic]["seq_missing"].as<long>() : -1;
      line += " " + name + " " + std::to_string(messages) + " (" + std::to_string(missing) + " missing)";
      EXPECT_GE(messages, 5000) << topic;
    }
    std::printf("%s\n", line.c_str());
  }
}

/// Runs the lab: the compute host and the workstation first (each gateway's
/// simulation starts with it, and its hand reaches the wall 1.15 s later),
/// then the device hosts, until both simulations are past kEndS; stops every
/// host. Where each component ran, as hx status on the workstation saw it,
/// and the hosts' UDP counters are checked and printed.
void run_lab(const NetLab& net, const NetLab::Hosts& hosts, const std::string& dir, const std::string& lab) {
  std::map<std::string, std::unique_ptr<ChildProcess>> launchers;
  auto logs = [&] {
    std::string text;
    for (const auto& [host, h] : hosts) text += "--- " + host + "\n" + read_file(dir + "/" + host + ".log");
    return text;
  };
  for (const char* host : {"compute", "workstation"}) launchers[host] = net.launch_host(host, lab, dir, kDomain, 120);
  const pid_t ws = launchers["workstation"]->pid();
  std::map<std::string, YAML::Node> s;
  std::map<std::string, std::string> hosts_seen;  // component -> host, over every status
  auto status = [&] {
    s = status_on(ws, dir, "workstation", kDomain, kToolPriority);
    for (const auto& [name, c] : s) hosts_seen[name] = c["host"].as<std::string>();
    return s;
  };
  auto launchers_running = [&] {
    for (auto& [host, l] : launchers)
      if (!l->running()) return false;
    return true;
  };
  ASSERT_TRUE(wait_until(
                  [&] {
                    return !launchers_running() ||
                           running(status(), {"frames", "demo_environment", "demo_environment_b", "tension_solver",
                                              "tension_solver_b", "recorder"});
                  },
                  60.0) &&
              launchers_running())
      << describe(s) << logs();
  for (const char* host : {"device-a", "device-b"}) launchers[host] = net.launch_host(host, lab, dir, kDomain, 120);
  // Both simulations past kEndS (a gateway accepts at most one command a
  // cycle, a cycle being 1 ms of simulation).
  ASSERT_TRUE(wait_until(
                  [&] {
                    if (!launchers_running()) return true;
                    status();
                    return commands_accepted(s, "cable_gateway") > kEndS * 1000 + 100 &&
                           commands_accepted(s, "cable_gateway_b") > kEndS * 1000 + 100;
                  },
                  90.0) &&
              launchers_running())
      << describe(s) << logs();
  const std::map<std::string, std::string> expected_hosts = {
      {"cable_gateway", "device-a"},   {"cable_gateway_b", "device-b"},  {"tension_solver", "compute"},
      {"tension_solver_b", "compute"}, {"demo_environment", "compute"},  {"demo_environment_b", "compute"},
      {"recorder", "workstation"}};
  for (const auto& [component, host] : expected_hosts)
    EXPECT_EQ(hosts_seen.count(component) ? hosts_seen[component] : "(not seen)", host) << component;
  // What departed from a clean lockstep (a state's answer later than the
  // gateway's wait, a command solved for an older wrench than its own).
  auto figure = [&](const std::string& component, const char* name) {
    const YAML::Node v = s.count(component) ? s.at(component)["values"][name] : YAML::Node();
    return v ? v.as<std::string>() : std::string("?");
  };
  for (const char* p : {"a", "b"}) {
    const std::string suffix = std::string(p) == "a" ? "" : std::string("_") + p;
    std::printf("[two people] platform %s: cable_gateway%s lockstep_waits_expired %s, command_timeouts %s; "
                "tension_solver%s wrench_stale %s\n",
                p, suffix.c_str(), figure("cable_gateway" + suffix, "lockstep_waits_expired").c_str(),
                figure("cable_gateway" + suffix, "command_timeouts").c_str(), suffix.c_str(),
                figure("tension_solver" + suffix, "wrench_stale").c_str());
  }
  for (const char* host : {"workstation", "compute"})
    std::printf("[two people] %s's UDP: %s\n", host, net.udp_counters(host).c_str());
  for (auto& [host, l] : launchers) l->signal(SIGINT);
  for (auto& [host, l] : launchers) EXPECT_EQ(l->wait(std::chrono::seconds(20)), 0) << host << "\n" << logs();
}

TEST(TwoPeople, EachPersonsWallContactAcrossHostsHoldsTheSinglePlatformFigures) {
  if (geteuid() != 0) GTEST_FAIL() << "the multihost tests make network namespaces: run them as root";
  const std::string dir = scratch_dir("two_people");
  NetLab::Hosts hosts;
  const std::string lab = write_lab(dir, hosts);
  const NetLab net("hxtp", hosts);
  ASSERT_TRUE(net.ok()) << "could not create the network namespaces (ip netns, veth, bridge)";
  run_lab(net, hosts, dir, lab);
  if (HasFatalFailure()) return;

  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/recordings"))
    if (e.path().extension() == ".mcap") files.push_back(e.path().string());
  ASSERT_EQ(files.size(), 1u) << "the workstation's recorder wrote one file";
  expect_both_platforms_recorded(files[0]);
  const std::map<std::string, PlatformRecording> recording = read_recording(files[0]);
  const YAML::Node scene = YAML::LoadFile(source_dir() + "/config/cable/demo_env.yaml");
  const WallSetup w = wall_setup_from(YAML::LoadFile(source_dir() + "/config/cable/trajectories/wall_push.yaml"));
  // The shipped push is the single-platform scenario's, against this scene's wall.
  const WallSetup single = wall_setup(scene["frame_half_width_m"][0].as<double>());
  EXPECT_EQ(w.trajectory(), single.trajectory());
  std::string judged = "[two people] judged:";
  for (const std::string& p : kPlatforms) {
    ASSERT_TRUE(recording.count(p)) << "nothing of platform " << p << " recorded";
    const WallFigures f = judge_wall(p, recording.at(p), w, scene);
    char text[200];
    std::snprintf(text, sizeof(text),
                  " platform %s steady penetration max %.3f mm, x peak-to-peak %.4f mm, felt std %.4f N;", p.c_str(),
                  f.steady_max_penetration_m * 1e3, f.steady_x_p2p_m * 1e3, f.steady_felt_std_n);
    judged += text;
  }
  std::printf("%s\n", judged.c_str());
}

}  // namespace
}  // namespace hx::test
