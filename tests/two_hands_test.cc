// Two hands, one book (issue 23, point 5): config/deploy/two_hands.yaml under
// hx launch, recorded: a right and a left simulated glove (the left one's
// hand model mirrored) close on the paper-scale book in one scene service,
// in intersection mode. Checked from the test's own readers of each glove's
// state, frames and hits:
//  - every fingertip of both hands rests on the book: the fingertip at the
//    bend the glove reports (the forward model, through the frame's curve)
//    within 0.5 mm of the scene's hit point on that finger's curve;
//  - no cross-talk: each gateway takes its own lookup's commands and none
//    answering the other glove's states, nobody sees a second writer;
//  - both hands in the one recording.
// DDS domain 129.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <thread>

#include "hx/core/clock.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/hand/forward_kinematics.h"
#include "hx/hand/hand_model.h"
#include "hx/recorder/mcap_reader.h"
#include "support/child_process.h"
#include "support/status_values.h"

namespace hx::test {
namespace {

constexpr int kDomain = 129;
constexpr int kFingers = hand::kFingerCount;

/// One glove's newest state, the frames placed for it and the hits answering them.
class GloveWatch {
 public:
  GloveWatch(Participant& p, const std::string& glove, Wakeup& wakeup)
      : states_(p, topics::kGloveState.of({glove, "a"}), "control_slow", &wakeup),
        frames_(p, topics::kCurveFrames.of({glove, "a"}), "control_slow", &wakeup),
        hits_(p, topics::kCurveHits.of({glove, "a"}), "control_slow", &wakeup) {}
  void take() {
    while (states_.take_next(state_)) state = state_;
    while (frames_.take_next(frame_)) frames[frame_.header().seq()] = frame_;
    while (hits_.take_next(hit_)) hits[hit_.frame_seq()] = hit_;
  }
  hx::GloveState state;
  std::map<uint64_t, hx::CurveFrames> frames;
  std::map<uint64_t, hx::CurveHits> hits;

 private:
  Reader<hx::GloveStatePubSubType> states_;
  Reader<hx::CurveFramesPubSubType> frames_;
  Reader<hx::CurveHitsPubSubType> hits_;
  hx::GloveState state_;
  hx::CurveFrames frame_;
  hx::CurveHits hit_;
};

/// The distance of each fingertip (at the state's bend, on the newest
/// answered frame's curve) to that finger's hit point; NaN for a finger
/// without a hit.
std::array<double, kFingers> tip_to_surface_m(const GloveWatch& w, const hand::HandModel& model) {
  std::array<double, kFingers> out;
  out.fill(std::nan(""));
  for (auto it = w.hits.rbegin(); it != w.hits.rend(); ++it) {
    const auto frame = w.frames.find(it->first);
    if (frame == w.frames.end()) continue;
    for (int f = 0; f < kFingers; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      const hx::CurveHit& hit = it->second.fingers()[fs];
      if (!hit.hit()) continue;
      const Eigen::Isometry3d world_from_curve = hx::to_isometry(frame->second.world_from_curve()[fs]);
      const Eigen::Vector3d tip = world_from_curve * hand::fingertip_in_curve_frame(model, f, w.state.fingers()[fs].bend());
      out[fs] = (tip - hx::to_eigen(hit.point())).norm();
    }
    break;
  }
  return out;
}

TEST(TwoHands, BothHandsRestOnTheBookInOneSceneWithoutCrossTalkAndOneRecording) {
  const std::string dir = scratch_dir("two_hands");
  std::filesystem::remove_all(dir + "/recordings");
  ChildProcess launch("hx",
                      {"launch", source_dir() + "/config/deploy/two_hands.yaml", "--duration", "16", "--record",
                       dir + "/recordings"},
                      kDomain, dir + "/launch.log");
  Participant participant(ParticipantOptions{kDomain, "", "hx_loopback", "two_hands_test"});
  Wakeup wakeup;
  GloveWatch right(participant, "right", wakeup), left(participant, "left", wakeup);
  Reader<hx::ComponentStatusPubSubType> status_in(participant, std::string(topics::kStatus.name),
                                                  std::string(topics::kStatus.qos_profile), &wakeup);
  LatestStatus status;
  hx::ComponentStatus s;
  // The scene loads (~2 s), the gateways start 3 s later and the wearers close the hands.
  const int64_t end = monotonic_ns() + 13'000'000'000;
  while (monotonic_ns() < end) {
    wakeup.wait_for(std::chrono::milliseconds(5));
    right.take();
    left.take();
    while (status_in.take_next(s)) status[s.name().to_string()] = s;
  }
  const hand::HandModel right_hand = hand::load_hand_model_file(source_dir() + "/config/hand/right.yaml");
  const hand::HandModel left_hand = hand::mirrored(right_hand);
  const auto right_gap = tip_to_surface_m(right, right_hand);
  const auto left_gap = tip_to_surface_m(left, left_hand);
  for (int f = 0; f < kFingers; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    std::printf("[two_hands] finger %d: right %.4f mm, left %.4f mm from the book\n", f, right_gap[fs] * 1e3,
                left_gap[fs] * 1e3);
    EXPECT_LE(right_gap[fs], 0.5e-3) << "right finger " << f << "\n" << read_file(dir + "/launch.log");
    EXPECT_LE(left_gap[fs], 0.5e-3) << "left finger " << f;
  }
  // Each gateway takes its own lookup's commands only; nobody sees a second writer.
  for (const char* gateway : {"dexmo_gateway", "dexmo_gateway_left"}) {
    EXPECT_GT(status_value(status, gateway, "commands_accepted"), 50.0) << gateway;
    EXPECT_EQ(status_value(status, gateway, "commands_for_another_device"), 0.0) << gateway;
  }
  for (const char* node : {"dexmo_gateway", "dexmo_gateway_left", "lookup_service", "lookup_service_left"})
    EXPECT_EQ(status_value(status, node, "second_writer_samples"), 0.0) << node;
  EXPECT_EQ(launch.wait(std::chrono::seconds(20)), 0) << read_file(dir + "/launch.log");
  // Both hands in the one recording.
  std::string recording;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/recordings"))
    if (e.path().extension() == ".mcap") recording = e.path().string();
  ASSERT_FALSE(recording.empty()) << read_file(dir + "/launch.log");
  recorder::McapReader reader = recorder::McapReader::openFile(recording);
  std::map<std::string, uint64_t> messages;
  for (const auto& c : reader.summary().channels) messages[c.topic] += c.message_count;
  for (const char* topic : {"hx/glove/right/state", "hx/glove/left/state", "hx/glove/right/command",
                            "hx/glove/left/command", "hx/scene/right/curve_hits", "hx/scene/left/curve_hits"})
    EXPECT_GT(messages[topic], 50u) << topic << " in " << recording;
}

}  // namespace
}  // namespace hx::test
