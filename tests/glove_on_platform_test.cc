// The glove placed by the platform, moving (issue 14, docs/frames.md),
// domain 117, real processes: hx_frames (config/frames.yaml), the simulated
// cable gateway whose hand moves along x at up to 0.3 m/s (a 0.95 Hz, 50 mm
// sinusoid, 60 mm above the book), the tension solver, hx_analytic_scene and
// the lookup service placing the hand from hx/cable/a/effector. The test plays
// the glove: it sends glove states (fingers at bend 0.3) and takes each
// hx/glove/right/command as a device does, in effect from its arrival until the
// next one.
//
// The figure: where the lookup placed each fingertip (CurveFrames.fingertip_world
// of the frame the command answers) against where the simulated hand's
// fingertip truly is (hx/cable/a/sim_truth, through the same frame tree and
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
#include "hx/scenePubSubTypes.h"
#include "support/child_process.h"
#include "support/deep_reader.h"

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
  const auto key = config.find("pose_prediction_ms: ");
  if (key == std::string::npos) return "";  // the test reads config/glove/lookup.yaml's default
  config.replace(key, config.find(' ', key + 20) - key, "pose_prediction_ms: " + std::to_string(prediction_ms));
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
  std::vector<double> at_arrival_mm, over_hold_mm, hold_ms;
  double speed_max_mps = 0.0;
  std::size_t states_sent = 0, commands = 0;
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
  Writer<hx::GloveStatePubSubType> state_out(participant, "hx/glove/right/state", "control_slow", "test_glove");
  Wakeup wakeup;
  Reader<hx::CableSimTruthPubSubType> truth_in(participant, "hx/cable/a/sim_truth",
                                               recording_qos(participant, "control_fast"), &wakeup);
  Reader<hx::CurveFramesPubSubType> frames_in(participant, "hx/lookup/right/frames",
                                              recording_qos(participant, "control_slow"), &wakeup);
  Reader<hx::GloveCommandPubSubType> commands_in(participant, "hx/glove/right/command",
                                                 recording_qos(participant, "control_slow"), &wakeup);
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
  // `seconds` of truth at 1 kHz, read for up to three times as long: a
  // gateway this loaded machine slows publishes fewer (4,474 in 6 s seen).
  const int64_t end_ns = settle_ns + static_cast<int64_t>(seconds * 1e9);
  const int64_t limit_ns = settle_ns + static_cast<int64_t>(3.0 * seconds * 1e9);
  const std::size_t wanted = static_cast<std::size_t>(seconds * 1000.0);
  int64_t next_state_ns = 0;
  std::size_t states_sent = 0;
  while (hx::monotonic_ns() < end_ns || (truth.size() < wanted && hx::monotonic_ns() < limit_ns)) {
    if (hx::monotonic_ns() >= next_state_ns) {
      state_out.write(state);
      if (hx::monotonic_ns() >= settle_ns) ++states_sent;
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
  const double recorded_s = 1e-9 * static_cast<double>(hx::monotonic_ns() - settle_ns);
  for (ChildProcess* p : {&gateway, &lookup, &scene, &solver, &frames}) p->signal(SIGTERM);

  // The true fingertips: world_from_platform * platform_from_hand * effector_from_palm * tip in the palm.
  const FrameTree tree = load_frame_tree_file(source_dir() + "/config/frames.yaml");
  const Eigen::Isometry3d world_from_platform = tree.get(frames::kWorld, frames::platform({}));
  const Eigen::Isometry3d effector_from_palm = tree.get(frames::effector({}), frames::palm({}));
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
  out.states_sent = states_sent;
  out.commands = commands.size();
  std::size_t ti = 0;
  for (std::size_t k = 0; k + 1 < commands.size(); ++k) {
    const auto frame = placed.find(commands[k].frame_seq);
    if (frame == placed.end()) continue;
    out.hold_ms.push_back((commands[k + 1].arrival_ns - commands[k].arrival_ns) * 1e-6);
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
  std::printf("[glove_on_platform] pose_prediction_ms %.0f: %zu truth samples in %.1f s, %zu glove states sent, %zu "
              "commands, %zu frames; hand up to %.2f m/s; a command held p50 %.1f ms, p95 %.1f ms\n",
              prediction_ms, truth.size(), recorded_s, states_sent, commands.size(), placed.size(), out.speed_max_mps,
              percentile(out.hold_ms, 0.5), percentile(out.hold_ms, 0.95));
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
  const Errors predicted = run(dir, 6.0, 6.0);
  ASSERT_GT(plain.over_hold_mm.size(), 3000u) << read_file(dir + "/lookup_0.log") << read_file(dir + "/gateway_0.log");
  ASSERT_GT(predicted.over_hold_mm.size(), 3000u) << read_file(dir + "/lookup_6.log");
  // The lookup answers every glove state (no 30 Hz limit: that would be 0.3
  // of them); a state it missed under load was overwritten (keep last 1).
  for (const Errors* e : {&plain, &predicted})
    EXPECT_GT(e->commands, e->states_sent / 2) << e->commands << " commands for " << e->states_sent << " states";
  EXPECT_GT(plain.speed_max_mps, 0.25);
  EXPECT_GT(predicted.speed_max_mps, 0.25);
  const double ratio = percentile(predicted.over_hold_mm, 0.5) / percentile(plain.over_hold_mm, 0.5);
  std::printf("[glove_on_platform] over the hold, p50 with / without prediction: %.2f\n", ratio);
  EXPECT_LT(ratio, 0.8) << "the prediction must bring the fingertips closer over the time each command holds";
}

// ---------------------------------------------------------------------------
// config/deploy/glove_on_platform.yaml itself (hx launch, domain 118): the
// platform lowers the simulated hand onto the paper-scale book and the scene
// holds it there (pressing: in contact, penetration <= 1 mm); the glove's
// wearer is the same simulated person (hx_dexmo_gateway --hand-from-platform):
// the fingers stay open while the hand reaches down and close once it is on
// the book; they hold their contact
// (every finger engaged) and stop at its surface: each fingertip's height
// over the scene file's book (top at z = 0, 0.24 x 0.17 m turned 10 deg),
// from the true hand (hx/cable/a/sim_truth) and the bends the glove reports,
// within 0.5 mm, peak-to-peak <= 0.1 mm over 5 s; then each loop is
// killed in turn (safety).

constexpr int kLabDomain = 118;

struct GloveSample {
  int64_t stamp_ns;
  hx::GloveState state;
};
struct CableSample {
  int64_t stamp_ns;
  hx::CableState state;
};

/// The fingertip's height over the book's top (m), or NaN when it is not above the book.
double height_over_book(const Eigen::Vector3d& tip) {
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-10.0 * M_PI / 180.0) * tip.head<2>();
  if (std::fabs(local.x()) > 0.12 || std::fabs(local.y()) > 0.085) return std::nan("");
  return tip.z();
}

std::map<std::string, YAML::Node> lab_status() {
  int code = -1;
  const std::string out = run_capture("HX_DOMAIN=" + std::to_string(kLabDomain) + " " + binary_dir() +
                                          "/hx status --json --timeout 2.5 2>/dev/null",
                                      &code);
  std::map<std::string, YAML::Node> by_name;
  if (code != 0) return by_name;
  const YAML::Node all = YAML::Load(out);
  for (std::size_t i = 0; i < all.size(); ++i) by_name[all[i]["component"].as<std::string>()] = all[i];
  return by_name;
}

/// The lab file, started under hx launch, and everything it publishes that
/// the checks read, by the writers' stamps.
struct GloveOnPlatformLab {
  explicit GloveOnPlatformLab(const std::string& scratch)
      : dir(scratch),
        participant(ParticipantOptions{kLabDomain, "", "hx_loopback", "glove_on_platform_lab_test"}),
        glove_in(participant, "hx/glove/right/state", recording_qos(participant, "control_slow"), &wakeup),
        glove_commands_in(participant, "hx/glove/right/command", recording_qos(participant, "control_slow"), &wakeup),
        cable_in(participant, "hx/cable/a/state", recording_qos(participant, "control_fast"), &wakeup),
        cable_commands_in(participant, "hx/cable/a/command", recording_qos(participant, "control_fast"), &wakeup),
        truth_in(participant, "hx/cable/a/sim_truth", recording_qos(participant, "control_fast"), &wakeup),
        contact_in(participant, "hx/scene/a/effector_contact", recording_qos(participant, "control_fast"), &wakeup),
        launch("hx", {"launch", write_lab_file(scratch)}, kLabDomain, scratch + "/launch.log") {}

  static std::string write_lab_file(const std::string& dir) {
    YAML::Node lab = YAML::LoadFile(source_dir() + "/config/deploy/glove_on_platform.yaml");
    lab["working_directory"] = source_dir();
    YAML::Emitter emitted;
    emitted << lab;
    const std::string lab_file = dir + "/glove_on_platform.yaml";
    std::ofstream(lab_file) << emitted.c_str() << "\n";
    return lab_file;
  }

  void record_for(double seconds) {
    const int64_t end = hx::monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
    while (hx::monotonic_ns() < end) {
      wakeup.wait_for(std::chrono::milliseconds(1));
      while (glove_in.take_next(gs)) glove.push_back({gs.header().stamp_ns(), gs});
      while (glove_commands_in.take_next(gc)) {  // by their own stamps: a queue read late keeps its times
        glove_commands.push_back(gc);
        glove_command_ns.push_back(gc.header().stamp_ns());
      }
      while (cable_in.take_next(cs)) cable.push_back({cs.header().stamp_ns(), cs});
      while (cable_commands_in.take_next(cc)) cable_command_ns.push_back(cc.header().stamp_ns());
      while (truth_in.take_next(ts))
        truth.push_back({ts.header().stamp_ns(), hx::to_isometry(ts.platform_from_hand()), 0.0});
      while (contact_in.take_next(ec)) {
        contacts.push_back(ec);
        contact_ns.push_back(ec.header().stamp_ns());
      }
    }
  }
  std::string log() const { return read_file(dir + "/launch.log"); }

  const std::string dir;
  Participant participant;
  Wakeup wakeup;
  Reader<hx::GloveStatePubSubType> glove_in;
  Reader<hx::GloveCommandPubSubType> glove_commands_in;
  Reader<hx::CableStatePubSubType> cable_in;
  Reader<hx::CableCommandPubSubType> cable_commands_in;
  Reader<hx::CableSimTruthPubSubType> truth_in;
  Reader<hx::EffectorContactPubSubType> contact_in;
  ChildProcess launch;

  std::vector<GloveSample> glove;
  std::vector<CableSample> cable;
  std::vector<Truth> truth;
  std::vector<hx::EffectorContact> contacts;
  std::vector<hx::GloveCommand> glove_commands;
  std::vector<int64_t> glove_command_ns, cable_command_ns;  // their stamps (realtime)
  std::vector<int64_t> contact_ns;                          // their stamps (realtime)

 private:
  hx::GloveState gs;
  hx::GloveCommand gc;
  hx::CableState cs;
  hx::CableCommand cc;
  hx::CableSimTruth ts;
  hx::EffectorContact ec;
};

/// The lab's frames and the right hand model, as the lookup has them.
struct LabFrames {
  LabFrames() {
    const FrameTree tree = load_frame_tree_file(source_dir() + "/config/frames.yaml");
    world_from_platform = tree.get(frames::kWorld, frames::platform({}));
    effector_from_palm = tree.get(frames::effector({}), frames::palm({}));
  }
  Eigen::Isometry3d world_from_palm(const Truth& x) const {
    return world_from_platform * x.platform_from_hand * effector_from_palm;
  }
  Eigen::Isometry3d world_from_platform, effector_from_palm;
  hand::HandModel model = hand::load_hand_model_file(source_dir() + "/config/hand/right.yaml");
};

/// Each fingertip two ways: from the bends the glove reports (12-bit
/// sensors) and where the device holds it: a finger held by its constraint
/// (reported within two counts of the target it applies) is at that
/// target, which the sensor reads only to a count. Heights over the book.
struct FingertipsOverBook {
  std::array<double, kFingers> lo, hi, sum, held_lo, held_hi, count_mm;
  std::size_t n = 0, off_book = 0, held = 0;
};

FingertipsOverBook fingertips_over_book(const GloveOnPlatformLab& lab, const LabFrames& frames, int64_t window_start) {
  constexpr double kCount = 1.0 / 4096.0;
  FingertipsOverBook r;
  r.lo.fill(1e9);
  r.hi.fill(-1e9);
  r.held_lo.fill(1e9);
  r.held_hi.fill(-1e9);
  r.sum.fill(0.0);
  r.count_mm.fill(0.0);
  hand::HandData data(frames.model);
  std::size_t ti = 0;
  for (const GloveSample& g : lab.glove) {
    if (g.stamp_ns < window_start) continue;
    while (ti + 1 < lab.truth.size() && lab.truth[ti + 1].stamp_ns <= g.stamp_ns) ++ti;
    const Eigen::Isometry3d world_from_palm = frames.world_from_palm(lab.truth[ti]);
    hand::GloveParameters p;
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      p.bend[fs] = g.state.fingers()[fs].bend();
      p.abduction[fs] = g.state.fingers()[fs].abduction();
    }
    p.abduction[0] = g.state.thumb_cmc_abduction();
    p.thumb_cmc_flex = g.state.thumb_cmc_flexion();
    hand::forward_kinematics(frames.model, world_from_palm, p, data);
    const std::array<Eigen::Vector3d, kFingers> sensed = data.fingertip_world;
    hand::GloveParameters at_target = p, one_count = p;
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      const double target = g.state.fingers()[fs].applied_target();
      const bool is_held = g.state.fingers()[fs].applied_stiffness() > 0.0 && std::fabs(p.bend[fs] - target) <= 2 * kCount;
      at_target.bend[fs] = is_held ? target : p.bend[fs];
      r.held += is_held ? 1 : 0;
      one_count.bend[fs] = p.bend[fs] + kCount;
    }
    hand::forward_kinematics(frames.model, world_from_palm, at_target, data);
    const std::array<Eigen::Vector3d, kFingers> at_hold = data.fingertip_world;
    hand::forward_kinematics(frames.model, world_from_palm, one_count, data);
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      r.count_mm[fs] = std::max(r.count_mm[fs], (data.fingertip_world[fs] - sensed[fs]).norm() * 1e3);
      const double h = height_over_book(sensed[fs]), h_held = height_over_book(at_hold[fs]);
      if (std::isnan(h) || std::isnan(h_held)) {
        ++r.off_book;
        continue;
      }
      r.lo[fs] = std::min(r.lo[fs], h);
      r.hi[fs] = std::max(r.hi[fs], h);
      r.held_lo[fs] = std::min(r.held_lo[fs], h_held);
      r.held_hi[fs] = std::max(r.held_hi[fs], h_held);
      r.sum[fs] += h;
    }
    ++r.n;
  }
  return r;
}

/// One simulated person: the wearer's fingers stay open while the
/// platform's hand reaches down, and close once it is on the book (within
/// 1 mm of `rest_z`, where it rests).
void check_one_person(const GloveOnPlatformLab& lab, const LabFrames& frames, double rest_z) {
  int64_t hand_down_ns = 0, first_bend_ns = 0;
  for (const Truth& x : lab.truth) {
    if (std::fabs(frames.world_from_palm(x).translation().z() - rest_z) < 0.001) {
      hand_down_ns = x.stamp_ns;
      break;
    }
  }
  std::size_t open_while_reaching = 0;
  for (const GloveSample& g : lab.glove) {
    double most = 0.0;
    for (const auto& finger : g.state.fingers()) most = std::max(most, finger.bend());
    if (most > 0.1) {
      first_bend_ns = g.stamp_ns;
      break;
    }
    if (g.stamp_ns < hand_down_ns) ++open_while_reaching;
  }
  std::printf("[glove_on_platform] one person: %zu glove states open while the hand reached down; the fingers "
              "closed %.0f ms after it was on the book\n",
              open_while_reaching, (first_bend_ns - hand_down_ns) * 1e-6);
  ASSERT_NE(hand_down_ns, 0);
  EXPECT_GT(open_while_reaching, 100u) << "the glove ran while the hand reached down, its fingers open (1 s or more)";
  EXPECT_GT(first_bend_ns, hand_down_ns) << "the fingers close only once the hand is on the book";
  EXPECT_LT(first_bend_ns - hand_down_ns, 1'500'000'000);
}

/// Static and pressing, the last 5 s: the fingertips at the book's
/// surface and still, the fingers engaged, the platform in contact.
void check_static_window(const GloveOnPlatformLab& lab, int64_t window_start) {
  const LabFrames frames;
  const FingertipsOverBook tips = fingertips_over_book(lab, frames, window_start);
  ASSERT_GT(tips.n, 300u);
  double hand_lo = 1e9, hand_hi = -1e9;
  for (const Truth& x : lab.truth) {
    if (x.stamp_ns < window_start) continue;
    const double z = frames.world_from_palm(x).translation().z();
    hand_lo = std::min(hand_lo, z);
    hand_hi = std::max(hand_hi, z);
  }
  const double hand_p2p_mm = (hand_hi - hand_lo) * 1e3;
  check_one_person(lab, frames, 0.5 * (hand_lo + hand_hi));
  if (::testing::Test::HasFatalFailure()) return;
  std::printf("[glove_on_platform] the hand (wrist frame, true) on the book: height p2p %.4f mm over 5 s\n", hand_p2p_mm);
  EXPECT_EQ(tips.off_book, 0u) << "every fingertip is above the book";
  std::printf("[glove_on_platform] %.0f %% of the finger samples of the last 5 s held by their constraint\n",
              100.0 * static_cast<double>(tips.held) / static_cast<double>(tips.n * kFingers));
  EXPECT_GT(tips.held, tips.n * kFingers * 9 / 10) << "the fingers rest on the book, held";
  for (int f = 0; f < kFingers; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const double mean_mm = tips.sum[fs] / static_cast<double>(tips.n) * 1e3, p2p_mm = (tips.hi[fs] - tips.lo[fs]) * 1e3;
    const double held_p2p_mm = (tips.held_hi[fs] - tips.held_lo[fs]) * 1e3;
    std::printf("[glove_on_platform] %-6s fingertip over the book: %+.3f mm (true hand, world); p2p over 5 s %.4f mm "
                "where the device holds it, %.4f mm as its sensor reads it (one count: %.3f mm at the tip)\n",
                hand::finger_name(f), mean_mm, held_p2p_mm, p2p_mm, tips.count_mm[fs]);
    EXPECT_LE(std::fabs(mean_mm), 0.5) << hand::finger_name(f);
    // No oscillation: the lookup places a resting hand by the mean of its
    // estimates (pose_rest_*), not each estimate's count flips.
    EXPECT_LE(held_p2p_mm, 0.1) << hand::finger_name(f);
    EXPECT_LE(p2p_mm, 0.1 + 2.0 * tips.count_mm[fs]) << hand::finger_name(f) << ": the sensor reads it to a count";
  }
  // The fingers hold their contact: every command of the last 5 s engages all five.
  std::size_t engaged_commands = 0, recent_commands = 0;
  for (std::size_t i = 0; i < lab.glove_commands.size(); ++i) {
    if (lab.glove_command_ns[i] < window_start) continue;
    ++recent_commands;
    bool all = true;
    for (const auto& finger : lab.glove_commands[i].fingers()) all = all && finger.enabled() && finger.stiffness() > 0.0;
    engaged_commands += all ? 1 : 0;
  }
  std::printf("[glove_on_platform] the fingers: %zu of %zu glove commands of the last 5 s engage all five\n",
              engaged_commands, recent_commands);
  EXPECT_GT(recent_commands, 120u);
  EXPECT_EQ(engaged_commands, recent_commands);
  double penetration_max = 0.0;
  std::size_t in_contact = 0, recent = 0;
  for (std::size_t i = 0; i < lab.contacts.size(); ++i) {
    if (lab.contact_ns[i] < window_start) continue;
    ++recent;
    in_contact += lab.contacts[i].in_contact() ? 1 : 0;
    penetration_max = std::max(penetration_max, lab.contacts[i].penetration_m());
  }
  std::printf("[glove_on_platform] the platform on the book: %zu of %zu contact reports in contact, penetration at "
              "most %.3f mm\n",
              in_contact, recent, penetration_max * 1e3);
  EXPECT_GT(recent, 300u);
  EXPECT_EQ(in_contact, recent);
  EXPECT_LE(penetration_max, 0.001);
}

/// How many of `stamps` from `from_index` on lie in the second after
/// `from_ns`. By their stamps: the deep readers queue what came while hx status ran.
std::size_t stamped_within(const std::vector<int64_t>& stamps, std::size_t from_index, int64_t from_ns) {
  std::size_t n = 0;
  for (std::size_t i = from_index; i < stamps.size(); ++i) n += stamps[i] > from_ns && stamps[i] <= from_ns + 1'000'000'000;
  return n;
}

/// Safety 1: kill -9 the lookup service. The glove goes safe within its
/// 100 ms command timeout and a 10 ms period; the platform goes on.
void kill_the_lookup(GloveOnPlatformLab& lab) {
  auto status = lab_status();
  ASSERT_TRUE(status.count("lookup_service")) << lab.log();
  const std::size_t glove_before = lab.glove.size(), contacts_before = lab.contacts.size(),
                    cable_commands_before = lab.cable_command_ns.size();
  lab.record_for(0.2);  // what came while hx status listened
  const int64_t lookup_killed_ns = hx::realtime_ns();
  kill(status["lookup_service"]["pid"].as<pid_t>(), SIGKILL);
  lab.record_for(1.0);
  // The last command of the killed lookup (the supervisor starts another after 0.1 s).
  int64_t last_glove_command = 0;
  for (const int64_t t : lab.glove_command_ns)
    if (t <= lookup_killed_ns + 5'000'000) last_glove_command = t;
  double glove_safe_ms = std::nan("");
  for (std::size_t i = glove_before; i < lab.glove.size(); ++i) {
    bool zero = true;
    for (const auto& finger : lab.glove[i].state.fingers()) zero = zero && finger.applied_stiffness() == 0.0;
    if (zero && lab.glove[i].stamp_ns > last_glove_command - 20'000'000) {
      glove_safe_ms = (lab.glove[i].stamp_ns - last_glove_command) * 1e-6;
      break;
    }
  }
  const std::size_t contacts_after = stamped_within(lab.contact_ns, contacts_before, lookup_killed_ns);
  const std::size_t cable_commands_after = stamped_within(lab.cable_command_ns, cable_commands_before, lookup_killed_ns);
  std::printf("[glove_on_platform] lookup killed: glove at stiffness 0 %.1f ms after its last command; meanwhile %zu "
              "contact reports and %zu cable commands in 1 s\n",
              glove_safe_ms, contacts_after, cable_commands_after);
  EXPECT_LE(glove_safe_ms, 100.0 + 10.0 + 15.0);
  EXPECT_GT(contacts_after, 50u) << "the platform goes on rendering the book";
  EXPECT_GT(cable_commands_after, 500u);
}

/// Safety 2: kill -9 the solver: the platform goes safe (Tmin), the glove goes on.
void kill_the_solver(GloveOnPlatformLab& lab) {
  auto status = lab_status();
  ASSERT_TRUE(status.count("tension_solver")) << lab.log();
  const std::size_t cable_before = lab.cable.size(), glove_commands_before = lab.glove_command_ns.size();
  lab.record_for(0.2);
  const int64_t solver_killed_ns = hx::realtime_ns();
  kill(status["tension_solver"]["pid"].as<pid_t>(), SIGKILL);
  lab.record_for(1.0);
  int64_t last_cable_command = 0;
  for (const int64_t t : lab.cable_command_ns)
    if (t <= solver_killed_ns + 2'000'000) last_cable_command = t;
  double cable_safe_ms = std::nan("");
  for (std::size_t i = cable_before; i < lab.cable.size(); ++i) {
    bool at_min = lab.cable[i].stamp_ns > last_cable_command;
    for (double t : lab.cable[i].state.commanded_n()) at_min = at_min && std::fabs(t - 1.0) < 1e-6;
    if (at_min) {
      cable_safe_ms = (lab.cable[i].stamp_ns - last_cable_command) * 1e-6;
      break;
    }
  }
  bool glove_safe_after = false;
  for (std::size_t i = lab.glove.size() - 10; i < lab.glove.size(); ++i)
    glove_safe_after = glove_safe_after || lab.glove[i].state.safe_state();
  const std::size_t glove_commands_after = stamped_within(lab.glove_command_ns, glove_commands_before, solver_killed_ns);
  std::printf("[glove_on_platform] solver killed: cable units at Tmin %.1f ms after their last command; meanwhile %zu "
              "glove commands in 1 s\n",
              cable_safe_ms, glove_commands_after);
  EXPECT_LE(cable_safe_ms, 5.0 + 7.0 + 5.0) << "command timeout 5 ms + 7 ms ramp";
  EXPECT_GT(glove_commands_after, 20u) << "the glove goes on";
  EXPECT_FALSE(glove_safe_after);
}

TEST(GloveOnPlatform, OnTheBookTheFingersStopAtItsSurfaceThePlatformHoldsTheHandAndEachLoopFailsAlone) {
  GloveOnPlatformLab lab(scratch_dir("glove_on_platform_lab"));
  // The hand is on the book by about 7 s; the wearer closes at the end of its reach.
  lab.record_for(20.0);
  const int64_t window_start = hx::realtime_ns() - 5'000'000'000;
  ASSERT_GT(lab.glove.size(), 600u) << lab.log();  // 100 Hz from 8 s on
  // The true hand through the static window: each glove sample is paired
  // with the newest truth before it, and a resting hand moves nothing in
  // the 5 ms between samples at 200 Hz. (How fast the gateway's loop runs
  // is the host's: a clean-clone CI run saw it publish 9,714 in 17 s.)
  std::size_t truth_in_window = 0;
  for (const Truth& x : lab.truth) truth_in_window += x.stamp_ns >= window_start;
  std::printf("[glove_on_platform] %zu sim-truth samples, %zu in the last 5 s\n", lab.truth.size(), truth_in_window);
  ASSERT_GT(truth_in_window, 1000u) << lab.log();
  check_static_window(lab, window_start);
  if (HasFatalFailure()) return;
  kill_the_lookup(lab);
  if (HasFatalFailure()) return;
  // The supervisor restarts the lookup; then the solver.
  lab.record_for(3.0);
  kill_the_solver(lab);
  if (HasFatalFailure()) return;
  lab.launch.signal(SIGINT);
  EXPECT_EQ(lab.launch.wait(std::chrono::seconds(20)), 0) << lab.log();
}

}  // namespace
}  // namespace hx::test
