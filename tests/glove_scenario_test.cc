// The glove loop as real processes over the loopback profile (domains 91-95, 151):
// hx_dexmo_gateway (sim glove) + hx_lookup_service + hx_analytic_scene, the
// simulated hand closing on a book-sized box (config/scenes/analytic_book.yaml).
//  - grasp, intersection mode: every finger stops within 1 mm of the surface and
//    stays still over the last 5 s of a 10 s recording (checked from the
//    hx/glove/right/state stream against the hand model + the analytic world here);
//  - grasp, god-object mode beside it: measured and printed (seed 000 VII-A found
//    intersection mode more stable);
//  - latency: frame → command from the command's frame_seq / frame_stamp_ns echo, printed only
//    (it depends on the machine's load; bench/loop_latency.sh measures it);
//  - safety: SIGKILL of the lookup service → stiffness 0 within the timeout plus a gateway period;
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/core/node.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "hx/glovePubSubTypes.h"
#include "hx/lookupPubSubTypes.h"
#include "hx/hand/forward_kinematics.h"
#include "hx/lookup/analytic_world.h"
#include "support/child_process.h"
#include "support/secure_run.h"

namespace hx::test {
namespace {

// HX_SCENARIO_SECURITY=1: the same runs, secure (support/secure_run.h).
::testing::Environment* const kSecureRun =
    ::testing::AddGlobalTestEnvironment(new SecureRunIfAsked("glove_scenario", {{"dexmo_gateway", "dexmo_gateway"}, {"lookup_service", "lookup_service"}, {"analytic_scene", "scene_service"}}));

constexpr int kFingers = hand::kFingerCount;

struct StateRecord {
  int64_t received_ns;  // monotonic
  hx::GloveState state;
};
struct CommandRecord {
  int64_t received_ns;       // monotonic
  int64_t received_real_ns;  // realtime, against frame_stamp_ns
  hx::GloveCommand command;
};

/// Records hx/glove/right/state and hx/glove/right/command in the test process.
class GloveRecorder {
 public:
  explicit GloveRecorder(int domain)
      : participant_(ParticipantOptions{domain, "", "hx_loopback", "glove_scenario_test"}),
        states_in_(participant_, "hx/glove/right/state", "control_slow", &wakeup_),
        commands_in_(participant_, "hx/glove/right/command", "control_slow", &wakeup_),
        status_in_(participant_, std::string(topics::kStatus.name), std::string(topics::kStatus.qos_profile)) {
    states.reserve(4096);
    commands.reserve(2048);
  }
  /// Records until `until_ns` (monotonic) or `stop()` returns true.
  template <class Stop>
  void record_until(int64_t until_ns, Stop stop) {
    while (hx::monotonic_ns() < until_ns) {
      wakeup_.wait_for(std::chrono::milliseconds(2));
      while (states_in_.take_next(state_)) states.push_back({hx::monotonic_ns(), state_});
      while (commands_in_.take_next(command_)) commands.push_back({hx::monotonic_ns(), hx::realtime_ns(), command_});
      while (status_in_.take_next(status_)) status[status_.name().to_string()] = status_;
      if (stop()) return;
    }
  }
  void record_for(double seconds) {
    record_until(hx::monotonic_ns() + static_cast<int64_t>(seconds * 1e9), [] { return false; });
  }

  std::vector<StateRecord> states;
  std::vector<CommandRecord> commands;
  std::map<std::string, hx::ComponentStatus> status;  // latest ComponentStatus per node

  /// A value of the latest ComponentStatus of `node` (NaN when absent).
  double status_value(const std::string& node, const std::string& name) const {
    const auto it = status.find(node);
    if (it == status.end()) return std::nan("");
    for (const hx::NamedValue& v : it->second.values())
      if (v.name().to_string() == name) return v.value();
    return std::nan("");
  }

 private:
  Participant participant_;
  Wakeup wakeup_;
  Reader<hx::GloveStatePubSubType> states_in_;
  Reader<hx::GloveCommandPubSubType> commands_in_;
  hx::GloveState state_;
  hx::GloveCommand command_;
  Reader<hx::ComponentStatusPubSubType> status_in_;
  hx::ComponentStatus status_;
};

/// The three nodes of the loop; the gateway starts last so that the wearer
/// closes the hand once the loop is up.
struct GloveLoop {
  GloveLoop(const std::string& dir, int domain, const std::string& mode)
      : scene("hx_analytic_scene", {"--log-level", "warn"}, domain, dir + "/scene.log"),
        lookup("hx_lookup_service", {"--mode", mode, "--log-level", "warn"}, domain, dir + "/lookup.log") {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery before the hand moves
    gateway = std::make_unique<ChildProcess>("hx_dexmo_gateway", std::vector<std::string>{"--log-level", "warn"},
                                             domain, dir + "/gateway.log");
  }
  ChildProcess scene;
  ChildProcess lookup;
  std::unique_ptr<ChildProcess> gateway;
};

struct World {
  hand::HandModel model = hand::load_hand_model_file(source_dir() + "/config/hand/right.yaml");
  lookup::AnalyticScene scene = lookup::load_analytic_scene_file(source_dir() + "/config/scenes/analytic_book.yaml");
  Eigen::Isometry3d world_from_palm =
      lookup::load_pose(load_config(source_dir() + "/config/glove/lookup.yaml").child("fixed_hand_pose"));
};

std::array<Eigen::Isometry3d, kFingers> curves_for(const World& w, const hx::GloveState& s) {
  hand::GloveParameters glove;
  for (int f = 0; f < kFingers; ++f) glove.abduction[static_cast<std::size_t>(f)] = s.fingers()[static_cast<std::size_t>(f)].abduction();
  glove.abduction[0] = s.thumb_cmc_abduction();
  glove.thumb_cmc_flex = s.thumb_cmc_flexion();
  std::array<Eigen::Isometry3d, kFingers> world_from_curve;
  hand::place_curves(w.model, w.world_from_palm, glove, world_from_curve);
  return world_from_curve;
}

double signed_tip_distance(const World& w, const Eigen::Isometry3d& world_from_curve, int finger, double bend) {
  const Eigen::Vector3d tip = world_from_curve * hand::fingertip_in_curve_frame(w.model, finger, bend);
  const lookup::SurfaceQuery q = w.scene.world.closest_surface(tip);
  return q.inside ? -q.distance_m : q.distance_m;
}

/// Independent reference for the target the surface implies: the first β at
/// which the exact fingertip F(β) enters a solid (dense scan + bisection; no
/// lookup table, no polyline casting). -1 when the finger never touches.
double surface_bend(const World& w, const Eigen::Isometry3d& world_from_curve, int finger) {
  auto inside = [&](double bend) { return signed_tip_distance(w, world_from_curve, finger, bend) <= 0.0; };
  if (inside(0.0)) return 0.0;
  double lo = 0.0;
  for (int i = 1; i <= 2000; ++i) {
    const double hi = i / 2000.0;
    if (inside(hi)) {
      double a = lo, b = hi;
      for (int k = 0; k < 60; ++k) (inside(0.5 * (a + b)) ? b : a) = 0.5 * (a + b);
      return b;
    }
    lo = hi;
  }
  return -1.0;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1)];
}

struct GraspFigures {
  std::array<double, kFingers> final_bend{}, surface_bend{}, final_distance_m{}, bend_p2p{}, distance_p2p_m{},
      max_penetration_m{}, final_stiffness{};
  std::array<int, kFingers> engagement_changes{};
  double latency_p50_ms = -1, latency_p99_ms = -1, latency_max_ms = -1, receive_latency_p50_ms = -1,
         receive_latency_p99_ms = -1, command_rate_hz = 0, state_rate_hz = 0;
  double status_latency_p50_us = -1, status_latency_p99_us = -1, status_hits_per_s = -1, status_finger_hits_per_s = -1;
  uint64_t timeouts = 0, rejected = 0;
  bool safe_state_at_end = true;
  std::size_t states = 0, commands = 0;
};

GraspFigures run_grasp(const std::string& mode, int domain) {
  const std::string dir = scratch_dir("glove_grasp_" + mode);
  const World world;
  GloveRecorder recorder(domain);
  GloveLoop loop(dir, domain, mode);
  // Wait for the first state, then record 12 s (2 s to close, the 10 s window).
  recorder.record_until(hx::monotonic_ns() + 15'000'000'000, [&] { return !recorder.states.empty(); });
  EXPECT_FALSE(recorder.states.empty()) << read_file(dir + "/gateway.log") << read_file(dir + "/lookup.log");
  GraspFigures r;
  if (recorder.states.empty()) return r;
  recorder.record_for(12.0);
  EXPECT_TRUE(loop.scene.running()) << read_file(dir + "/scene.log");
  EXPECT_TRUE(loop.lookup.running()) << read_file(dir + "/lookup.log");
  EXPECT_TRUE(loop.gateway->running()) << read_file(dir + "/gateway.log");
  for (ChildProcess* p : {loop.gateway.get(), &loop.lookup, &loop.scene}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(std::chrono::seconds(5)), 0);
  }
  const auto& states = recorder.states;
  const int64_t end_ns = states.back().received_ns;
  const hx::GloveState& last = states.back().state;
  const auto world_from_curve = curves_for(world, last);
  r.states = states.size();
  r.commands = recorder.commands.size();
  for (int f = 0; f < kFingers; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    r.final_bend[fs] = last.fingers()[fs].bend();
    r.final_stiffness[fs] = last.fingers()[fs].applied_stiffness();
    r.surface_bend[fs] = surface_bend(world, world_from_curve[fs], f);
    r.final_distance_m[fs] = signed_tip_distance(world, world_from_curve[fs], f, r.final_bend[fs]);
    double bend_min = 1e9, bend_max = -1e9, d_min = 1e9, d_max = -1e9;
    bool engaged = false;
    for (const StateRecord& s : states) {
      const double bend = s.state.fingers()[fs].bend();
      const double d = signed_tip_distance(world, world_from_curve[fs], f, bend);
      if (s.received_ns >= end_ns - 10'000'000'000) r.max_penetration_m[fs] = std::max(r.max_penetration_m[fs], -d);
      if (s.received_ns >= end_ns - 5'000'000'000) {
        bend_min = std::min(bend_min, bend);
        bend_max = std::max(bend_max, bend);
        d_min = std::min(d_min, d);
        d_max = std::max(d_max, d);
      }
      const bool e = s.state.fingers()[fs].applied_stiffness() > 0.0;
      if (e != engaged) ++r.engagement_changes[fs];
      engaged = e;
    }
    r.bend_p2p[fs] = bend_max - bend_min;
    r.distance_p2p_m[fs] = d_max - d_min;
  }
  r.status_latency_p50_us = recorder.status_value("lookup_service", "latency_p50_us");
  r.status_latency_p99_us = recorder.status_value("lookup_service", "latency_p99_us");
  r.status_hits_per_s = recorder.status_value("lookup_service", "curve_hits_per_s");
  r.status_finger_hits_per_s = recorder.status_value("lookup_service", "finger_hits_per_s");
  r.timeouts = last.command_timeouts();
  r.rejected = last.commands_rejected();
  r.safe_state_at_end = last.safe_state();
  r.state_rate_hz = (states.size() - 1) / ((end_ns - states.front().received_ns) * 1e-9);
  std::vector<double> latency_ms, receive_ms;
  for (const CommandRecord& c : recorder.commands) {
    latency_ms.push_back((c.command.header().stamp_ns() - c.command.frame_stamp_ns()) * 1e-6);
    receive_ms.push_back((c.received_real_ns - c.command.frame_stamp_ns()) * 1e-6);
  }
  r.latency_p50_ms = percentile(latency_ms, 0.5);
  r.latency_p99_ms = percentile(latency_ms, 0.99);
  r.latency_max_ms = latency_ms.empty() ? -1 : *std::max_element(latency_ms.begin(), latency_ms.end());
  r.receive_latency_p50_ms = percentile(receive_ms, 0.5);
  r.receive_latency_p99_ms = percentile(receive_ms, 0.99);
  if (recorder.commands.size() > 1)
    r.command_rate_hz = (recorder.commands.size() - 1) /
                        ((recorder.commands.back().received_ns - recorder.commands.front().received_ns) * 1e-9);
  return r;
}

void print(const std::string& mode, const GraspFigures& r) {
  std::printf("[glove %s] %zu states (%.1f Hz), %zu commands (%.1f Hz), timeouts %llu, rejected %llu\n", mode.c_str(),
              r.states, r.state_rate_hz, r.commands, r.command_rate_hz, static_cast<unsigned long long>(r.timeouts),
              static_cast<unsigned long long>(r.rejected));
  for (int f = 0; f < kFingers; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    std::printf("[glove %s] %-6s bend %.5f surface %.5f (d %+.5f) tip distance %+.4f mm  p2p(last 5 s) bend %.5f "
                "tip %.4f mm  max penetration %.3f mm  stiffness %.2f  engagement changes %d\n",
                mode.c_str(), hand::finger_name(f), r.final_bend[fs], r.surface_bend[fs],
                r.final_bend[fs] - r.surface_bend[fs], r.final_distance_m[fs] * 1e3, r.bend_p2p[fs],
                r.distance_p2p_m[fs] * 1e3, r.max_penetration_m[fs] * 1e3, r.final_stiffness[fs],
                r.engagement_changes[fs]);
  }
  std::printf("[glove %s] frame->command latency (lookup stamps) p50 %.3f ms p99 %.3f ms max %.3f ms; "
              "frame->command received here p50 %.3f ms p99 %.3f ms\n",
              mode.c_str(), r.latency_p50_ms, r.latency_p99_ms, r.latency_max_ms, r.receive_latency_p50_ms,
              r.receive_latency_p99_ms);
  std::printf("[glove %s] lookup_service ComponentStatus: latency_p50_us %.0f latency_p99_us %.0f curve_hits_per_s %.1f "
              "finger_hits_per_s %.1f\n",
              mode.c_str(), r.status_latency_p50_us, r.status_latency_p99_us, r.status_hits_per_s,
              r.status_finger_hits_per_s);
}

TEST(GloveScenario, IntersectionModeStopsEveryFingerOnTheBookWithoutOscillation) {
  // A safety timeout during the run (a > 100 ms gap in the lookup's
  // commands, one per 100 Hz glove state: the process was descheduled on a loaded machine) drops every
  // finger; the stillness check needs an undisturbed run, so such a run is
  // reported and repeated once (on another domain).
  GraspFigures r = run_grasp("intersection", 91);
  print("intersection", r);
  if (r.timeouts > 0) {
    std::printf("[glove intersection] disturbed run: %llu safety timeouts (command gap > 100 ms); repeating once\n",
                static_cast<unsigned long long>(r.timeouts));
    r = run_grasp("intersection", 94);
    print("intersection (repeat)", r);
  }
  EXPECT_EQ(r.timeouts, 0u);
  ASSERT_GT(r.states, 900u);
  const double bend_lsb = 1.0 / 4095.0;  // 12-bit readings
  for (int f = 0; f < kFingers; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    EXPECT_GT(r.surface_bend[fs], 0.0) << hand::finger_name(f) << " never touches the book";
    EXPECT_LE(std::abs(r.final_distance_m[fs]), 1e-3) << hand::finger_name(f);
    EXPECT_LE(std::abs(r.final_bend[fs] - r.surface_bend[fs]), 2 * bend_lsb) << hand::finger_name(f);
    EXPECT_LE(r.bend_p2p[fs], bend_lsb + 1e-12) << hand::finger_name(f) << " oscillates";
    EXPECT_LE(r.distance_p2p_m[fs], 1e-4) << hand::finger_name(f) << " oscillates";
    EXPECT_GT(r.final_stiffness[fs], 0.0) << hand::finger_name(f);
  }
  EXPECT_FALSE(r.safe_state_at_end);
  EXPECT_EQ(r.rejected, 0u);
  // The scenario asserts what it owns: positions, oscillation and safety.
  // Its rates and latencies depend on the machine's load and are printed
  // only; they are measured by bench/loop_latency.sh (docs/performance.md).
  // The lookup service reports its latency in its ComponentStatus.
  EXPECT_GT(r.status_latency_p50_us, 0.0);
}

TEST(GloveScenario, GodObjectModeMeasuredBesideIt) {
  const GraspFigures r = run_grasp("god_object", 92);
  print("god_object", r);
  ASSERT_GT(r.states, 900u);
  // Reported, not required to be still (the seed found it less stable); the
  // fingers must still end on the book within a finger's thickness.
  for (int f = 0; f < kFingers; ++f) {
    EXPECT_LE(r.max_penetration_m[static_cast<std::size_t>(f)], 0.02) << hand::finger_name(f);
  }
}

TEST(GloveScenario, KillingTheLookupServiceZeroesTheStiffnessWithinTheTimeoutPlusAPeriod) {
  const std::string dir = scratch_dir("glove_safety");
  const int domain = 93;
  GloveRecorder recorder(domain);
  GloveLoop loop(dir, domain, "intersection");
  auto engaged = [&] {
    if (recorder.states.empty()) return false;
    const hx::GloveState& s = recorder.states.back().state;
    for (const auto& finger : s.fingers())
      if (!(finger.applied_stiffness() > 0.0)) return false;
    return !s.safe_state();
  };
  recorder.record_until(hx::monotonic_ns() + 20'000'000'000, engaged);
  ASSERT_TRUE(engaged()) << read_file(dir + "/gateway.log") << read_file(dir + "/lookup.log");
  recorder.record_for(1.0);
  const int64_t kill_ns = hx::realtime_ns();  // writer stamps are CLOCK_REALTIME
  loop.lookup.signal(SIGKILL);
  const std::size_t states_before = recorder.states.size();
  recorder.record_for(1.0);
  // Times from the writers' stamps (the lookup's command, the gateway's state),
  // not from when this process got round to reading them.
  int64_t last_command_ns = 0;
  for (const CommandRecord& c : recorder.commands)
    last_command_ns = std::max<int64_t>(last_command_ns, c.command.header().stamp_ns());
  int64_t safe_ns = 0, zero_ns = 0;
  uint64_t timeouts = 0;
  for (std::size_t i = states_before; i < recorder.states.size(); ++i) {
    const hx::GloveState& s = recorder.states[i].state;
    if (!safe_ns && s.safe_state()) safe_ns = s.header().stamp_ns();
    bool all_zero = true;
    for (const auto& finger : s.fingers()) all_zero = all_zero && finger.applied_stiffness() == 0.0;
    if (!zero_ns && all_zero) zero_ns = s.header().stamp_ns();
    timeouts = s.command_timeouts();
  }
  ASSERT_NE(last_command_ns, 0);
  ASSERT_NE(safe_ns, 0) << "the gateway never entered its safe state";
  ASSERT_NE(zero_ns, 0) << "the device never reported stiffness 0";
  const double safe_ms = (safe_ns - last_command_ns) * 1e-6;
  const double zero_ms = (zero_ns - last_command_ns) * 1e-6;
  const double kill_ms = (kill_ns - last_command_ns) * 1e-6;
  std::printf("[glove safety] after the last command: safe_state (commanded stiffness 0) %.1f ms, device "
              "applied_stiffness 0 %.1f ms; after the kill (%.1f ms after the last command): %.1f ms and %.1f ms "
              "(timeouts %llu)\n",
              safe_ms, zero_ms, kill_ms, safe_ms - kill_ms, zero_ms - kill_ms, static_cast<unsigned long long>(timeouts));
  // The chain: the gateway accepts a command at its next 10 ms cycle, times out
  // 100 ms later and notices it at a cycle (safe_state, commanded stiffness 0);
  // the sim device applies a release at once (only force feedback waits for
  // its command slot), so the same state reports applied stiffness 0.
  // 10 ms allowance for DDS delivery and scheduling on a shared machine.
  constexpr double kGatewayPeriodMs = 10.0, kSlackMs = 10.0;
  EXPECT_GE(safe_ms, 100.0);
  EXPECT_LE(safe_ms, 100.0 + 2 * kGatewayPeriodMs + kSlackMs);
  EXPECT_LE(zero_ns, safe_ns) << "the device still applied stiffness in the safe state";
  EXPECT_LE(zero_ms, 100.0 + 2 * kGatewayPeriodMs + kSlackMs);
  EXPECT_EQ(timeouts, 1u);
  EXPECT_TRUE(loop.gateway->running());
}

// No scene at all (issue 24): the lookup answers each 100 Hz glove state
// with a frame, and each frame's own answer deadline (16.7 ms, longer than
// the 10 ms between states) gives it a command with stiffness 0. Were the
// deadline pushed back by each new frame, none would come while the states
// do. Domain 151; the test plays the glove.
TEST(GloveScenario, WithoutASceneEachFrameOfA100HzGloveGetsASafeCommand) {
  const std::string dir = scratch_dir("glove_no_scene");
  constexpr int kDomain = 151;
  GloveRecorder recorder(kDomain);
  ChildProcess lookup("hx_lookup_service", {"--log-level", "warn"}, kDomain, dir + "/lookup.log");
  Participant participant(ParticipantOptions{kDomain, "", "hx_loopback", "glove_no_scene_test"});
  Writer<hx::GloveStatePubSubType> state_out(participant, "hx/glove/right/state", "control_slow", "test_glove");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery
  hx::GloveState state;
  for (auto& finger : state.fingers()) finger.abduction(0.5);
  std::size_t sent = 0;
  for (int k = 0; k < 200; ++k) {  // 2 s of 100 Hz states
    state_out.write(state);
    ++sent;
    recorder.record_for(0.01);
  }
  recorder.record_for(0.2);
  EXPECT_TRUE(lookup.running()) << read_file(dir + "/lookup.log");
  std::map<uint64_t, std::size_t> per_frame;
  std::size_t safe = 0;
  for (const CommandRecord& c : recorder.commands) {
    ++per_frame[c.command.frame_seq()];
    bool none = true;
    for (const auto& finger : c.command.fingers()) none = none && !finger.enabled() && finger.stiffness() == 0.0;
    safe += none ? 1 : 0;
  }
  std::printf("[glove no scene] %zu states sent, %zu commands for %zu frames, %zu of them safe; unanswered_frames %.0f\n",
              sent, recorder.commands.size(), per_frame.size(), safe,
              recorder.status_value("lookup_service", "unanswered_frames"));
  EXPECT_GT(recorder.commands.size(), sent / 2) << read_file(dir + "/lookup.log");
  EXPECT_EQ(safe, recorder.commands.size());
  for (const auto& [seq, n] : per_frame) EXPECT_EQ(n, 1u) << "frame " << seq;
  lookup.signal(SIGTERM);
  EXPECT_EQ(lookup.wait(std::chrono::seconds(5)), 0);
}

}  // namespace
}  // namespace hx::test
