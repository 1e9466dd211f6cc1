// The glove placed by the platform, moving (issue 14, docs/frames.md),
// domain 117, real processes: hx_frames (config/frames.yaml), the simulated
// cable gateway whose hand moves along x at up to 0.3 m/s (a 0.95 Hz, 50 mm
// sinusoid, 60 mm above the book), the tension solver, hx_analytic_scene and
// the lookup service placing the hand from hx/cable/effector. The test plays
// the glove: it sends glove states (fingers at bend 0.3) and takes each
// hx/glove/command as a device does, in effect from its arrival until the
// next one.
//
// The figure: where the lookup placed each fingertip (CurveFrames.fingertip_world
// of the frame the command answers) against where the simulated hand's
// fingertip truly is (hx/cable/sim_truth, through the same frame tree and
// the hand model), at the command's arrival and over the time it is in
// effect, without prediction and with pose_prediction_ms (the effector's
// velocities carry the pose to the middle of that time). Two runs of the
// same motion.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/core/clock.h"
#include "hx/core/frames.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/glovePubSubTypes.h"
#include "hx/hand/forward_kinematics.h"
#include "hx/lookupPubSubTypes.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

constexpr int kDomain = 117;
constexpr int kFingers = hand::kFingerCount;

std::string write_gateway_config(const std::string& dir) {
  YAML::Node root = YAML::LoadFile(source_dir() + "/config/cable/gateway.yaml");
  root["gateway"]["platform"] = source_dir() + "/config/cable/platform.yaml";
  // 2 pi 0.95 Hz x 0.05 m = 0.30 m/s at the centre; 0.19 m below the
  // platform's centre is 0.06 m above the book (config/frames.yaml).
  root["sim"]["hand"]["trajectory"] = YAML::Load(
      "{type: sinusoid, position_m: [0, 0, -0.19], grasp_radius_m: 0.085, amplitude_m: [0.05, 0, 0], "
      "frequency_hz: 0.95}");
  YAML::Emitter out;
  out << root;
  const std::string path = dir + "/gateway.yaml";
  std::ofstream(path) << out.c_str() << "\n";
  return path;
}

std::string write_lookup_config(const std::string& dir, double prediction_ms) {
  std::string config = read_file(source_dir() + "/config/glove/lookup.yaml");
  const auto model = config.find("../hand/right.yaml");
  config.replace(model, 18, source_dir() + "/config/hand/right.yaml");
  const auto key = config.find("pose_prediction_ms: 17");
  if (key == std::string::npos) return "";  // the test reads config/glove/lookup.yaml's default
  config.replace(key, 22, "pose_prediction_ms: " + std::to_string(prediction_ms));
  const std::string path = dir + "/lookup_" + std::to_string(static_cast<int>(prediction_ms)) + ".yaml";
  std::ofstream(path) << config;
  return path;
}

struct Truth {
  int64_t stamp_ns;
  Eigen::Isometry3d platform_from_hand;
  double speed_mps;
};
struct Command {
  int64_t arrival_ns;  // realtime, at the test (the device)
  uint64_t frame_seq;
};

struct Errors {
  std::vector<double> at_arrival_mm, over_hold_mm;
  double speed_max_mps = 0.0;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

/// One run: the lab with the lookup at `prediction_ms`, 3 s to settle, then
/// `seconds` recorded; the fingertip errors.
Errors run(const std::string& dir, double prediction_ms, double seconds) {
  const std::string gateway_config = write_gateway_config(dir);
  const std::string lookup_config = write_lookup_config(dir, prediction_ms);
  const std::string tag = std::to_string(static_cast<int>(prediction_ms));
  ChildProcess frames("hx_frames", {"--log-level", "warn"}, kDomain, dir + "/frames_" + tag + ".log");
  ChildProcess solver("hx_tension_solver", {"--log-level", "warn"}, kDomain, dir + "/solver_" + tag + ".log");
  ChildProcess scene("hx_analytic_scene", {"--log-level", "warn"}, kDomain, dir + "/scene_" + tag + ".log");
  ChildProcess lookup("hx_lookup_service", {"--config", lookup_config, "--log-level", "warn"}, kDomain,
                      dir + "/lookup_" + tag + ".log");
  Participant participant(ParticipantOptions{kDomain, "", "hx_loopback", "glove_on_platform_test"});
  Writer<hx::GloveStatePubSubType> state_out(participant, "hx/glove/state", "control_slow", "test_glove");
  Wakeup wakeup;
  Reader<hx::CableSimTruthPubSubType> truth_in(participant, "hx/cable/sim_truth", "control_fast", &wakeup);
  Reader<hx::CurveFramesPubSubType> frames_in(participant, "hx/lookup/frames", "control_slow", &wakeup);
  Reader<hx::GloveCommandPubSubType> commands_in(participant, "hx/glove/command", "control_slow", &wakeup);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ChildProcess gateway("hx_cable_gateway", {"--config", gateway_config, "--log-level", "warn"}, kDomain,
                       dir + "/gateway_" + tag + ".log");

  hx::GloveState state;
  for (auto& finger : state.fingers()) {
    finger.bend(0.3);
    finger.abduction(0.5);
  }
  state.thumb_cmc_abduction(0.5);
  state.thumb_cmc_flexion(0.5);
  std::vector<Truth> truth;
  std::map<uint64_t, hx::CurveFrames> placed;
  std::vector<Command> commands;
  hx::CableSimTruth t;
  hx::CurveFrames f;
  hx::GloveCommand c;
  const int64_t settle_ns = hx::monotonic_ns() + 3'000'000'000;
  const int64_t end_ns = settle_ns + static_cast<int64_t>(seconds * 1e9);
  int64_t next_state_ns = 0;
  while (hx::monotonic_ns() < end_ns) {
    if (hx::monotonic_ns() >= next_state_ns) {
      state_out.write(state);
      next_state_ns = hx::monotonic_ns() + 10'000'000;  // 100 Hz
    }
    wakeup.wait_for(std::chrono::microseconds(500));
    const bool keep = hx::monotonic_ns() >= settle_ns;
    while (truth_in.take_next(t))
      if (keep) truth.push_back({t.header().stamp_ns(), hx::to_isometry(t.platform_from_hand()), hx::to_eigen(t.hand_velocity()).norm()});
    while (frames_in.take_next(f))
      if (keep) placed[f.header().seq()] = f;
    while (commands_in.take_next(c))
      if (keep) commands.push_back({hx::realtime_ns(), c.frame_seq()});
  }
  for (ChildProcess* p : {&gateway, &lookup, &scene, &solver, &frames}) p->signal(SIGTERM);

  // The true fingertips: world_from_platform * platform_from_hand * effector_from_palm * tip in the palm.
  const FrameTree tree = load_frame_tree_file(source_dir() + "/config/frames.yaml");
  const Eigen::Isometry3d world_from_platform = tree.get(frames::kWorld, frames::kPlatform);
  const Eigen::Isometry3d effector_from_palm = tree.get(frames::kEffector, frames::kPalm);
  const hand::HandModel model = hand::load_hand_model_file(source_dir() + "/config/hand/right.yaml");
  hand::GloveParameters glove;
  for (int k = 0; k < kFingers; ++k) {
    glove.bend[static_cast<std::size_t>(k)] = 0.3;
    glove.abduction[static_cast<std::size_t>(k)] = 0.5;
  }
  glove.thumb_cmc_flex = 0.5;
  hand::HandData data(model);
  hand::forward_kinematics(model, Eigen::Isometry3d::Identity(), glove, data);

  Errors out;
  std::size_t ti = 0;
  for (std::size_t k = 0; k + 1 < commands.size(); ++k) {
    const auto frame = placed.find(commands[k].frame_seq);
    if (frame == placed.end()) continue;
    bool first = true;
    for (; ti < truth.size() && truth[ti].stamp_ns < commands[k + 1].arrival_ns; ++ti) {
      if (truth[ti].stamp_ns < commands[k].arrival_ns) continue;
      const Eigen::Isometry3d world_from_palm = world_from_platform * truth[ti].platform_from_hand * effector_from_palm;
      double worst = 0.0;
      for (int fi = 0; fi < kFingers; ++fi) {
        const auto fs = static_cast<std::size_t>(fi);
        const Eigen::Vector3d true_tip = world_from_palm * data.fingertip_world[fs];
        worst = std::max(worst, (hx::to_eigen(frame->second.fingertip_world()[fs]) - true_tip).norm());
      }
      if (first) out.at_arrival_mm.push_back(worst * 1e3);
      out.over_hold_mm.push_back(worst * 1e3);
      first = false;
    }
  }
  for (const Truth& x : truth) out.speed_max_mps = std::max(out.speed_max_mps, x.speed_mps);
  std::printf("[glove_on_platform] pose_prediction_ms %.0f: %zu truth samples, %zu commands, %zu frames; hand up to "
              "%.2f m/s\n",
              prediction_ms, truth.size(), commands.size(), placed.size(), out.speed_max_mps);
  std::printf("[glove_on_platform]   fingertip error at the command's arrival: p50 %.2f mm, p95 %.2f mm, max %.2f mm\n",
              percentile(out.at_arrival_mm, 0.5), percentile(out.at_arrival_mm, 0.95),
              percentile(out.at_arrival_mm, 1.0));
  std::printf("[glove_on_platform]   over the time it is in effect:        p50 %.2f mm, p95 %.2f mm, max %.2f mm\n",
              percentile(out.over_hold_mm, 0.5), percentile(out.over_hold_mm, 0.95), percentile(out.over_hold_mm, 1.0));
  return out;
}

TEST(GloveOnPlatform, PosePredictionBringsTheMovingFingertipsCloserToTheTrueHand) {
  const std::string dir = scratch_dir("glove_on_platform");
  const Errors plain = run(dir, 0.0, 6.0);
  const Errors predicted = run(dir, 17.0, 6.0);
  ASSERT_GT(plain.over_hold_mm.size(), 3000u) << read_file(dir + "/lookup_0.log") << read_file(dir + "/gateway_0.log");
  ASSERT_GT(predicted.over_hold_mm.size(), 3000u) << read_file(dir + "/lookup_17.log");
  EXPECT_GT(plain.speed_max_mps, 0.25);
  EXPECT_GT(predicted.speed_max_mps, 0.25);
  const double ratio = percentile(predicted.over_hold_mm, 0.5) / percentile(plain.over_hold_mm, 0.5);
  std::printf("[glove_on_platform] over the hold, p50 with / without prediction: %.2f\n", ratio);
  EXPECT_LT(ratio, 0.8) << "the prediction must bring the fingertips closer over the time each command holds";
}

}  // namespace
}  // namespace hx::test
