// The 8-string platform loop as real processes over the loopback profile
// (issue 3's scenario tests): hx_cable_gateway (sim driver) + hx_tension_solver
// (+ hx_demo_environment), the simulated user's hand driven by a scripted
// trajectory written into a copy of config/cable/gateway.yaml, on the
// gateway's lockstep clock (write_gateway_config says why). The figures come
// from what only the simulation knows (hx/cable/a/sim_truth: the net string force
// on the hand, the hand pose and radius) and from the gateway's hx/cable/a/state.
//  - free space: hand moving at up to 1 m/s, zero-wrench optimum tensions:
//    felt force < 1 N with the hybrid loop; position-only control beside it;
//  - wall: radius locked at 85 mm, hand pushing 10 N into the +x wall of the
//    demo scene: penetration <= 1 mm, no sustained oscillation, radius 84-86 mm;
//  - grasp: closing on the 60 mm cylinder stops at 60 mm +- 1 mm, and the
//    cylinder follows the hand when it then moves;
//  - safety: SIGKILL of the tension solver -> the gateway at Tmin within the
//    command timeout (5 ms) + 10 ms of the last command it accepted.
// DDS domains 100-105. Each test prints its figures ([cable ...] lines) and
// writes sim_truth.csv / state.csv into its scratch dir (build/test-scratch/).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/core/clock.h"
#include "hx/core/node.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "support/child_process.h"
#include "support/deep_reader.h"
#include "support/lockstep_gateway.h"
#include "support/secure_run.h"
#include "support/wall_contact.h"

namespace hx::test {
namespace {

// HX_SCENARIO_SECURITY=1: the same runs, secure (support/secure_run.h).
::testing::Environment* const kSecureRun =
    ::testing::AddGlobalTestEnvironment(new SecureRunIfAsked("cable_scenario", {{"cable_gateway", "cable_gateway"}, {"tension_solver", "tension_solver"}, {"demo_environment", "demo_environment"}}));

struct TruthRecord {
  int64_t received_ns;  // monotonic
  hx::CableSimTruth truth;
};
struct StateRecord {
  int64_t received_ns;
  hx::CableState state;
};
struct CommandRecord {
  int64_t received_ns;
  hx::CableCommand command;
};

/// Records hx/cable/a/sim_truth, hx/cable/a/state, hx/cable/a/command and the
/// ComponentStatus of every node, in the test process.
class PlatformRecorder {
 public:
  explicit PlatformRecorder(int domain)
      : participant_(ParticipantOptions{domain, "", "hx_loopback", "cable_scenario_test"}),
        truth_in_(participant_, "hx/cable/a/sim_truth", recording_qos(participant_), &wakeup_),
        state_in_(participant_, "hx/cable/a/state", recording_qos(participant_), &wakeup_),
        command_in_(participant_, "hx/cable/a/command", recording_qos(participant_), &wakeup_),
        status_in_(participant_, std::string(topics::kStatus.name), std::string(topics::kStatus.qos_profile)) {
    truths.reserve(16384);
    states.reserve(16384);
    commands.reserve(16384);
  }
  /// Records until `until_ns` (monotonic) or `stop()` returns true.
  template <class Stop>
  void record_until(int64_t until_ns, Stop stop) {
    while (hx::monotonic_ns() < until_ns) {
      wakeup_.wait_for(std::chrono::milliseconds(2));
      while (truth_in_.take_next(truth_)) truths.push_back({hx::monotonic_ns(), truth_});
      while (state_in_.take_next(state_)) states.push_back({hx::monotonic_ns(), state_});
      while (command_in_.take_next(command_)) commands.push_back({hx::monotonic_ns(), command_});
      while (status_in_.take_next(status_)) status[status_.name().to_string()] = status_;
      if (stop()) return;
    }
  }
  void record_for(double seconds) {
    record_until(hx::monotonic_ns() + static_cast<int64_t>(seconds * 1e9), [] { return false; });
  }
  /// Records until the gateway's simulation time reaches `sim_time_s` (at most `timeout_s`).
  bool record_until_sim_time(double sim_time_s, double timeout_s) {
    record_until(hx::monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9),
                 [&] { return !truths.empty() && truths.back().truth.sim_time_s() >= sim_time_s; });
    return !truths.empty() && truths.back().truth.sim_time_s() >= sim_time_s;
  }

  /// The nodes' loop figures from their latest ComponentStatus.
  void print_status(const std::string& label) const {
    for (const auto& [name, st] : status) {
      std::printf("[%s] %s: loop %.1f Hz, jitter p50 %.0f us p99 %.0f us max %.0f us, deadline misses %llu, input "
                  "deadline misses %llu\n",
                  label.c_str(), name.c_str(), st.loop_rate_hz(), st.jitter_p50_us(), st.jitter_p99_us(),
                  st.jitter_max_us(), static_cast<unsigned long long>(st.deadline_misses()),
                  static_cast<unsigned long long>(st.input_deadline_misses()));
    }
  }
  /// The recorded streams as CSV (for plots; in the test's scratch dir).
  void write_csv(const std::string& dir) const {
    if (FILE* f = std::fopen((dir + "/sim_truth.csv").c_str(), "w")) {
      std::fprintf(f, "seq,sim_time_s,x_m,y_m,z_m,r_m,vx,vy,vz,felt_x_n,felt_y_n,felt_z_n,felt_grasp_n,ref_x_m,ref_r_m\n");
      for (const TruthRecord& t : truths) {
        const hx::CableSimTruth& d = t.truth;
        std::fprintf(f, "%llu,%.4f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f\n",
                     static_cast<unsigned long long>(d.header().seq()), d.sim_time_s(), d.platform_from_hand().position().x(),
                     d.platform_from_hand().position().y(), d.platform_from_hand().position().z(), d.hand_grasp_radius_m(),
                     d.hand_velocity().x(), d.hand_velocity().y(), d.hand_velocity().z(), d.felt_force_n().x(),
                     d.felt_force_n().y(), d.felt_force_n().z(), d.felt_grasp_force_n(), d.reference_pose().position().x(),
                     d.reference_grasp_radius_m());
      }
      std::fclose(f);
    }
    if (FILE* f = std::fopen((dir + "/state.csv").c_str(), "w")) {
      std::fprintf(f, "seq,stamp_ns,mode,accepted,timeouts");
      for (int k = 0; k < 8; ++k) std::fprintf(f, ",cmd%d,t%d", k, k);
      std::fprintf(f, "\n");
      for (const StateRecord& r : states) {
        const hx::CableState& s = r.state;
        std::fprintf(f, "%llu,%lld,%d,%llu,%llu", static_cast<unsigned long long>(s.header().seq()),
                     static_cast<long long>(s.header().stamp_ns()), s.mode(),
                     static_cast<unsigned long long>(s.commands_accepted()),
                     static_cast<unsigned long long>(s.command_timeouts()));
        for (int k = 0; k < 8; ++k) std::fprintf(f, ",%.4f,%.4f", s.commanded_n()[k], s.tension_n()[k]);
        std::fprintf(f, "\n");
      }
      std::fclose(f);
    }
  }

  /// A value of the latest ComponentStatus of `node` (NaN when absent).
  double status_value(const std::string& node, const std::string& name) const {
    const auto it = status.find(node);
    if (it == status.end()) return std::nan("");
    for (const hx::NamedValue& v : it->second.values())
      if (v.name().to_string() == name) return v.value();
    return std::nan("");
  }

  std::vector<TruthRecord> truths;
  std::vector<StateRecord> states;
  std::vector<CommandRecord> commands;
  std::map<std::string, hx::ComponentStatus> status;

 private:
  Participant participant_;
  Wakeup wakeup_;
  Reader<hx::CableSimTruthPubSubType> truth_in_;
  Reader<hx::CableStatePubSubType> state_in_;
  Reader<hx::CableCommandPubSubType> command_in_;
  Reader<hx::ComponentStatusPubSubType> status_in_;
  hx::CableSimTruth truth_;
  hx::CableState state_;
  hx::CableCommand command_;
  hx::ComponentStatus status_;
};

/// The platform's limits from config/cable/platform.yaml.
struct PlatformLimits {
  double tension_min_n, tension_max_n, radius_min_m, radius_max_m;
};
PlatformLimits platform_limits() {
  const YAML::Node p = YAML::LoadFile(source_dir() + "/config/cable/platform.yaml");
  return {p["tension"]["min_n"].as<double>(), p["tension"]["max_n"].as<double>(),
          p["grasp_radius"]["min_m"].as<double>(), p["grasp_radius"]["max_m"].as<double>()};
}

/// The demo scene as the node reads it (config/cable/demo_env.yaml).
struct Scene {
  YAML::Node yaml = YAML::LoadFile(source_dir() + "/config/cable/demo_env.yaml");
  double half_width_x_m() const { return yaml["frame_half_width_m"][0].as<double>(); }
  double wall_stiffness() const { return yaml["wall_stiffness_n_per_m"].as<double>(); }
  double cylinder_radius_m() const { return yaml["cylinder_radius_m"].as<double>(); }
  double cylinder_coord(int k) const { return yaml["cylinder_centre_m"][k].as<double>(); }
};

/// config/cable/gateway.yaml with the platform path made absolute, the
/// lockstep clock and the hand trajectory replaced; returns the written file.
/// Lockstep: these tests judge the closed-loop physics (the paper's figures),
/// which must not depend on how this shared machine schedules four processes
/// at 1 kHz. Under the realtime clock a host stall of a few ms (seen in CI:
/// loops at 650 Hz, stalls up to 16 ms) drops commands, times the guard out
/// and releases the wall; under lockstep the simulated platform waits for the
/// answer to each state instead (cable_gateway_main.cc). The realtime loop's
/// latency is measured by bench/ (docs/performance.md), its safety by
/// bad_command_test and multihost_test.
std::string write_gateway_config(const std::string& dir, const std::string& trajectory_yaml) {
  YAML::Node root = lockstep_gateway_config();
  root["sim"]["hand"]["trajectory"] = YAML::Load(trajectory_yaml);
  return write_yaml(root, dir + "/gateway.yaml");
}

/// The nodes of one run. The solver (and the scene) start first; the gateway,
/// whose simulation clock starts with it, after discovery has settled.
struct PlatformLoop {
  PlatformLoop(const std::string& dir, int domain, const std::string& trajectory_yaml, bool with_scene,
               const std::string& mode = "hybrid", const std::string& scene_config = "") {
    const std::string gateway_config = write_gateway_config(dir, trajectory_yaml);
    if (with_scene) {
      scene = std::make_unique<ChildProcess>(
          "hx_demo_environment",
          std::vector<std::string>{"--config",
                                   scene_config.empty() ? source_dir() + "/config/cable/demo_env.yaml" : scene_config,
                                   "--log-level", "warn"},
          domain, dir + "/demo_env.log");
    }
    solver = lockstep_solver(domain, dir);  // lockstep for the solver too
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    gateway = std::make_unique<ChildProcess>(
        "hx_cable_gateway", std::vector<std::string>{"--config", gateway_config, "--mode", mode, "--log-level", "warn"},
        domain, dir + "/gateway.log");
    dir_ = dir;
  }
  std::string logs() const {
    return "--- gateway\n" + read_file(dir_ + "/gateway.log") + "--- solver\n" + read_file(dir_ + "/solver.log") +
           "--- demo_env\n" + read_file(dir_ + "/demo_env.log");
  }
  /// SIGTERM to every node still running; expects clean exits.
  void stop() {
    for (ChildProcess* p : {gateway.get(), solver.get(), scene.get()}) {
      if (!p || !p->running()) continue;
      p->signal(SIGTERM);
      EXPECT_EQ(p->wait(std::chrono::seconds(5)), 0);
    }
  }
  std::unique_ptr<ChildProcess> scene, solver, gateway;
  std::string dir_;
};

Eigen::Vector3d vec(const hx::Vector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
Eigen::Vector3d position(const hx::Pose& p) {
  return Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
}

/// Simulation time at which the gateway first accepted a command (states and
/// sim-truth samples are written once per gateway cycle, 1 ms of simulation
/// each: the state's seq k is the truth's seq k). -1 when never.
double first_command_sim_time_s(const PlatformRecorder& r) {
  uint64_t seq = 0;
  for (const StateRecord& s : r.states) {
    if (s.state.commands_accepted() > 0) {
      seq = s.state.header().seq();
      break;
    }
  }
  if (seq == 0) return -1.0;
  for (const TruthRecord& t : r.truths)
    if (t.truth.header().seq() >= seq) return t.truth.sim_time_s();
  return -1.0;
}

/// Safety timeouts (safe-state entries) counted by the gateway between two sim times.
uint64_t timeouts_between(const PlatformRecorder& r, double from_s, double to_s) {
  // State seq k is sim time k ms.
  uint64_t first = 0, last = 0;
  bool any = false;
  for (const StateRecord& s : r.states) {
    const double t = s.state.header().seq() * 1e-3;
    if (t < from_s || t > to_s) continue;
    if (!any) first = s.state.command_timeouts();
    last = s.state.command_timeouts();
    any = true;
  }
  return last - first;
}

// ---------------------------------------------------------------- free space

struct FreeSpaceFigures {
  double felt_max_n = -1, felt_rms_n = -1, speed_max_mps = 0, speed_rms_mps = 0, window_s = 0;
  double first_command_s = -1;
  std::size_t samples = 0;
  uint64_t timeouts = 0;
};

FreeSpaceFigures run_free_space(const std::string& mode, int domain) {
  const std::string dir = scratch_dir("cable_free_space_" + mode);
  // +-60 mm along the diagonal at 2.65 Hz: reference peak speed 2 pi f A = 1.0 m/s.
  const double a = 0.060 / std::sqrt(3.0);
  char trajectory[256];
  std::snprintf(trajectory, sizeof(trajectory),
                "{type: sinusoid, position_m: [0, 0, 0], grasp_radius_m: 0.085, amplitude_m: [%.6f, %.6f, %.6f], "
                "frequency_hz: 2.65}",
                a, a, a);
  PlatformRecorder recorder(domain);
  PlatformLoop loop(dir, domain, trajectory, /*with_scene=*/false, mode);
  // No wrench request: the solver commands the zero-wrench min-max optimum.
  constexpr double kSettleS = 1.0, kWindowS = 6.0;
  FreeSpaceFigures f;
  recorder.record_until_sim_time(2.5, 15.0);
  f.first_command_s = first_command_sim_time_s(recorder);
  EXPECT_GE(f.first_command_s, 0.0) << "no command reached the gateway\n" << loop.logs();
  if (f.first_command_s < 0) return f;
  const double from_s = f.first_command_s + kSettleS, to_s = from_s + kWindowS;
  EXPECT_TRUE(recorder.record_until_sim_time(to_s, kWindowS + 10.0)) << loop.logs();
  EXPECT_TRUE(loop.solver->running()) << loop.logs();
  EXPECT_TRUE(loop.gateway->running()) << loop.logs();
  loop.stop();
  recorder.print_status("cable free space " + mode);
  recorder.write_csv(dir);
  double sum2 = 0.0, speed2 = 0.0;
  for (const TruthRecord& t : recorder.truths) {
    const double time = t.truth.sim_time_s();
    if (time < from_s || time > to_s) continue;
    const double felt = vec(t.truth.felt_force_n()).norm();
    const double speed = vec(t.truth.hand_velocity()).norm();
    f.felt_max_n = std::max(f.felt_max_n, felt);
    f.speed_max_mps = std::max(f.speed_max_mps, speed);
    sum2 += felt * felt;
    speed2 += speed * speed;
    ++f.samples;
  }
  if (f.samples > 0) {
    f.felt_rms_n = std::sqrt(sum2 / f.samples);
    f.speed_rms_mps = std::sqrt(speed2 / f.samples);
  }
  f.window_s = to_s - from_s;
  f.timeouts = timeouts_between(recorder, from_s, to_s);
  std::printf("[cable free space %s] %zu sim-truth samples over %.1f s of simulation (first command at %.3f s): "
              "felt force max %.3f N, rms %.3f N; hand speed max %.3f m/s, rms %.3f m/s; safety timeouts %llu\n",
              mode.c_str(), f.samples, f.window_s, f.first_command_s, f.felt_max_n, f.felt_rms_n, f.speed_max_mps,
              f.speed_rms_mps, static_cast<unsigned long long>(f.timeouts));
  return f;
}

TEST(CableScenario, FreeSpaceFeltForceBelow1NHybridWithPositionOnlyBesideIt) {
  const FreeSpaceFigures hybrid = run_free_space("hybrid", 100);
  const FreeSpaceFigures position_only = run_free_space("position_only", 101);
  std::printf("[cable free space] felt force max / rms: hybrid %.3f / %.3f N, position only %.3f / %.3f N "
              "(paper: < 1 N hybrid, about 2 N position only)\n",
              hybrid.felt_max_n, hybrid.felt_rms_n, position_only.felt_max_n, position_only.felt_rms_n);
  // >= 5 s of simulation after settling, nearly every 1 ms sample recorded.
  ASSERT_GE(hybrid.window_s, 5.0);
  EXPECT_GT(hybrid.samples, 0.9 * hybrid.window_s * 1000.0);
  EXPECT_GT(position_only.samples, 0.9 * position_only.window_s * 1000.0);
  // The hand really moves at up to 1 m/s.
  EXPECT_GT(hybrid.speed_max_mps, 0.9);
  EXPECT_LT(hybrid.speed_max_mps, 1.2);
  EXPECT_GT(position_only.speed_max_mps, 0.9);
  EXPECT_GE(hybrid.felt_max_n, 0.0);
  EXPECT_LT(hybrid.felt_max_n, 1.0);
  EXPECT_GT(position_only.felt_max_n, hybrid.felt_max_n);
  EXPECT_GT(position_only.felt_rms_n, hybrid.felt_rms_n);
}

// ---------------------------------------------------------------- wall

WallFigures run_wall(int domain, const std::string& label) {
  const std::string dir = scratch_dir("cable_wall_" + label);
  const Scene scene;
  const WallSetup w = wall_setup(scene.half_width_x_m());
  PlatformRecorder recorder(domain);
  PlatformLoop loop(dir, domain, w.trajectory(), /*with_scene=*/true);
  constexpr double kEndS = 6.0, kSteadyS = 2.0;
  EXPECT_TRUE(recorder.record_until_sim_time(kEndS, 20.0)) << loop.logs();
  EXPECT_TRUE(loop.solver->running() && loop.scene->running() && loop.gateway->running()) << loop.logs();
  loop.stop();
  recorder.print_status("cable wall " + label);
  recorder.write_csv(dir);
  WallContact contact(w, first_command_sim_time_s(recorder), kEndS, kSteadyS);
  for (const TruthRecord& t : recorder.truths) contact.add(t.truth);
  WallFigures f = contact.figures();
  expect_loop_closed_before_contact(w, f, loop.logs());
  f.timeouts = timeouts_between(recorder, f.first_command_s, kEndS);
  print_wall_figures("cable wall " + label, w, f, scene.wall_stiffness(), scene.half_width_x_m(), kSteadyS);
  return f;
}

TEST(CableScenario, WallPenetrationAtMost1mmWithoutOscillationRadiusLockedAt85mm) {
  // A safety timeout drops the wall for a few ms. Under the lockstep clock
  // it takes five expired 100 ms waits in a row (a process stalled for half a
  // second); such a run is reported and repeated once, on another domain,
  // and the run with fewer timeouts is judged (the figures must hold in it
  // all the same).
  WallFigures f = run_wall(102, "run1");
  if (f.timeouts > 0) {
    std::printf("[cable wall] disturbed run: %llu safety timeouts; repeating once\n",
                static_cast<unsigned long long>(f.timeouts));
    const WallFigures again = run_wall(103, "run2");
    if (again.timeouts <= f.timeouts) f = again;
  }
  std::printf("[cable wall] judged: steady penetration max %.3f mm, x peak-to-peak %.4f mm, felt std %.4f N, radius "
              "%.2f-%.2f mm (safety timeouts in the run: %llu)\n",
              f.steady_max_penetration_m * 1e3, f.steady_x_p2p_m * 1e3, f.steady_felt_std_n, f.radius_min_m * 1e3,
              f.radius_max_m * 1e3, static_cast<unsigned long long>(f.timeouts));
  expect_wall_holds(f, 1e-3, "the platform");
}

// ---------------------------------------------------------------- grasp

// The cylinder is latched by hx_demo_environment, which then requests a grasp
// stop at its radius; hx_tension_solver sends the local model of the grasp
// DOF with each command and the gateway's inner loop renders the stop
// (hx/tension/grasp_stop.h). The simulated fingers squeeze with ~20 N
// (1 kN/m towards 40 mm). Rendered over the DDS loop instead (remote, 2 kN/m,
// the most that loop held stably) the radius settled at 53.3 mm.
TEST(CableScenario, GraspStopsAt60mmOnTheCylinderAndTheCylinderFollowsTheHand) {
  const std::string dir = scratch_dir("cable_grasp");
  const int domain = 104;
  const Scene scene;
  const double cylinder_r = scene.cylinder_radius_m();
  const Eigen::Vector3d cylinder(scene.cylinder_coord(0), scene.cylinder_coord(1), scene.cylinder_coord(2));
  // Around the cylinder, closing from 85 mm towards 40 mm (a closed hand) at
  // 50 mm/s from 1.5 s; then moving 50 mm (+40 mm x, +30 mm z) at 50 mm/s from 4 s.
  constexpr double kCloseStartS = 1.5, kMoveStartS = 4.0, kMoveSpeed = 0.05, kEndS = 7.0;
  const Eigen::Vector3d move(0.040, 0.0, 0.030);
  char trajectory[320];
  std::snprintf(trajectory, sizeof(trajectory),
                "{type: grasp_closing, position_m: [%.4f, %.4f, %.4f], grasp_radius_m: 0.085, closed_radius_m: 0.040, "
                "rate_mps: 0.05, start_s: %.2f, move_m: [%.4f, %.4f, %.4f], move_speed_mps: %.3f, move_start_s: %.2f}",
                cylinder.x(), cylinder.y(), cylinder.z(), kCloseStartS, move.x(), move.y(), move.z(), kMoveSpeed,
                kMoveStartS);
  PlatformRecorder recorder(domain);
  PlatformLoop loop(dir, domain, trajectory, /*with_scene=*/true);
  ASSERT_TRUE(recorder.record_until_sim_time(kEndS, 20.0)) << loop.logs();
  // The scene's 1 Hz ComponentStatus (object position) from after the hand came to rest.
  const int64_t rest_real_ns = hx::realtime_ns();
  recorder.record_until(hx::monotonic_ns() + 3'000'000'000, [&] {
    const auto it = recorder.status.find("demo_environment");
    return it != recorder.status.end() && static_cast<int64_t>(it->second.header().stamp_ns()) > rest_real_ns;
  });
  EXPECT_TRUE(loop.solver->running() && loop.scene->running() && loop.gateway->running()) << loop.logs();
  loop.stop();
  recorder.print_status("cable grasp");
  recorder.write_csv(dir);
  const double first_command_s = first_command_sim_time_s(recorder);
  ASSERT_GE(first_command_s, 0.0) << loop.logs();
  EXPECT_LT(first_command_s, kCloseStartS - 0.3) << "the loop closed too late";

  // Radius: when it first reached the cylinder, then while held still, then while moving.
  const double move_end_s = kMoveStartS + move.norm() / kMoveSpeed;
  double reach_s = -1, hold_min = 1, hold_max = 0, hold_sum = 0, move_min = 1, move_max = 0, end_min = 1, end_max = 0;
  std::size_t hold_n = 0, move_n = 0;
  double overall_min = 1;
  Eigen::Vector3d hand_at_latch = Eigen::Vector3d::Zero(), hand_at_hold = Eigen::Vector3d::Zero(),
                  hand_at_end = Eigen::Vector3d::Zero();
  double felt_grasp_hold = 0;
  for (const TruthRecord& t : recorder.truths) {
    const double time = t.truth.sim_time_s(), r = t.truth.hand_grasp_radius_m();
    if (time < first_command_s) continue;
    if (reach_s < 0 && r <= cylinder_r + 1e-3) {  // the scene latches here (latch_tolerance_m 1 mm)
      reach_s = time;
      hand_at_latch = position(t.truth.platform_from_hand());
    }
    if (reach_s > 0) overall_min = std::min(overall_min, r);
    if (time >= kMoveStartS - 1.0 && time < kMoveStartS) {
      hold_min = std::min(hold_min, r);
      hold_max = std::max(hold_max, r);
      hold_sum += r;
      felt_grasp_hold = t.truth.felt_grasp_force_n();
      hand_at_hold = position(t.truth.platform_from_hand());
      ++hold_n;
    }
    if (time >= kMoveStartS && time <= move_end_s) {
      move_min = std::min(move_min, r);
      move_max = std::max(move_max, r);
      ++move_n;
    }
    if (time > move_end_s) {
      end_min = std::min(end_min, r);
      end_max = std::max(end_max, r);
      hand_at_end = position(t.truth.platform_from_hand());
    }
  }
  const double grasped = recorder.status_value("demo_environment", "grasped");
  const Eigen::Vector3d object(recorder.status_value("demo_environment", "object_x_m"),
                               recorder.status_value("demo_environment", "object_y_m"),
                               recorder.status_value("demo_environment", "object_z_m"));
  // Rigidly attached at the latch: the object moves as the hand since then.
  const Eigen::Vector3d hand_moved = hand_at_end - hand_at_latch, object_moved = object - cylinder;
  std::printf("[cable grasp] first command %.3f s; radius reached %.1f mm at %.3f s (closing from %.2f s); lowest "
              "after %.2f mm\n",
              first_command_s, (cylinder_r + 1e-3) * 1e3, reach_s, kCloseStartS, overall_min * 1e3);
  std::printf("[cable grasp] held still (last 1 s before the move): radius %.3f-%.3f mm, mean %.3f mm, felt grasp "
              "force %.2f N; while moving: %.3f-%.3f mm; after: %.3f-%.3f mm\n",
              hold_min * 1e3, hold_max * 1e3, hold_n ? hold_sum / hold_n * 1e3 : -1.0, felt_grasp_hold,
              move_min * 1e3, move_max * 1e3, end_min * 1e3, end_max * 1e3);
  std::printf("[cable grasp] hand moved since the latch (%.2f, %.2f, %.2f) mm; demo_environment: grasped %.0f, object at (%.4f, %.4f, "
              "%.4f) m, moved (%.2f, %.2f, %.2f) mm; |object - hand displacement| %.2f mm\n",
              hand_moved.x() * 1e3, hand_moved.y() * 1e3, hand_moved.z() * 1e3, grasped, object.x(), object.y(),
              object.z(), object_moved.x() * 1e3, object_moved.y() * 1e3, object_moved.z() * 1e3,
              (object_moved - hand_moved).norm() * 1e3);
  ASSERT_GT(hold_n, 900u);
  ASSERT_GT(move_n, 0u);
  EXPECT_GT(reach_s, kCloseStartS);
  // Stops at 60 mm +- 1 mm, held still and while carrying the cylinder.
  EXPECT_NEAR(hold_min, cylinder_r, 1e-3);
  EXPECT_NEAR(hold_max, cylinder_r, 1e-3);
  EXPECT_NEAR(move_min, cylinder_r, 1e-3);
  EXPECT_NEAR(move_max, cylinder_r, 1e-3);
  EXPECT_NEAR(end_min, cylinder_r, 1e-3);
  EXPECT_NEAR(end_max, cylinder_r, 1e-3);
  // The cylinder follows the hand.
  EXPECT_EQ(grasped, 1.0);
  EXPECT_GT((hand_at_end - hand_at_hold).norm(), 0.040);
  EXPECT_LT((object_moved - hand_moved).norm(), 2e-3);
}

// A figure, not a check (bench/grasp_remote.sh runs it): the grasp with the
// stop rendered over the process loop (demo_env grasp_rendering: remote, the
// grasp force k (R - r) - d r' computed by the environment for each effector
// estimate and rendered by the solver's 7x8 distribution) at several
// stiffnesses, beside the default local rendering in the gateway's inner
// loop. Printed: the radius held still (min, max, mean) over the last second
// before 4 s, and the felt grasp force.
TEST(CableScenario, DISABLED_GraspRemoteRenderingStiffnessSweep) {
  const Scene scene;
  const double cylinder_r = scene.cylinder_radius_m();
  const Eigen::Vector3d cylinder(scene.cylinder_coord(0), scene.cylinder_coord(1), scene.cylinder_coord(2));
  char trajectory[320];
  std::snprintf(trajectory, sizeof(trajectory),
                "{type: grasp_closing, position_m: [%.4f, %.4f, %.4f], grasp_radius_m: 0.085, closed_radius_m: 0.040, "
                "rate_mps: 0.05, start_s: 1.5}",
                cylinder.x(), cylinder.y(), cylinder.z());
  struct Case {
    std::string rendering;
    double stiffness;
    double remote_integral = 0.0;
  };
  const std::vector<Case> cases = {{"local", 10000},        {"remote", 2000},        {"remote", 5000},
                                   {"remote", 10000},       {"remote", 20000},       {"remote", 2000, 2e4},
                                   {"remote", 5000, 2e4},   {"remote", 5000, 5e4},   {"remote", 5000, 1e5}};
  int domain = 110;
  for (const Case& c : cases) {
    const std::string dir = scratch_dir("cable_grasp_" + c.rendering + "_" + std::to_string(static_cast<int>(c.stiffness)) +
                                        "_" + std::to_string(static_cast<int>(c.remote_integral)));
    YAML::Node config = YAML::LoadFile(source_dir() + "/config/cable/demo_env.yaml");
    config["grasp_rendering"] = c.rendering;
    config["grasp_stiffness_n_per_m"] = c.stiffness;
    config["grasp_remote_integral_n_per_m_s"] = c.remote_integral;
    YAML::Emitter emitted;
    emitted << config;
    const std::string config_file = dir + "/demo_env.yaml";
    std::ofstream(config_file) << emitted.c_str() << "\n";
    PlatformRecorder recorder(domain);
    PlatformLoop loop(dir, domain, trajectory, /*with_scene=*/true, "hybrid", config_file);
    ++domain;
    ASSERT_TRUE(recorder.record_until_sim_time(4.0, 20.0)) << loop.logs();
    loop.stop();
    double lo = 1, hi = 0, sum = 0, felt = 0;
    int n = 0;
    for (const TruthRecord& t : recorder.truths) {
      const double time = t.truth.sim_time_s(), r = t.truth.hand_grasp_radius_m();
      if (time < 3.0 || time >= 4.0) continue;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
      sum += r;
      felt = t.truth.felt_grasp_force_n();
      ++n;
    }
    std::printf("[cable grasp sweep] %-6s k %6.0f N/m, remote k_i %6.0f N/(m s): radius %.3f-%.3f mm (mean %.3f, target %.1f +- 1 mm), "
                "peak-to-peak %.3f mm, felt grasp force %.2f N, %s\n",
                c.rendering.c_str(), c.stiffness, c.remote_integral, lo * 1e3, hi * 1e3, n ? sum / n * 1e3 : -1.0, cylinder_r * 1e3,
                (hi - lo) * 1e3, felt,
                n > 0 && std::abs(lo - cylinder_r) <= 1e-3 && std::abs(hi - cylinder_r) <= 1e-3 ? "holds" : "does not hold");
  }
}

// ---------------------------------------------------------------- safety

// kill -9 the solver while the hand pushes into the wall (tensions up to
// ~7 N): the gateway times out after 5 ms and ramps every string to Tmin
// along a 7 ms raised cosine (command_guard.h: a faster release threw the
// pulleys outward, slackened the strings and snapped them to 7 N).
TEST(CableScenario, KillingTheSolverBringsTheGatewayToTminWithinTheTimeoutPlus10ms) {
  const std::string dir = scratch_dir("cable_safety");
  const int domain = 105;
  const PlatformLimits limits = platform_limits();
  const Scene scene;
  const WallSetup w = wall_setup(scene.half_width_x_m());  // pushing into the wall: tensions well above Tmin
  PlatformRecorder recorder(domain);
  PlatformLoop loop(dir, domain, w.trajectory(), /*with_scene=*/true);
  const double pushing_s = (w.touch_x_m - w.start_x_m) / w.speed_mps + 1.0;
  ASSERT_TRUE(recorder.record_until_sim_time(pushing_s, 20.0)) << loop.logs();
  ASSERT_TRUE(loop.solver->running()) << loop.logs();
  const hx::CableState& before = recorder.states.back().state;
  double max_commanded_before = 0;
  for (double c : before.commanded_n()) max_commanded_before = std::max(max_commanded_before, c);
  const uint64_t timeouts_before = before.command_timeouts();
  const std::size_t states_before = recorder.states.size();
  const int64_t kill_ns = hx::monotonic_ns();  // wall clock (the stamps are the simulation's)
  const double kill_sim_s = recorder.truths.back().truth.sim_time_s();
  loop.solver->signal(SIGKILL);
  ASSERT_TRUE(recorder.record_until_sim_time(kill_sim_s + 1.0, 20.0)) << loop.logs();
  EXPECT_EQ(loop.solver->wait(std::chrono::seconds(2)), 128 + SIGKILL);
  EXPECT_TRUE(loop.gateway->running()) << loop.logs();
  loop.stop();
  recorder.print_status("cable safety");
  recorder.write_csv(dir);

  // The gateway's view: the last cycle at which commands_accepted grew. If
  // samples were missed before it, the earlier received state's stamp is used
  // (overestimates the delay, never underestimates it). Times are the state
  // stamps: the simulation's clock (lockstep), which the guard runs on.
  const auto& states = recorder.states;
  ASSERT_GT(states.size(), states_before + 500);
  const uint64_t final_accepted = states.back().state.commands_accepted();
  int64_t last_accept_ns = 0, last_accept_received_ns = 0;
  std::size_t last_accept_index = 0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    if (states[i].state.commands_accepted() == final_accepted &&
        states[i - 1].state.commands_accepted() < final_accepted) {
      last_accept_ns = states[i - 1].state.header().stamp_ns();
      last_accept_received_ns = states[i - 1].received_ns;
      last_accept_index = i;
      break;
    }
  }
  ASSERT_NE(last_accept_ns, 0) << "no change of commands_accepted seen";
  int64_t last_command_received_ns = 0;  // the solver's last command, received here
  for (const CommandRecord& c : recorder.commands)
    last_command_received_ns = std::max<int64_t>(last_command_received_ns, c.received_ns);
  int64_t commanded_min_ns = 0, measured_min_ns = 0, safe_ns = 0;
  double worst_commanded_after = 0, worst_measured_after = 0, lowest_measured = 1e9, highest_measured = 0;
  for (std::size_t i = last_accept_index; i < states.size(); ++i) {
    const hx::CableState& s = states[i].state;
    double commanded_dev = 0, measured_dev = 0;
    for (int k = 0; k < 8; ++k) {
      commanded_dev = std::max(commanded_dev, std::abs(s.commanded_n()[k] - limits.tension_min_n));
      measured_dev = std::max(measured_dev, std::abs(s.tension_n()[k] - limits.tension_min_n));
    }
    const bool safe = s.mode() == hx::CABLE_SAFE;
    if (safe) {  // the strings from the safe state on
      for (int k = 0; k < 8; ++k) {
        lowest_measured = std::min(lowest_measured, s.tension_n()[k]);
        highest_measured = std::max(highest_measured, s.tension_n()[k]);
      }
    }
    if (!safe_ns && safe) safe_ns = s.header().stamp_ns();
    if (!commanded_min_ns && safe && commanded_dev <= 0.05) commanded_min_ns = s.header().stamp_ns();
    if (!measured_min_ns && safe && commanded_dev <= 0.05 && measured_dev <= 0.25) measured_min_ns = s.header().stamp_ns();
    if (measured_min_ns) worst_commanded_after = std::max(worst_commanded_after, commanded_dev);
    if (s.header().stamp_ns() - last_accept_ns >= 15'000'000) {
      worst_measured_after = std::max(worst_measured_after, measured_dev);
      worst_commanded_after = std::max(worst_commanded_after, commanded_dev);
    }
  }
  const hx::CableState& last = states.back().state;
  const double safe_ms = (safe_ns - last_accept_ns) * 1e-6;
  const double commanded_ms = (commanded_min_ns - last_accept_ns) * 1e-6;
  const double measured_ms = (measured_min_ns - last_accept_ns) * 1e-6;
  const double kill_ms = (kill_ns - last_accept_received_ns) * 1e-6;
  std::printf("[cable safety] before the kill: commanded max %.2f N (Tmin %.2f N); wall clock: the state of the last "
              "command's cycle received %.1f ms before the kill, the solver's last command %.1f ms before it\n",
              max_commanded_before, limits.tension_min_n, -kill_ms, (kill_ns - last_command_received_ns) * 1e-6);
  std::printf("[cable safety] after the last accepted command: mode SAFE %.1f ms, every commanded_n within 0.05 N of "
              "Tmin %.1f ms, and every measured tension_n within 0.25 N too %.1f ms (timeout 5 ms + 10 ms = 15 ms); "
              "afterwards worst |commanded - Tmin| %.3f N, |measured - Tmin| %.3f N; timeouts %llu -> %llu\n",
              safe_ns ? safe_ms : -1.0, commanded_min_ns ? commanded_ms : -1.0, measured_min_ns ? measured_ms : -1.0,
              worst_commanded_after, worst_measured_after, static_cast<unsigned long long>(timeouts_before),
              static_cast<unsigned long long>(last.command_timeouts()));
  std::printf("[cable safety] measured tensions from the safe state on: lowest %.2f N, highest %.2f N\n",
              lowest_measured, highest_measured);
  EXPECT_GT(max_commanded_before, limits.tension_min_n + 2.0) << "tensions were not above Tmin before the kill";
  ASSERT_NE(safe_ns, 0) << "the gateway never entered CABLE_SAFE";
  ASSERT_NE(commanded_min_ns, 0) << "the commanded tensions never reached Tmin";
  ASSERT_NE(measured_min_ns, 0) << "the measured tensions never reached Tmin";
  EXPECT_GE(safe_ms, 5.0 - 1.0);  // not before the timeout (one 1 ms cycle of stamp granularity)
  // The requirement: the gateway is at the minimum tension within the timeout + 10 ms ...
  EXPECT_LE(commanded_ms, 15.0);
  EXPECT_LE(worst_commanded_after, 0.05);
  // ... and the strings follow it without a snap: the measured tensions settle
  // within 0.25 N of Tmin shortly after (the string/pulley dynamics and the
  // released hand: 16-20 ms in safe_state_test) and never exceed what they
  // carried before the kill.
  EXPECT_LE(measured_ms, 25.0);
  EXPECT_LE(highest_measured, max_commanded_before + 0.5);
  EXPECT_EQ(last.mode(), hx::CABLE_SAFE);
  EXPECT_EQ(last.command_timeouts(), timeouts_before + 1);
}

}  // namespace
}  // namespace hx::test
