// The push scenario of issue 27 between real processes, for the tests that
// run it with one environment or another (world_push_test: the demo
// environment; world_scene_push_test: the scene service): hx_world, the
// platform's environment touching its boxes, the tension solver and the
// simulated cable gateway on its lockstep clock (cable_scenario_test's
// write_gateway_config says why), the simulated hand moving along +x into
// the box of config/scenes/push.yaml; and a recorder of what they publish.
#pragma once

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "support/child_process.h"
#include "support/deep_reader.h"
#include "support/lockstep_gateway.h"
#include "support/status.h"

namespace hx::test {

inline Eigen::Vector3d vec(const hx::Vector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

/// hx/cable/a/sim_truth, hx/world/objects, hx/cable/a/effector,
/// hx/cable/a/object_wrench, hx/cable/a/wrench_request and
/// hx/scene/a/effector_contact, every sample (deep readers).
class PushRecorder {
 public:
  explicit PushRecorder(int domain)
      : participant_(ParticipantOptions{domain, "", "hx_loopback", "world_push_recorder"}),
        truth_in_(participant_, "hx/cable/a/sim_truth", recording_qos(participant_), &wakeup_),
        world_in_(participant_, std::string(topics::kWorldObjects.name), recording_qos(participant_), &wakeup_),
        effector_in_(participant_, "hx/cable/a/effector", recording_qos(participant_), &wakeup_),
        wrench_in_(participant_, "hx/cable/a/object_wrench", recording_qos(participant_), &wakeup_),
        request_in_(participant_, "hx/cable/a/wrench_request", recording_qos(participant_), &wakeup_),
        contact_in_(participant_, "hx/scene/a/effector_contact", recording_qos(participant_), &wakeup_) {
    truths.reserve(16384);
    worlds.reserve(16384);
  }
  /// Sim time of the newest sim truth (0 before the first).
  double sim_time_s() const { return truths.empty() ? 0.0 : truths.back().sim_time_s(); }
  /// Records for `seconds` of wall time (the readers' backlog first).
  void record_for(double seconds) { record_until_sim_time(1e9, seconds); }
  /// Records until the gateway's simulation reaches `sim_time_s` (at most `timeout_s`).
  bool record_until_sim_time(double sim_time_s, double timeout_s) {
    const int64_t until = monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9);
    while (monotonic_ns() < until) {
      wakeup_.wait_for(std::chrono::milliseconds(2));
      while (truth_in_.take_next(truth_)) truths.push_back(truth_);
      while (world_in_.take_next(world_)) worlds.push_back(world_);
      while (effector_in_.take_next(effector_)) effectors.push_back(effector_);
      while (wrench_in_.take_next(wrench_)) wrenches.push_back(wrench_);
      while (request_in_.take_next(request_)) requests.push_back(request_);
      while (contact_in_.take_next(contact_)) contacts.push_back(contact_);
      if (!truths.empty() && truths.back().sim_time_s() >= sim_time_s) return true;
    }
    return false;
  }
  std::vector<hx::CableSimTruth> truths;
  std::vector<hx::WorldObjects> worlds;
  std::vector<hx::EffectorState> effectors;
  std::vector<hx::ObjectWrench> wrenches;
  std::vector<hx::WrenchRequest> requests;
  std::vector<hx::EffectorContact> contacts;

 private:
  Participant participant_;
  Wakeup wakeup_;
  Reader<hx::CableSimTruthPubSubType> truth_in_;
  Reader<hx::WorldObjectsPubSubType> world_in_;
  Reader<hx::EffectorStatePubSubType> effector_in_;
  Reader<hx::ObjectWrenchPubSubType> wrench_in_;
  Reader<hx::WrenchRequestPubSubType> request_in_;
  Reader<hx::EffectorContactPubSubType> contact_in_;
  hx::CableSimTruth truth_;
  hx::WorldObjects world_;
  hx::EffectorState effector_;
  hx::ObjectWrench wrench_;
  hx::WrenchRequest request_;
  hx::EffectorContact contact_;
};

/// A process of the platform's environment: its executable, arguments and log (DIR/LOG.log).
struct EnvironmentProcess {
  std::string executable;
  std::vector<std::string> args;
  std::string log;
};

/// The demo environment touching hx_world's boxes (config/cable/demo_env_world.yaml).
inline std::vector<EnvironmentProcess> demo_environment() {
  return {{"hx_demo_environment",
           {"--world", "--config", source_dir() + "/config/cable/demo_env_world.yaml", "--log-level", "info"},
           "demo_env"}};
}

/// The push scenario's processes: hx_world (`world_args`), the environment
/// (`environment`, in order), the solver, then (the box settled) the
/// lockstep gateway whose hand follows `trajectory` (a trajectory file's YAML).
class PushLab {
 public:
  PushLab(const std::string& name, int domain, std::vector<std::string> world_args,
          std::vector<EnvironmentProcess> environment = demo_environment(),
          const YAML::Node& trajectory = YAML::LoadFile(source_dir() + "/config/cable/trajectories/push_box.yaml"))
      : dir(scratch_dir(name)), domain_(domain), environment_specs_(std::move(environment)) {
    YAML::Node gateway = lockstep_gateway_config();
    gateway["sim"]["hand"]["trajectory"] = trajectory;
    const std::string gateway_config = write_yaml(gateway, dir + "/gateway.yaml");
    world_args.insert(world_args.end(), {"--log-level", "info"});
    world_args_ = world_args;
    start_world();
    for (const EnvironmentProcess& p : environment_specs_)
      environment_.push_back(std::make_unique<ChildProcess>(p.executable, p.args, domain_, dir + "/" + p.log + ".log"));
    solver_ = lockstep_solver(domain_, dir);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the box settles on the table meanwhile
    gateway_ = std::make_unique<ChildProcess>(
        "hx_cable_gateway", std::vector<std::string>{"--config", gateway_config, "--log-level", "warn"}, domain_,
        dir + "/gateway.log");
  }
  /// A new hx_world (the first, or a restart), logging to world_N.log.
  void start_world() {
    world_ = std::make_unique<ChildProcess>("hx_world", world_args_, domain_,
                                            dir + "/world_" + std::to_string(++worlds_) + ".log");
  }
  ChildProcess& world() { return *world_; }
  /// SIGTERM to every process, each expected running and exiting 0.
  void stop() {
    std::vector<ChildProcess*> order{gateway_.get(), solver_.get()};
    for (auto it = environment_.rbegin(); it != environment_.rend(); ++it) order.push_back(it->get());
    order.push_back(world_.get());
    for (ChildProcess* p : order) {
      EXPECT_TRUE(p->running()) << logs();
      p->signal(SIGTERM);
      EXPECT_EQ(p->wait(std::chrono::seconds(5)), 0);
    }
  }
  std::string logs() const {
    std::string out;
    for (int i = 1; i <= worlds_; ++i)
      out += "--- world " + std::to_string(i) + "\n" + read_file(dir + "/world_" + std::to_string(i) + ".log");
    for (const EnvironmentProcess& p : environment_specs_)
      out += "--- " + p.log + "\n" + read_file(dir + "/" + p.log + ".log");
    return out + "--- solver\n" + read_file(dir + "/solver.log") + "--- gateway\n" + read_file(dir + "/gateway.log");
  }
  const std::string dir;

 private:
  const int domain_;
  const std::vector<EnvironmentProcess> environment_specs_;
  std::vector<std::string> world_args_;
  int worlds_ = 0;
  std::unique_ptr<ChildProcess> world_, solver_, gateway_;
  std::vector<std::unique_ptr<ChildProcess>> environment_;
};

struct Percentiles {
  double p5 = 0, p50 = 0, p95 = 0;
};
inline Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
  return {at(0.05), at(0.5), at(0.95)};
}

/// Mean of the felt force along x over the sim truths in [from_s, to_s].
inline double mean_felt_x(const std::vector<hx::CableSimTruth>& truths, double from_s, double to_s,
                          std::size_t& count) {
  double sum = 0.0;
  count = 0;
  for (const hx::CableSimTruth& t : truths) {
    if (t.sim_time_s() < from_s || t.sim_time_s() > to_s) continue;
    sum += t.felt_force_n().x();
    ++count;
  }
  return count ? sum / static_cast<double>(count) : std::nan("");
}

/// The world lost mid-push (kill -9 of hx_world at 1.6 s) and back: the
/// environment (`environment`, its status `status_name`, its log
/// DIR/`log`.log) stops rendering the box within its --world-timeout-ms, so
/// the hand meets free space; it is degraded and counts the loss; the
/// restarted hx_world resumes from its resume file, and the box the hand is
/// then inside is held back until the hand has left it. Figures as a
/// [world loss NAME] line.
inline void check_world_loss(const std::string& name, int domain, std::vector<EnvironmentProcess> environment,
                             const std::string& status_name, const std::string& log,
                             const YAML::Node& trajectory = YAML::LoadFile(source_dir() +
                                                                           "/config/cable/trajectories/push_box.yaml")) {
  const std::string dir = scratch_dir(name + "_world");  // its config and resume file
  std::filesystem::remove(dir + "/resume.txt");
  std::ofstream(dir + "/world.yaml") << "scene: " << source_dir() << "/config/scenes/push.yaml\n"
                                     << "resume_wait_ms: 500\nresume_file: resume.txt\n";
  PushRecorder recorder(domain);
  PushLab lab(name, domain, {"--config", dir + "/world.yaml"}, std::move(environment), trajectory);
  const auto logs = [&] { return lab.logs(); };

  // Pushing (the box slides from 1.2 s): kill -9 of hx_world at 1.6 s.
  constexpr double kKillS = 1.6;
  ASSERT_TRUE(recorder.record_until_sim_time(kKillS, 25.0)) << logs();
  lab.world().signal(SIGKILL);
  lab.world().wait(std::chrono::seconds(5));
  const double killed_at_s = recorder.sim_time_s();
  ASSERT_TRUE(recorder.record_until_sim_time(2.6, 25.0)) << logs();
  std::map<std::string, YAML::Node> lost = status_by_name(domain);
  ASSERT_TRUE(lost.count(status_name)) << logs();

  // The world back: it resumes from its resume file, the hand is then inside the box.
  const std::size_t wrenches_before_restart = recorder.wrenches.size();
  lab.start_world();
  recorder.record_for(3.0);  // the world waits 500 ms for a live last state, then reads its resume file
  std::map<std::string, YAML::Node> back = status_by_name(domain);
  lab.stop();

  std::size_t pushing_n = 0, free_n = 0, back_n = 0;
  const double pushing = mean_felt_x(recorder.truths, 1.2, killed_at_s, pushing_n);
  const double free_space = mean_felt_x(recorder.truths, killed_at_s + 0.1, 2.6, free_n);
  double back_max = 0.0;
  for (const hx::CableSimTruth& t : recorder.truths)
    if (t.sim_time_s() > 2.6) back_max = std::max(back_max, vec(t.felt_force_n()).norm()), ++back_n;
  // The answers that still rendered the box as the world last published it (objects_step of the last step heard).
  uint64_t last_step = 0;
  for (std::size_t i = 0; i < wrenches_before_restart; ++i)
    last_step = std::max<uint64_t>(last_step, recorder.wrenches[i].objects_step());
  std::size_t frozen = 0;
  for (std::size_t i = 0; i < wrenches_before_restart; ++i)
    if (recorder.wrenches[i].objects_step() == last_step && !recorder.wrenches[i].forces().empty()) ++frozen;
  uint64_t resumed_step = 0;
  for (std::size_t i = wrenches_before_restart; i < recorder.wrenches.size(); ++i)
    if (recorder.wrenches[i].objects_step() > last_step) {
      resumed_step = recorder.wrenches[i].objects_step();
      break;
    }
  std::printf("[world loss %s] felt x pushing %.3f N (%zu), after the kill at %.3f s %.3f N (%zu); %zu answers rendered "
              "the box of the last step heard (%llu); the world resumed at step %llu; felt |f| after it at most %.3f N "
              "(%zu)\n",
              status_name.c_str(), pushing, pushing_n, killed_at_s, free_space, free_n, frozen, static_cast<unsigned long long>(last_step),
              static_cast<unsigned long long>(resumed_step), back_max, back_n);
  EXPECT_LT(pushing, -1.5) << "the hand was not pushing the box when the world was killed";
  EXPECT_NEAR(free_space, 0.0, 0.1) << "the hand did not meet free space";
  // --world-timeout-ms 10 at 1 kHz, with room for the machine's scheduling.
  EXPECT_LE(frozen, 30u) << "the box went on being rendered after the world was lost";
  EXPECT_GT(resumed_step, last_step) << logs();
  EXPECT_LT(resumed_step, last_step + 100) << "the world did not resume from its last state";
  EXPECT_GT(back_n, 1000u);
  EXPECT_LT(back_max, 0.5) << "the box came back inside the hand and was rendered";

  const YAML::Node& env_lost = lost.at(status_name);
  EXPECT_EQ(env_lost["state"].as<std::string>(), "degraded");
  EXPECT_EQ(value_of(env_lost, "world_losses"), 1.0);
  EXPECT_EQ(value_of(env_lost, "world_live"), 0.0);
  ASSERT_TRUE(back.count(status_name)) << logs();
  const YAML::Node& env_back = back.at(status_name);
  EXPECT_EQ(env_back["state"].as<std::string>(), "running");
  EXPECT_EQ(value_of(env_back, "world_losses"), 1.0);
  EXPECT_EQ(value_of(env_back, "world_live"), 1.0);
  const std::string env_log = read_file(lab.dir + "/" + log + ".log");
  EXPECT_NE(env_log.find("the world is lost"), std::string::npos) << env_log;
  EXPECT_NE(read_file(lab.dir + "/world_2.log").find("resumed from"), std::string::npos) << logs();
}

}  // namespace hx::test
