// Two people lift one box together across three hosts (issue 27, "Two
// people, one box, three hosts"; ctest -L multihost, root), DDS domain 171:
// config/deploy/two_people_lift.yaml in three network namespaces
// (support/netns_lab.h): platform a's gateway on device-a, b's on device-b,
// the world (hx_world: a 1 kg bar on a pedestal, config/scenes/lift.yaml),
// both demo environments (the hand-bar coupling with friction), both tension
// solvers and the recorder on compute. Each simulated person's open hand
// rises under one end of the bar (config/cable/trajectories/lift_a.yaml,
// lift_b.yaml) and holds it. From the compute host's recording:
//   - each person feels about half of its weight while it is held level
//     (the felt force's z within 15 % of m g / 2);
//   - held level and still: lifted off the pedestal, tilted under 1 degree,
//     its height's peak-to-peak under 1 mm (no oscillation);
//   - the energy audit: over the whole run the bar's kinetic plus potential
//     energy never exceeds the work the hands did on it so far (the forces
//     hx_world applied in each step, WorldObject.applied_*, times the step's
//     mean velocity) by more than 1 % of the run's work; every step is in
//     the file (the excess relative to the work done so far is printed);
//   - replayed: hx_world --replay re-steps the recording from the scene file
//     with each step's recorded forces and repeats every recorded pose
//     within 1e-9 m (bit-identical); with a heavier bar it does not (exit 1).
// The gateways run on their lockstep clock and the solvers wait for each
// state's wrench, as in two_people_test (which says why); the recorder at
// SCHED_FIFO 10, below the loops. Figures as [world lift] lines.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/worldPubSubTypes.h"
#include "support/child_process.h"
#include "support/lockstep_gateway.h"
#include "support/netns_lab.h"
#include "support/recorded_messages.h"

namespace hx::test {
namespace {

constexpr int kDomain = 171;
constexpr double kHoldFromS = 2.5, kHoldToS = 4.8, kEndS = 5.0;  // simulation time of each gateway
constexpr int kRecorderPriority = 10, kToolPriority = 5;          // two_people_test's
const std::vector<std::string> kPlatforms = {"a", "b"};

/// The shipped lab file with three hosts, this checkout as working
/// directory, a recorder on compute, the gateways on the lockstep clock.
std::string write_lab(const std::string& dir, NetLab::Hosts& hosts) {
  YAML::Node lab = YAML::LoadFile(source_dir() + "/config/deploy/two_people_lift.yaml");
  lab["working_directory"] = source_dir();
  hosts = {{"device-a", "10.88.0.31"}, {"device-b", "10.88.0.32"}, {"compute", "10.88.0.33"}};
  for (const auto& [name, address] : hosts) {
    YAML::Node h;
    h["name"] = name;
    h["address"] = address;
    lab["hosts"].push_back(h);
  }
  const std::string gateway = write_yaml(lockstep_gateway_config(), dir + "/gateway_lockstep.yaml");
  for (YAML::Node device : lab["devices"]) {
    device["host"] = "device-" + device["name"].as<std::string>();
    for (const std::string& a : {std::string("--config"), gateway, std::string("--log-level"), std::string("warn")})
      device["nodes"]["cable_gateway"]["args"].push_back(a);
  }
  YAML::Node solver_args(YAML::NodeType::Sequence);
  for (const char* a : {"--wrench-budget-us", "50000", "--wrench-timeout-ms", "1000", "--log-level", "warn"})
    solver_args.push_back(a);
  lab["device_nodes"]["tension_solver"]["host"] = "compute";
  lab["device_nodes"]["tension_solver"]["args"] = solver_args;
  for (YAML::Node node : lab["nodes"]) node["host"] = "compute";
  YAML::Node recorder;
  recorder["name"] = "recorder";
  recorder["host"] = "compute";
  recorder["command"] = "hx_recorder";
  for (const std::string& a : {std::string("--name"), std::string("recorder"), std::string("--output-dir"),
                               dir + "/recordings", std::string("--priority"), std::to_string(kRecorderPriority)})
    recorder["args"].push_back(a);
  lab["nodes"].push_back(recorder);
  return write_yaml(lab, dir + "/lab.yaml");
}

double commands_accepted(const std::map<std::string, YAML::Node>& status, const std::string& component) {
  const auto it = status.find(component);
  if (it == status.end() || !it->second["values"]["commands_accepted"]) return 0.0;
  return it->second["values"]["commands_accepted"].as<double>();
}

/// Runs the lab, compute first, then the device hosts, until both
/// simulations are past kEndS; the component -> host map hx status saw.
std::map<std::string, std::string> run_lab(const NetLab& net, const NetLab::Hosts& hosts, const std::string& dir,
                                           const std::string& lab) {
  std::map<std::string, std::unique_ptr<ChildProcess>> launchers;
  std::map<std::string, std::string> seen;
  const auto logs = [&] {
    std::string text;
    for (const auto& [host, h] : hosts) text += "--- " + host + "\n" + read_file(dir + "/" + host + ".log");
    return text;
  };
  launchers["compute"] = net.launch_host("compute", lab, dir, kDomain, 120);
  std::map<std::string, YAML::Node> s;
  const auto status = [&] {
    s = status_on(launchers["compute"]->pid(), dir, "compute", kDomain, kToolPriority);
    for (const auto& [name, c] : s) seen[name] = c["host"].as<std::string>();
  };
  const auto all_running = [&] {
    for (auto& [host, l] : launchers)
      if (!l->running()) return false;
    return true;
  };
  EXPECT_TRUE(wait_until(
                  [&] {
                    if (!all_running()) return true;
                    status();
                    for (const char* c : {"world", "demo_environment", "demo_environment_b", "tension_solver",
                                          "tension_solver_b", "recorder"})
                      if (!s.count(c)) return false;
                    return true;
                  },
                  60.0) &&
              all_running())
      << logs();
  for (const char* host : {"device-a", "device-b"}) launchers[host] = net.launch_host(host, lab, dir, kDomain, 120);
  EXPECT_TRUE(wait_until(
                  [&] {
                    if (!all_running()) return true;
                    status();
                    return commands_accepted(s, "cable_gateway") > kEndS * 1000 + 100 &&
                           commands_accepted(s, "cable_gateway_b") > kEndS * 1000 + 100;
                  },
                  120.0) &&
              all_running())
      << logs();
  for (auto& [host, l] : launchers) l->signal(SIGINT);
  for (auto& [host, l] : launchers) EXPECT_EQ(l->wait(std::chrono::seconds(20)), 0) << host << "\n" << logs();
  return seen;
}

struct Recorded {
  std::vector<std::pair<uint64_t, hx::WorldObjects>> worlds;                      // log time, state
  std::map<std::string, std::vector<std::pair<uint64_t, hx::CableSimTruth>>> truths;  // per platform
};

Recorded read_recording(const std::string& file) {
  Recorded out;
  recorder::McapReader reader = recorder::McapReader::openFile(file);
  hx::WorldObjects world;
  hx::CableSimTruth truth;
  reader.readMessages(recorder::ReadOrder::kLogTime, [&](const recorder::MessageView& m) {
    if (m.channel->topic == "hx/world/objects" && decode<hx::WorldObjectsPubSubType>(m, world) &&
        !world.objects().empty())
      out.worlds.emplace_back(m.log_time_ns, world);
    for (const std::string& p : kPlatforms)
      if (m.channel->topic == "hx/cable/" + p + "/sim_truth" && decode<hx::CableSimTruthPubSubType>(m, truth))
        out.truths[p].emplace_back(m.log_time_ns, truth);
    return true;
  });
  std::sort(out.worlds.begin(), out.worlds.end(),
            [](const auto& x, const auto& y) { return x.second.step() < y.second.step(); });
  return out;
}

Eigen::Vector3d vec(const hx::Vector3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Quaterniond quat(const hx::Quaternion& q) { return {q.w(), q.x(), q.y(), q.z()}; }

/// The bar's kinetic plus potential energy (above `z0`), its principal
/// inertia that of a uniform box of `size` (the scene gives no inertia).
double energy(const hx::WorldObject& o, double mass, const Eigen::Vector3d& size, double z0, double g) {
  const Eigen::Vector3d inertia = mass / 12.0 * Eigen::Vector3d(size.y() * size.y() + size.z() * size.z(),
                                                               size.x() * size.x() + size.z() * size.z(),
                                                               size.x() * size.x() + size.y() * size.y());
  const Eigen::Vector3d w_body = quat(o.world_from_object().orientation()).conjugate() * vec(o.angular_velocity());
  return 0.5 * mass * vec(o.linear_velocity()).squaredNorm() + 0.5 * w_body.dot(inertia.cwiseProduct(w_body)) +
         mass * g * (o.world_from_object().position().z() - z0);
}

TEST(WorldLift, TwoPeopleOnTwoHostsLiftOneBarEachFeelingHalfItsWeight) {
  if (geteuid() != 0) GTEST_FAIL() << "the multihost tests make network namespaces: run them as root";
  const std::string dir = scratch_dir("world_lift");
  NetLab::Hosts hosts;
  const std::string lab = write_lab(dir, hosts);
  const NetLab net("hxlf", hosts);
  ASSERT_TRUE(net.ok()) << "could not create the network namespaces (ip netns, veth, bridge)";
  const std::map<std::string, std::string> seen = run_lab(net, hosts, dir, lab);
  if (HasFailure()) return;
  const std::map<std::string, std::string> expected_hosts = {
      {"cable_gateway", "device-a"},   {"cable_gateway_b", "device-b"}, {"tension_solver", "compute"},
      {"tension_solver_b", "compute"}, {"demo_environment", "compute"}, {"demo_environment_b", "compute"},
      {"world", "compute"},            {"recorder", "compute"}};
  for (const auto& [component, host] : expected_hosts)
    EXPECT_EQ(seen.count(component) ? seen.at(component) : "(not seen)", host) << component;

  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/recordings"))
    if (e.path().extension() == ".mcap") files.push_back(e.path().string());
  ASSERT_EQ(files.size(), 1u) << "the compute host's recorder wrote one file";
  const Recorded r = read_recording(files[0]);
  ASSERT_GT(r.worlds.size(), 5000u);

  const YAML::Node scene = YAML::LoadFile(source_dir() + "/config/scenes/lift.yaml");
  const YAML::Node bar = scene["objects"][1];
  ASSERT_EQ(bar["name"].as<std::string>(), "bar");
  const double mass = bar["movable"]["mass_kg"].as<double>(), g = 9.81;
  const Eigen::Vector3d size(bar["box"][0].as<double>(), bar["box"][1].as<double>(), bar["box"][2].as<double>());
  const double half_weight = 0.5 * mass * g;

  // The hold: both simulations in [kHoldFromS, kHoldToS], dated by the recorder's log time.
  uint64_t hold_from = 0, hold_to = UINT64_MAX;
  std::map<std::string, double> felt_z;
  for (const std::string& p : kPlatforms) {
    ASSERT_TRUE(r.truths.count(p)) << "nothing of platform " << p << " recorded";
    double sum = 0.0;
    std::size_t n = 0;
    uint64_t first = 0, last = 0;
    for (const auto& [t, truth] : r.truths.at(p)) {
      if (truth.sim_time_s() < kHoldFromS || truth.sim_time_s() > kHoldToS) continue;
      sum += truth.felt_force_n().z();
      ++n;
      if (first == 0) first = t;
      last = t;
    }
    ASSERT_GT(n, 1000u) << p;
    felt_z[p] = sum / static_cast<double>(n);
    hold_from = std::max(hold_from, first);
    hold_to = std::min(hold_to, last);
  }
  ASSERT_LT(hold_from, hold_to) << "the two holds did not overlap";

  double z_min = 1e9, z_max = -1e9, tilt_max = 0.0;
  std::size_t held = 0;
  for (const auto& [t, w] : r.worlds) {
    if (t < hold_from || t > hold_to) continue;
    const hx::WorldObject& o = w.objects()[0];
    const double z = o.world_from_object().position().z();
    z_min = std::min(z_min, z);
    z_max = std::max(z_max, z);
    const Eigen::Vector3d up = quat(o.world_from_object().orientation()) * Eigen::Vector3d::UnitZ();
    tilt_max = std::max(tilt_max, std::acos(std::clamp(up.z(), -1.0, 1.0)));
    ++held;
  }

  // The energy audit over every recorded step.
  const hx::WorldObject& first = r.worlds.front().second.objects()[0];
  const double z0 = first.world_from_object().position().z();
  double work = 0.0, worst_excess = 0.0, worst_at_work = 0.0, worst_relative = 0.0;
  std::size_t gaps = 0;
  for (std::size_t k = 1; k < r.worlds.size(); ++k) {
    const hx::WorldObjects& prev = r.worlds[k - 1].second;
    const hx::WorldObjects& now = r.worlds[k].second;
    if (now.step() != prev.step() + 1) ++gaps;
    const hx::WorldObject &a = prev.objects()[0], &b = now.objects()[0];
    const double dt = now.step_s();
    work += (vec(b.applied_force_n()).dot(0.5 * (vec(a.linear_velocity()) + vec(b.linear_velocity()))) +
             vec(b.applied_torque_nm()).dot(0.5 * (vec(a.angular_velocity()) + vec(b.angular_velocity())))) *
            dt;
    const double excess = energy(b, mass, size, z0, g) - energy(first, mass, size, z0, g) - work;
    if (excess > worst_excess) {
      worst_excess = excess;
      worst_at_work = work;
    }
    if (work > 0.01) worst_relative = std::max(worst_relative, excess / work);  // past the first 10 mJ
  }
  const double final_energy = energy(r.worlds.back().second.objects()[0], mass, size, z0, g);

  std::printf("[world lift] held (%zu steps, both simulations %.1f-%.1f s): felt z a %.3f N, b %.3f N (m g / 2 = %.3f "
              "N); the bar's centre at z %.4f-%.4f m (resting at %.4f), tilted at most %.3f deg\n",
              held, kHoldFromS, kHoldToS, felt_z["a"], felt_z["b"], half_weight, z_min, z_max, z0,
              tilt_max * 180.0 / M_PI);
  std::printf("[world lift] energy audit over %zu steps (%zu gaps): the hands' work %.4f J, the bar's energy at the "
              "end %.4f J; the energy's largest excess over the work %.5f J (at work %.4f J), %.2f %% of the run's work; "
              "relative to the work done so far at most %.2f %% (once past 10 mJ)\n",
              r.worlds.size(), gaps, work, final_energy, worst_excess, worst_at_work, 100.0 * worst_excess / work,
              100.0 * worst_relative);
  for (const std::string& p : kPlatforms)
    EXPECT_NEAR(-felt_z[p], half_weight, 0.15 * half_weight) << "platform " << p << " does not carry half the bar";
  EXPECT_GT(held, 1000u);
  EXPECT_GT(z_min, z0 + 0.02) << "the bar was not lifted off its pedestal";
  EXPECT_LT(z_max - z_min, 1e-3) << "the bar oscillated while held";
  EXPECT_LT(tilt_max, 1.0 * M_PI / 180.0) << "the bar was not held level";
  EXPECT_EQ(gaps, 0u) << "steps missing from the recording: the audit needs every step's force";
  EXPECT_GT(work, 0.5 * mass * g * 0.02);
  EXPECT_LE(worst_excess, 0.01 * work) << "the bar gained energy the hands did not give it";

  // The recording replayed into the dynamics component.
  int code = -1;
  const std::string replay = run_capture(binary_dir() + "/hx_world --config " + source_dir() +
                                             "/config/world/lift.yaml --replay " + files[0] + " 2>&1",
                                         &code);
  std::printf("[world lift] %s", replay.c_str());
  EXPECT_EQ(code, 0) << replay;
  EXPECT_NE(replay.find("match: every pose within 1e-09 m"), std::string::npos) << replay;
  EXPECT_NE(replay.find(std::to_string(r.worlds.size()) + " compared, 0 re-synced"), std::string::npos) << replay;
  YAML::Node heavier = YAML::LoadFile(source_dir() + "/config/scenes/lift.yaml");
  heavier["objects"][1]["movable"]["mass_kg"] = 1.1;
  write_yaml(heavier, dir + "/lift_heavier.yaml");
  YAML::Node world = YAML::LoadFile(source_dir() + "/config/world/lift.yaml");
  world["scene"] = dir + "/lift_heavier.yaml";
  write_yaml(world, dir + "/world_heavier.yaml");
  const std::string other =
      run_capture(binary_dir() + "/hx_world --config " + dir + "/world_heavier.yaml --replay " + files[0] + " 2>&1", &code);
  EXPECT_EQ(code, 1) << other;
  EXPECT_NE(other.find("MISMATCH"), std::string::npos) << other;
}

}  // namespace
}  // namespace hx::test
