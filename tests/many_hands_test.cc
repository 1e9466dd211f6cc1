// One world for every hand (issue 23, point 3), between real processes,
// domain 121: one hx_scene_service (small scene) serves two gloves, each
// with its own hx_dexmo_gateway (sim glove) and hx_lookup_service
// (--glove right / --glove left). The right hand is held over the book, the
// left 1.5 m above everything (its own lookup file), so their answers
// differ in what they find as well as in what they echo. Checked, with no
// time bound:
//  - each glove's hits arrive on its own topic only and answer its own
//    frames: (frame_seq, frame_stamp_ns) of every hit names a frame the
//    test saw on that glove's hx/lookup/NAME/frames, never one of the other
//    glove's (both lookups number their frames from 1, so a seq alone would
//    not tell them apart);
//  - the right hand's curves meet the book, the left's meet nothing;
//  - the scene counts each glove's answers apart in hx status
//    (frames_answered for the default glove, frames_answered_left for the
//    other), and no component sees a second writer anywhere.
// And one scene serving two platforms (the test plays both solvers): each
// contact report and wrench answers its own platform's effector, one
// pressed into the book, the other above it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "hx/cablePubSubTypes.h"
#include "hx/core/clock.h"
#include "hx/core/msg_eigen.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "hx/lookupPubSubTypes.h"
#include "hx/scenePubSubTypes.h"
#include "support/child_process.h"
#include "support/status_values.h"

namespace hx::test {
namespace {

constexpr int kDomain = 121;

/// What the test saw of one glove: its lookup's frames, by seq (their
/// stamps), and the scene's hits on its topic.
struct GloveTraffic {
  std::map<uint64_t, int64_t> frame_stamp_by_seq;
  std::vector<hx::CurveHits> hits;
};

class TwoGloves {
 public:
  TwoGloves()
      : participant_(ParticipantOptions{kDomain, "", "hx_loopback", "many_hands_test"}),
        right_frames_(participant_, "hx/lookup/right/frames", "control_slow", &wakeup_),
        left_frames_(participant_, "hx/lookup/left/frames", "control_slow", &wakeup_),
        right_hits_(participant_, "hx/scene/right/curve_hits", "control_slow", &wakeup_),
        left_hits_(participant_, "hx/scene/left/curve_hits", "control_slow", &wakeup_),
        status_in_(participant_, std::string(topics::kStatus.name), std::string(topics::kStatus.qos_profile)) {}

  /// Records until both gloves have `hits` answers, or `give_up_s` passes
  /// (a bound on waiting, not a check: the counts are checked after).
  void record(std::size_t hits, double give_up_s) {
    const int64_t end = hx::monotonic_ns() + static_cast<int64_t>(give_up_s * 1e9);
    while (hx::monotonic_ns() < end && (right.hits.size() < hits || left.hits.size() < hits)) {
      wakeup_.wait_for(std::chrono::milliseconds(5));
      take_all();
    }
  }
  void take_all() {
    while (right_frames_.take_next(frames_)) right.frame_stamp_by_seq[frames_.header().seq()] = frames_.header().stamp_ns();
    while (left_frames_.take_next(frames_)) left.frame_stamp_by_seq[frames_.header().seq()] = frames_.header().stamp_ns();
    while (right_hits_.take_next(hits_)) right.hits.push_back(hits_);
    while (left_hits_.take_next(hits_)) left.hits.push_back(hits_);
    while (status_in_.take_next(status_)) status[status_.name().to_string()] = status_;
  }
  double status_value(const std::string& node, const std::string& name) const {
    return hx::test::status_value(status, node, name);
  }

  GloveTraffic right, left;
  LatestStatus status;

 private:
  Participant participant_;
  Wakeup wakeup_;
  Reader<hx::CurveFramesPubSubType> right_frames_, left_frames_;
  Reader<hx::CurveHitsPubSubType> right_hits_, left_hits_;
  Reader<hx::ComponentStatusPubSubType> status_in_;
  hx::CurveFrames frames_;
  hx::CurveHits hits_;
  hx::ComponentStatus status_;
};

/// config/glove/lookup.yaml with the hand held at `position` (its hand
/// model named by an absolute path), written to `path`.
void write_lookup_config(const std::string& path, const std::string& position) {
  std::ifstream in(source_dir() + "/config/glove/lookup.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex("hand_model: \\.\\./hand/right\\.yaml"),
                            "hand_model: " + source_dir() + "/config/hand/right.yaml");
  text = std::regex_replace(text, std::regex("position: \\[0\\.0, 0\\.0, 0\\.15\\]"), "position: " + position);
  std::ofstream(path) << text;
}

/// How many of `glove`'s hits answer one of its own frames (its seq and
/// stamp), and how many one of `other`'s.
std::pair<std::size_t, std::size_t> answered_frames(const GloveTraffic& glove, const GloveTraffic& other) {
  std::size_t own = 0, others = 0;
  for (const hx::CurveHits& h : glove.hits) {
    const auto mine = glove.frame_stamp_by_seq.find(h.frame_seq());
    if (mine != glove.frame_stamp_by_seq.end() && mine->second == h.frame_stamp_ns()) ++own;
    const auto theirs = other.frame_stamp_by_seq.find(h.frame_seq());
    if (theirs != other.frame_stamp_by_seq.end() && theirs->second == h.frame_stamp_ns()) ++others;
  }
  return {own, others};
}

std::size_t answers_with_a_hit(const GloveTraffic& glove) {
  std::size_t n = 0;
  for (const hx::CurveHits& h : glove.hits)
    for (const hx::CurveHit& f : h.fingers())
      if (f.hit()) {
        ++n;
        break;
      }
  return n;
}

// Two gloves in one scene: each is answered on its own topic, for its own frames.
TEST(ManyHands, EachGloveIsAnsweredOnItsOwnTopicForItsOwnFrames) {
  const std::string dir = scratch_dir("many_hands");
  const std::string right_config = dir + "/lookup_right.yaml", left_config = dir + "/lookup_left.yaml";
  write_lookup_config(right_config, "[0.0, 0.0, 0.06]");  // the fingers' curves reach the book (top at z = 0)
  write_lookup_config(left_config, "[0.0, 0.0, 1.5]");    // nothing within reach
  ChildProcess scene("hx_scene_service",
                     {"--scene", source_dir() + "/config/scenes/small.yaml", "--gloves", "right,left", "--log-level",
                      "warn"},
                     kDomain, dir + "/scene.log");
  ChildProcess right_lookup("hx_lookup_service", {"--glove", "right", "--config", right_config, "--log-level", "warn"},
                            kDomain, dir + "/lookup_right.log");
  ChildProcess left_lookup("hx_lookup_service", {"--glove", "left", "--config", left_config, "--log-level", "warn"},
                           kDomain, dir + "/lookup_left.log");
  ChildProcess right_glove("hx_dexmo_gateway", {"--glove", "right", "--log-level", "warn"}, kDomain,
                           dir + "/gateway_right.log");
  ChildProcess left_glove("hx_dexmo_gateway", {"--glove", "left", "--log-level", "warn"}, kDomain,
                          dir + "/gateway_left.log");
  TwoGloves lab;
  constexpr std::size_t kAnswers = 150;  // 1.5 s of each lookup's 100 Hz (a frame per glove state)
  lab.record(kAnswers, 60.0);            // the scene's load, discovery, then the answers
  const std::string logs = read_file(dir + "/scene.log") + read_file(dir + "/lookup_left.log");
  ASSERT_GE(lab.right.hits.size(), kAnswers) << logs;
  ASSERT_GE(lab.left.hits.size(), kAnswers) << logs;
  lab.record(SIZE_MAX, 2.5);  // two more status periods: the figures of the answers above

  // Every hit answers a frame of its own glove, none one of the other's.
  // (A frame the test's reader lost cannot be matched: best effort allows
  // a few; the hits and frames come from different writers.)
  for (const auto& [name, glove, other] : {std::tuple{"right", &lab.right, &lab.left},
                                           std::tuple{"left", &lab.left, &lab.right}}) {
    const auto [own, others] = answered_frames(*glove, *other);
    EXPECT_GE(static_cast<double>(own), 0.95 * static_cast<double>(glove->hits.size()))
        << name << ": " << own << " of " << glove->hits.size() << " hits answer one of its frames";
    EXPECT_EQ(others, 0u) << name << ": hits answering the other glove's frames";
    for (const hx::CurveHits& h : glove->hits) EXPECT_EQ(h.header().source().to_string(), "scene_service");
  }
  // The right hand over the book finds it; the left, 1.5 m up, finds nothing.
  EXPECT_GT(answers_with_a_hit(lab.right), 0u);
  EXPECT_EQ(answers_with_a_hit(lab.left), 0u);

  // The scene counts each glove apart, and no topic has a second writer.
  EXPECT_GT(lab.status_value("scene_service", "frames_answered"), 0.0) << logs;
  EXPECT_GT(lab.status_value("scene_service", "frames_answered_left"), 0.0) << logs;
  EXPECT_GT(lab.status_value("scene_service", "curve_query_p50_us"), 0.0) << logs;
  for (const std::string node : {"scene_service", "lookup_service", "lookup_service_left"}) {
    ASSERT_TRUE(lab.status.count(node)) << node;
    EXPECT_EQ(lab.status[node].last_error().to_string(), "") << node;
    const double second = lab.status_value(node, "second_writer_samples");
    EXPECT_TRUE(std::isnan(second) || second == 0.0) << node << ": " << second;
  }

  for (ChildProcess* p : {&left_glove, &right_glove, &left_lookup, &right_lookup, &scene}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(std::chrono::seconds(10)), 0);
  }
}

/// Plays two tension solvers (effector estimates of platforms a and b) and
/// keeps what the scene answers on each platform's topics.
class TwoPlatforms {
 public:
  TwoPlatforms()
      : participant_(ParticipantOptions{kDomain, "", "hx_loopback", "many_hands_test"}),
        a_out_(participant_, "hx/cable/a/effector", "control_fast", "solver_a"),
        b_out_(participant_, "hx/cable/b/effector", "control_fast", "solver_b"),
        a_contact_(participant_, "hx/scene/a/effector_contact", "control_fast", &wakeup_),
        b_contact_(participant_, "hx/scene/b/effector_contact", "control_fast", &wakeup_),
        a_wrench_(participant_, "hx/cable/a/wrench_request", "control_fast", &wakeup_),
        b_wrench_(participant_, "hx/cable/b/wrench_request", "control_fast", &wakeup_) {
    a_.status(hx::KINEMATICS_OK);
    b_.status(hx::KINEMATICS_OK);
  }
  /// Estimates of both at 500 Hz for `seconds`, a's effector at `a_z` (m,
  /// below its platform's centre) and b's at `b_z`; keeps every answer.
  void run_for(double seconds, double a_z, double b_z) {
    const int64_t end = hx::monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
    while (hx::monotonic_ns() < end) {
      send(a_out_, a_, a_z);
      send(b_out_, b_, b_z);
      wakeup_.wait_for(std::chrono::milliseconds(2));
      while (a_contact_.take_next(contact_)) a_contacts.push_back(contact_);
      while (b_contact_.take_next(contact_)) b_contacts.push_back(contact_);
      while (a_wrench_.take_next(wrench_)) a_wrenches.push_back(wrench_);
      while (b_wrench_.take_next(wrench_)) b_wrenches.push_back(wrench_);
    }
  }
  static constexpr double kAX = 0.06, kBX = -0.06;  // each platform's centre, x in the world (frames.yaml)
  std::vector<hx::EffectorContact> a_contacts, b_contacts;
  std::vector<hx::WrenchRequest> a_wrenches, b_wrenches;

 private:
  static void send(Writer<hx::EffectorStatePubSubType>& out, hx::EffectorState& e, double z) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() << 0.0, 0.0, z;
    hx::to_msg(pose, e.platform_from_effector());
    out.write(e);
  }
  Participant participant_;
  Wakeup wakeup_;
  Writer<hx::EffectorStatePubSubType> a_out_, b_out_;
  Reader<hx::EffectorContactPubSubType> a_contact_, b_contact_;
  Reader<hx::WrenchRequestPubSubType> a_wrench_, b_wrench_;
  hx::EffectorState a_, b_;
  hx::EffectorContact contact_;
  hx::WrenchRequest wrench_;
};

// Two platforms in one scene: each placed by its own frame, each answered on its own topics.
TEST(ManyHands, EachPlatformIsAnsweredOnItsOwnTopics) {
  const std::string dir = scratch_dir("many_platforms");
  // Both platforms 0.25 m above the book (its top at z = 0), 0.12 m apart in x.
  std::ofstream(dir + "/frames.yaml") << "transforms:\n"
                                         "  - {parent: world, child: platform_a, position: [0.06, 0, 0.25]}\n"
                                         "  - {parent: world, child: platform_b, position: [-0.06, 0, 0.25]}\n";
  ChildProcess frames("hx_frames", {"--config", dir + "/frames.yaml", "--log-level", "warn"}, kDomain,
                      dir + "/frames.log");
  ChildProcess scene("hx_scene_service",
                     {"--scene", source_dir() + "/config/scenes/small.yaml", "--platforms", "a,b", "--log-level",
                      "warn"},
                     kDomain, dir + "/scene.log");
  TwoPlatforms lab;
  lab.run_for(4.0, -0.19, -0.19);  // the scene's load, discovery: both 0.02 m above the book (sphere 0.04 m)
  ASSERT_FALSE(lab.a_contacts.empty()) << read_file(dir + "/scene.log");
  ASSERT_FALSE(lab.b_contacts.empty()) << read_file(dir + "/scene.log");
  // a presses 1 cm into the book, step by step (the god object follows from
  // outside); b stays above it.
  for (int step = 1; step <= 30; ++step) lab.run_for(0.02, -0.19 - 0.03 * step / 30.0, -0.19);
  lab.a_contacts.clear(), lab.b_contacts.clear(), lab.a_wrenches.clear(), lab.b_wrenches.clear();
  lab.run_for(1.0, -0.22, -0.19);
  ASSERT_FALSE(lab.a_wrenches.empty());
  ASSERT_FALSE(lab.b_wrenches.empty());
  ASSERT_FALSE(lab.a_contacts.empty());
  ASSERT_FALSE(lab.b_contacts.empty());
  // Each contact report places its own platform's effector, by its own
  // platform's frame; a is in contact, b is not.
  for (const hx::EffectorContact& c : lab.a_contacts) {
    EXPECT_NEAR(c.effector_point().x(), TwoPlatforms::kAX, 1e-9);
    EXPECT_TRUE(c.in_contact());
  }
  for (const hx::EffectorContact& c : lab.b_contacts) {
    EXPECT_NEAR(c.effector_point().x(), TwoPlatforms::kBX, 1e-9);
    EXPECT_FALSE(c.in_contact());
  }
  // a's god object pushes up out of the book; b, in free space, gets no force.
  for (const hx::WrenchRequest& w : lab.a_wrenches) EXPECT_GT(w.force_n().z(), 1.0);
  for (const hx::WrenchRequest& w : lab.b_wrenches) EXPECT_EQ(hx::to_eigen(w.force_n()).norm(), 0.0);

  for (ChildProcess* p : {&scene, &frames}) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(std::chrono::seconds(10)), 0);
  }
}

// A bad device list ends the scene service before it loads anything, naming the option and the value.
TEST(ManyHands, ABadDeviceListIsNamed) {
  int code = 0;
  std::string out = run_capture(binary_dir() + "/hx_scene_service --gloves right,Right 2>&1", &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("--gloves: 'Right' in 'right,Right'"), std::string::npos) << out;
  out = run_capture(binary_dir() + "/hx_scene_service --platforms a,b,a 2>&1", &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("--platforms: 'a' is named twice in 'a,b,a'"), std::string::npos) << out;
}

}  // namespace
}  // namespace hx::test
