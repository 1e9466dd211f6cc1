// The lab's frame tree between real processes (docs/frames.md), domain 116:
// hx_frames publishes a tree with rotations and offsets (config written
// here), hx_scene_service (small scene) and hx_lookup_service apply it. The
// test plays the glove gateway and the tension solver: it sends glove states
// and an effector pose given in the platform's frame, and checks against
// transforms it composes itself (Eigen, not hx::FrameTree):
//  - the scene places the effector at world_from_platform * platform_from_effector
//    (EffectorContact.effector_point), and sends its wrench in the platform's frame;
//  - the lookup places the hand at world_from_platform * platform_from_effector *
//    effector_from_palm (the frames equal forward kinematics there);
//  - the effector origin lands at the same world point in both;
//  - `hx frames --point` maps the same point from the topic;
//  - an estimate with a non-finite velocity is not used (fixed_hand_pose);
//  - without an effector pose for pose_timeout_ms the lookup falls back to
//    fixed_hand_pose; a restarted hx_frames with another tree is followed.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include "hx/cablePubSubTypes.h"
#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/glovePubSubTypes.h"
#include "hx/hand/forward_kinematics.h"
#include "hx/lookup/analytic_world.h"
#include "hx/lookupPubSubTypes.h"
#include "hx/scenePubSubTypes.h"
#include "support/child_process.h"

namespace hx::test {
namespace {

constexpr int kDomain = 116;
constexpr int kFingers = hand::kFingerCount;

Eigen::Isometry3d pose(double x, double y, double z, double roll_deg, double pitch_deg, double yaw_deg) {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() << x, y, z;
  return t;
}

std::string frames_yaml(const std::string& world_from_platform, const std::string& effector_from_palm) {
  return "transforms:\n"
         "  - {parent: world, child: platform_a, " + world_from_platform + "}\n"
         "  - {parent: effector_a, child: palm_right, " + effector_from_palm + "}\n";
}

class Lab {
 public:
  Lab()
      : participant_(ParticipantOptions{kDomain, "", "hx_loopback", "frames_test"}),
        state_out_(participant_, "hx/glove/right/state", "control_slow", "test_gateway"),
        effector_out_(participant_, "hx/cable/a/effector", "control_fast", "test_solver"),
        frames_in_(participant_, "hx/lookup/right/frames", "control_slow", &wakeup_),
        contact_in_(participant_, "hx/scene/a/effector_contact", "control_fast", &wakeup_),
        wrench_in_(participant_, "hx/cable/a/wrench_request", "control_fast", &wakeup_) {
    for (auto& finger : state_.fingers()) {
      finger.bend(0.3);
      finger.abduction(0.5);
    }
    state_.thumb_cmc_abduction(0.5);
    state_.thumb_cmc_flexion(0.5);
    effector_.status(hx::KINEMATICS_OK);
  }

  /// Glove states at 100 Hz and, with `platform_from_effector`, effector
  /// estimates beside them, for `seconds`; keeps the last of each answer.
  void run_for(double seconds, const Eigen::Isometry3d* platform_from_effector, double velocity_mps = 0.0) {
    got_frames = got_contact = got_wrench = false;
    const int64_t end = hx::monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
    while (hx::monotonic_ns() < end) {
      state_out_.write(state_);
      if (platform_from_effector) {
        hx::to_msg(*platform_from_effector, effector_.platform_from_effector());
        effector_.linear_velocity().x(velocity_mps);
        effector_out_.write(effector_);
      }
      wakeup_.wait_for(std::chrono::milliseconds(10));
      while (frames_in_.take_next(sample_frames_)) {
        frames = sample_frames_;
        got_frames = true;
      }
      while (contact_in_.take_next(sample_contact_)) {
        contact = sample_contact_;
        got_contact = true;
      }
      while (wrench_in_.take_next(sample_wrench_)) {
        wrench = sample_wrench_;
        got_wrench = true;
      }
    }
  }

  const hx::GloveState& state() const { return state_; }
  hx::CurveFrames frames;
  hx::EffectorContact contact;
  hx::WrenchRequest wrench;
  bool got_frames = false, got_contact = false, got_wrench = false;

 private:
  Participant participant_;
  Wakeup wakeup_;
  Writer<hx::GloveStatePubSubType> state_out_;
  Writer<hx::EffectorStatePubSubType> effector_out_;
  Reader<hx::CurveFramesPubSubType> frames_in_;
  Reader<hx::EffectorContactPubSubType> contact_in_;
  Reader<hx::WrenchRequestPubSubType> wrench_in_;
  hx::GloveState state_;
  hx::EffectorState effector_;
  hx::CurveFrames sample_frames_;
  hx::EffectorContact sample_contact_;
  hx::WrenchRequest sample_wrench_;
};

hand::GloveParameters glove_of(const hx::GloveState& state) {
  hand::GloveParameters glove;
  for (int f = 0; f < kFingers; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    glove.bend[fs] = state.fingers()[fs].bend();
    glove.abduction[fs] = state.fingers()[fs].abduction();
  }
  glove.abduction[0] = state.thumb_cmc_abduction();
  glove.thumb_cmc_flex = state.thumb_cmc_flexion();
  return glove;
}

/// The frames the lookup must publish with the hand at `world_from_palm`.
void expect_frames_at(const hx::CurveFrames& frames, const hand::HandModel& model, const hx::GloveState& state,
                      const Eigen::Isometry3d& world_from_palm, const char* what) {
  const hand::GloveParameters glove = glove_of(state);
  hand::HandData data(model);
  hand::forward_kinematics(model, world_from_palm, glove, data);
  for (int f = 0; f < kFingers; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const Eigen::Isometry3d got = hx::to_isometry(frames.world_from_curve()[fs]);
    EXPECT_LT((got.translation() - data.world_from_curve[fs].translation()).norm(), 1e-9)
        << what << " " << hand::finger_name(f);
    EXPECT_LT((got.linear() - data.world_from_curve[fs].linear()).cwiseAbs().maxCoeff(), 1e-9)
        << what << " " << hand::finger_name(f);
    EXPECT_LT((hx::to_eigen(frames.fingertip_world()[fs]) - data.fingertip_world[fs]).norm(), 1e-9)
        << what << " " << hand::finger_name(f);
  }
}

/// world_from_palm recovered from the lookup's frames: each curve frame is
/// world_from_palm * palm_from_curve, palm_from_curve from the hand at identity.
Eigen::Isometry3d palm_in_world_from_frames(const hx::CurveFrames& frames, const hand::HandModel& model,
                                            const hx::GloveState& state) {
  const hand::GloveParameters glove = glove_of(state);
  hand::HandData data(model);
  hand::forward_kinematics(model, Eigen::Isometry3d::Identity(), glove, data);
  return hx::to_isometry(frames.world_from_curve()[1]) * data.world_from_curve[1].inverse(Eigen::Isometry);
}

TEST(Frames, APlatformPointLandsAtTheSameWorldPointInTheSceneAndTheLookup) {
  const std::string dir = scratch_dir("frames");
  const std::string frames_file = dir + "/frames.yaml";
  // A platform rotated and raised above the small scene's book, a tilted mount.
  const Eigen::Isometry3d world_from_platform = pose(0.02, -0.03, 0.25, 4, -6, 30);
  const Eigen::Isometry3d effector_from_palm = pose(0.01, 0.015, -0.02, 5, 0, -15);
  std::ofstream(frames_file) << frames_yaml("position: [0.02, -0.03, 0.25], rpy_deg: [4, -6, 30]",
                                            "position: [0.01, 0.015, -0.02], rpy_deg: [5, 0, -15]");
  auto frames_node =
      std::make_unique<ChildProcess>("hx_frames", std::vector<std::string>{"--config", frames_file, "--log-level", "warn"},
                                     kDomain, dir + "/frames.log");
  ChildProcess scene("hx_scene_service",
                     {"--scene", source_dir() + "/config/scenes/small.yaml", "--log-level", "warn"}, kDomain,
                     dir + "/scene.log");
  ChildProcess lookup("hx_lookup_service", {"--log-level", "warn"}, kDomain, dir + "/lookup.log");
  const hand::HandModel model = hand::load_hand_model_file(source_dir() + "/config/hand/right.yaml");
  Lab lab;

  // The effector 0.19 m below the platform's centre, turned: 0.06 m above the
  // book in the world, out of contact.
  const Eigen::Isometry3d platform_from_effector = pose(0.01, 0.02, -0.19, -3, 8, -25);
  const Eigen::Isometry3d world_from_effector = world_from_platform * platform_from_effector;
  lab.run_for(4.0, &platform_from_effector);  // discovery, the scene's load
  lab.run_for(1.0, &platform_from_effector);
  ASSERT_TRUE(lab.got_frames) << read_file(dir + "/lookup.log");
  ASSERT_TRUE(lab.got_contact) << read_file(dir + "/scene.log");

  // The scene: the effector where the test put it, in the world.
  const Eigen::Vector3d scene_point = hx::to_eigen(lab.contact.effector_point());
  EXPECT_LT((scene_point - world_from_effector.translation()).norm(), 1e-9)
      << "scene " << scene_point.transpose() << ", expected " << world_from_effector.translation().transpose();
  EXPECT_FALSE(lab.contact.in_contact());
  // The lookup: the hand on the mount, and the same world point for the effector origin.
  expect_frames_at(lab.frames, model, lab.state(), world_from_effector * effector_from_palm, "on the platform");
  const Eigen::Isometry3d lookup_effector =
      palm_in_world_from_frames(lab.frames, model, lab.state()) * effector_from_palm.inverse(Eigen::Isometry);
  EXPECT_LT((lookup_effector.translation() - scene_point).norm(), 1e-9)
      << "lookup " << lookup_effector.translation().transpose() << ", scene " << scene_point.transpose();

  // The CLI reads the same tree from the topic: the effector origin in the world.
  {
    const Eigen::Vector3d e = platform_from_effector.translation();
    int code = -1;
    const std::string out = run_capture("HX_DOMAIN=" + std::to_string(kDomain) + " " + binary_dir() +
                                            "/hx frames --json --from platform_a --to world --point " +
                                            std::to_string(e.x()) + " " + std::to_string(e.y()) + " " +
                                            std::to_string(e.z()),
                                        &code);
    EXPECT_EQ(code, 0) << out;
    const auto at = out.find("\"point\":[");
    ASSERT_NE(at, std::string::npos) << out;
    Eigen::Vector3d cli;
    ASSERT_EQ(std::sscanf(out.c_str() + at + 9, "%lf,%lf,%lf", &cli.x(), &cli.y(), &cli.z()), 3) << out;
    EXPECT_LT((cli - scene_point).norm(), 1e-6) << out;  // std::to_string gives 6 decimals
  }

  // Pressed 1 cm into the book (its top at z = 0; the effector sphere 0.04 m):
  // the world force is up, the request carries it in the platform's frame.
  for (int step = 1; step <= 30; ++step) {
    Eigen::Isometry3d down = world_from_effector;
    down.translation().z() = 0.06 - 0.03 * step / 30.0;
    const Eigen::Isometry3d p_from_e = world_from_platform.inverse(Eigen::Isometry) * down;
    lab.run_for(0.02, &p_from_e);
  }
  Eigen::Isometry3d pressed = world_from_effector;
  pressed.translation().z() = 0.03;
  const Eigen::Isometry3d pressed_in_platform = world_from_platform.inverse(Eigen::Isometry) * pressed;
  lab.run_for(0.5, &pressed_in_platform);
  ASSERT_TRUE(lab.got_wrench);
  EXPECT_TRUE(lab.contact.in_contact());
  const Eigen::Vector3d force_platform = hx::to_eigen(lab.wrench.force_n());
  ASSERT_GT(force_platform.norm(), 1.0);
  const Eigen::Vector3d up_in_platform = world_from_platform.linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(force_platform.normalized().dot(up_in_platform), 0.999)
      << "force in the platform's frame " << force_platform.transpose() << ", world up there "
      << up_in_platform.transpose();

  // An estimate with a non-finite velocity (carried forward by the 17 ms
  // prediction) places nothing: after pose_timeout_ms, fixed_hand_pose.
  const Eigen::Isometry3d fixed =
      lookup::load_pose(load_config(source_dir() + "/config/glove/lookup.yaml").child("fixed_hand_pose"));
  lab.run_for(1.0, &platform_from_effector, std::numeric_limits<double>::quiet_NaN());
  expect_frames_at(lab.frames, model, lab.state(), fixed, "fixed_hand_pose with a NaN velocity");
  lab.run_for(0.5, &platform_from_effector);
  expect_frames_at(lab.frames, model, lab.state(), world_from_effector * effector_from_palm, "a good estimate again");

  // No effector: after pose_timeout_ms (200 ms) the config's fixed_hand_pose.
  lab.run_for(1.0, nullptr);
  expect_frames_at(lab.frames, model, lab.state(), fixed, "fixed_hand_pose after the effector stopped");

  // Another tree, from a restarted owner: both follow.
  frames_node->signal(SIGTERM);
  EXPECT_EQ(frames_node->wait(std::chrono::seconds(5)), 0);
  const Eigen::Isometry3d moved_platform = pose(-0.05, 0.04, 0.3, 0, 0, -90);
  std::ofstream(frames_file) << frames_yaml("position: [-0.05, 0.04, 0.3], rpy_deg: [0, 0, -90]",
                                            "position: [0.01, 0.015, -0.02], rpy_deg: [5, 0, -15]");
  frames_node =
      std::make_unique<ChildProcess>("hx_frames", std::vector<std::string>{"--config", frames_file, "--log-level", "warn"},
                                     kDomain, dir + "/frames2.log");
  lab.run_for(2.0, &platform_from_effector);
  lab.run_for(0.5, &platform_from_effector);
  const Eigen::Isometry3d moved_effector = moved_platform * platform_from_effector;
  EXPECT_LT((hx::to_eigen(lab.contact.effector_point()) - moved_effector.translation()).norm(), 1e-9);
  expect_frames_at(lab.frames, model, lab.state(), moved_effector * effector_from_palm, "after the new tree");

  for (ChildProcess* p : {&lookup, &scene, frames_node.get()}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(std::chrono::seconds(10)), 0);
  }
}

// A tree that is not one, and a file with a bad value: named at start-up.
TEST(Frames, ABadFileIsNamedWithItsLineAndTheOwnerExits) {
  const std::string dir = scratch_dir("frames_bad");
  const std::string cycle = dir + "/cycle.yaml";
  std::ofstream(cycle) << "transforms:\n"
                          "  - {parent: world, child: platform, position: [0, 0, 0.25]}\n"
                          "  - {parent: platform, child: world, position: [0, 0, 0]}\n";
  int code = 0;
  std::string out = run_capture(binary_dir() + "/hx_frames --config " + cycle + " 2>&1", &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("cycle.yaml:3"), std::string::npos) << out;
  EXPECT_NE(out.find("platform_from_world: closes a cycle"), std::string::npos) << out;
  const std::string nan = dir + "/nan.yaml";
  std::ofstream(nan) << "transforms:\n"
                        "  - parent: world\n"
                        "    child: platform\n"
                        "    position: [0, .nan, 0.25]\n";
  out = run_capture(binary_dir() + "/hx_frames --config " + nan + " 2>&1", &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("nan.yaml:4"), std::string::npos) << out;
  EXPECT_NE(out.find("expected a finite number"), std::string::npos) << out;
}

}  // namespace
}  // namespace hx::test
