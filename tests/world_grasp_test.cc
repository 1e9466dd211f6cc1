// The grasp and lift of issue 27 between real processes: the lab of
// config/deploy/grasp_lift.yaml under hx launch (hx_frames, hx_world with
// the seed 001 cylinder on the table, the scene service answering the
// glove's curves against it, the demo environment coupling the held object
// to the platform's hand, the tension solver, the lookup service, the
// simulated cable gateway and the simulated glove, one simulated person):
// the hand moves in beside the cylinder, the wearer closes the fingers, the
// hand lifts it 8 cm, holds it, and the wearer opens the hand.
//  - the glove holds the cylinder (hx/lookup/right/grasp: the thumb and
//    other fingers at their stops on object 0) from the close to the open;
//  - held still, the platform renders its weight: the simulated hand feels
//    m g downward (within 5 %), and the cylinder hangs 8 cm up;
//  - while the hand lifts it, every finger at its stop on the cylinder is
//    at the cylinder's surface (its fingertip, where the lookup placed it,
//    against the cylinder at the pose hx_world published for that moment):
//    within 1 mm;
//  - when the hand opens it falls back onto the table and comes to rest there.
// Domain 179. Figures as [world grasp ...] lines; the streams in its scratch dir.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "support/child_process.h"
#include "support/deep_reader.h"

namespace hx::test {
namespace {

constexpr int kDomain = 179;
constexpr double kMass = 0.2, kG = 9.81, kRadius = 0.06, kHalfHeight = 0.05;
constexpr double kTableTop = 0.05;

Eigen::Vector3d vec(const hx::Vector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
Eigen::Isometry3d pose(const hx::Pose& p) {
  const hx::Quaternion& q = p.orientation();
  return Eigen::Translation3d(vec(p.position())) * Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}

/// The distance of `point` from the cylinder's surface (negative inside).
double surface_distance(const Eigen::Isometry3d& world_from_cylinder, const Eigen::Vector3d& point) {
  const Eigen::Vector3d q = world_from_cylinder.inverse() * point;
  const double radial = q.head<2>().norm() - kRadius, axial = std::abs(q.z()) - kHalfHeight;
  if (radial <= 0.0 && axial <= 0.0) return std::max(radial, axial);
  return Eigen::Vector2d(std::max(radial, 0.0), std::max(axial, 0.0)).norm();
}

/// Every sample of the topics the test judges by (deep readers).
class GraspRecorder {
 public:
  GraspRecorder()
      : participant_(ParticipantOptions{kDomain, "", "hx_loopback", "world_grasp_test"}),
        truth_(participant_, "hx/cable/a/sim_truth", &wakeup_),
        world_(participant_, std::string(topics::kWorldObjects.name), &wakeup_),
        frames_(participant_, "hx/lookup/right/frames", &wakeup_, "control_slow"),
        grasps_(participant_, "hx/lookup/right/grasp", &wakeup_, "control_slow"),
        states_(participant_, "hx/glove/right/state", &wakeup_, "control_slow") {
    truths.reserve(16384);
    worlds.reserve(16384);
  }
  /// Records until the gateway's simulation reaches `sim_time_s` (at most `timeout_s`).
  bool record_until_sim_time(double sim_time_s, double timeout_s) {
    const int64_t until = monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9);
    while (monotonic_ns() < until) {
      wakeup_.wait_for(std::chrono::milliseconds(2));
      truth_.drain();
      world_.drain();
      frames_.drain();
      grasps_.drain();
      states_.drain();
      if (!truths.empty() && truths.back().sim_time_s() >= sim_time_s) return true;
    }
    return false;
  }
  /// The sim time at a sample's stamp (CLOCK_REALTIME), from the sim truths around it.
  double sim_time_at(int64_t stamp_ns) const {
    const auto after = std::lower_bound(truths.begin(), truths.end(), stamp_ns, [](const hx::CableSimTruth& t, int64_t s) {
      return t.header().stamp_ns() < s;
    });
    if (after == truths.end()) return truths.empty() ? 0.0 : truths.back().sim_time_s();
    return after->sim_time_s();
  }
  /// The world state published nearest to `stamp_ns`.
  const hx::WorldObjects* world_at(int64_t stamp_ns) const {
    const auto after = std::lower_bound(worlds.begin(), worlds.end(), stamp_ns, [](const hx::WorldObjects& w, int64_t s) {
      return w.header().stamp_ns() < s;
    });
    if (after == worlds.end()) return worlds.empty() ? nullptr : &worlds.back();
    if (after != worlds.begin() &&
        stamp_ns - (after - 1)->header().stamp_ns() < after->header().stamp_ns() - stamp_ns)
      return &*(after - 1);
    return &*after;
  }

 private:
  Participant participant_;
  Wakeup wakeup_;
  Recorded<hx::CableSimTruthPubSubType> truth_;
  Recorded<hx::WorldObjectsPubSubType> world_;
  Recorded<hx::CurveFramesPubSubType> frames_;
  Recorded<hx::GloveGraspPubSubType> grasps_;
  Recorded<hx::GloveStatePubSubType> states_;

 public:
  std::vector<hx::CableSimTruth>& truths = truth_.all;
  std::vector<hx::WorldObjects>& worlds = world_.all;
  std::vector<hx::CurveFrames>& frames = frames_.all;
  std::vector<hx::GloveGrasp>& grasps = grasps_.all;
  std::vector<hx::GloveState>& states = states_.all;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(WorldGrasp, TheGloveOnThePlatformLiftsTheCylinderFeelsItsWeightAndLetsItFall) {
  const std::string dir = scratch_dir("world_grasp");
  GraspRecorder recorder;  // before the lab: every sample it publishes
  ChildProcess lab("hx", {"launch", source_dir() + "/config/deploy/grasp_lift.yaml", "--status-every", "0"}, kDomain,
                   dir + "/launch.log");
  // config/cable/trajectories/grasp_lift.yaml: in at 2.0-2.6 s, lift 4.1-5.1 s;
  // the wearer opens about 6.6 s; the cylinder has fallen by 7.2 s.
  const bool reached = recorder.record_until_sim_time(8.0, 40.0);
  EXPECT_TRUE(lab.running());
  lab.signal(SIGTERM);
  EXPECT_EQ(lab.wait(std::chrono::seconds(10)), 0);
  const auto logs = [&] { return read_file(dir + "/launch.log"); };
  ASSERT_TRUE(reached) << "the simulation did not reach 8 s\n" << logs();
  ASSERT_FALSE(recorder.worlds.empty()) << logs();

  // The grasp: from the close to the open, on object 0 (the cylinder).
  double held_from = -1.0, held_until = -1.0;
  std::map<uint64_t, const hx::GloveGrasp*> grasp_of_state;
  for (const hx::GloveGrasp& g : recorder.grasps) {
    grasp_of_state[g.glove_state_seq()] = &g;
    const double t = recorder.sim_time_at(g.header().stamp_ns());
    if (g.held_object() == 0 && held_from < 0.0) held_from = t;
    if (g.held_object() == 0) held_until = t;
    EXPECT_TRUE(g.held_object() == 0 || g.held_object() == -1) << "held " << g.held_object();
  }
  std::printf("[world grasp] held from sim %.2f s to %.2f s\n", held_from, held_until);
  ASSERT_GT(held_from, 2.6) << "the glove held the cylinder before the hand was beside it\n" << logs();
  ASSERT_LT(held_from, 4.1) << "the glove did not hold the cylinder before the lift\n" << logs();
  ASSERT_GT(held_until, 6.0) << "the grasp ended before the hold\n" << logs();
  EXPECT_LT(held_until, 7.2) << "the hand did not let go";

  // Held still, up: the weight on the hand, the cylinder 8 cm above the table.
  std::vector<double> felt_z, felt_xy;
  for (const hx::CableSimTruth& t : recorder.truths) {
    if (t.sim_time_s() < 5.6 || t.sim_time_s() > std::min(6.4, held_until)) continue;
    felt_z.push_back(t.felt_force_n().z());
    felt_xy.push_back(vec(t.felt_force_n()).head<2>().norm());
  }
  ASSERT_GT(felt_z.size(), 300u) << "too few sim truths while held";
  double mean_z = 0.0;
  for (double z : felt_z) mean_z += z / static_cast<double>(felt_z.size());
  double held_z = 0.0;
  int held_samples = 0;
  for (const hx::WorldObjects& w : recorder.worlds) {
    const double t = recorder.sim_time_at(w.header().stamp_ns());
    if (t < 5.6 || t > std::min(6.4, held_until) || w.objects().empty()) continue;
    held_z += w.objects()[0].world_from_object().position().z();
    ++held_samples;
  }
  ASSERT_GT(held_samples, 0);
  held_z /= held_samples;
  std::printf("[world grasp] held still (sim 5.6-6.4 s, %zu samples): felt z mean %.4f N (m g = %.4f N), p5 %.4f, "
              "p95 %.4f; |felt xy| p95 %.4f N; the cylinder's centre at z %.4f m (%.1f mm above its rest)\n",
              felt_z.size(), mean_z, kMass * kG, quantile(felt_z, 0.05), quantile(felt_z, 0.95),
              quantile(felt_xy, 0.95), held_z, (held_z - (kTableTop + kHalfHeight)) * 1e3);
  EXPECT_NEAR(mean_z, -kMass * kG, 0.05 * kMass * kG) << "the platform does not render the cylinder's weight";
  EXPECT_NEAR(held_z, kTableTop + kHalfHeight + 0.08, 0.003) << "the cylinder did not go up with the hand";

  // While lifting: the fingers at their stops on the cylinder are at its
  // surface. At its stop: the glove holds the finger at the target it
  // applies (its bend there, within the 12-bit sensor's step), and the
  // lookup has put that stop on the cylinder for this state and the two
  // before (the device applies a command from its next 10 ms tick). A
  // finger whose stop has just moved (the little finger's, between the
  // table and the cylinder's rim, as the cylinder leaves the table) is on
  // its way to it, not at it.
  std::map<uint64_t, const hx::GloveState*> state_of_seq;
  for (const hx::GloveState& s : recorder.states) state_of_seq[s.header().seq()] = &s;
  std::vector<double> gap_mm;
  std::array<std::size_t, 5> per_finger{};
  for (const hx::CurveFrames& frame : recorder.frames) {
    const double t = recorder.sim_time_at(frame.header().stamp_ns());
    if (t < 4.2 || t > 5.0) continue;
    const auto g = grasp_of_state.find(frame.glove_state_seq());
    const auto state = state_of_seq.find(frame.glove_state_seq());
    if (g == grasp_of_state.end() || state == state_of_seq.end()) continue;
    // The cylinder where hx_world had it when the hand was where the frame put it.
    const int64_t at_ns = frame.effector_stamp_ns() + static_cast<int64_t>(frame.pose_prediction_s() * 1e9);
    const hx::WorldObjects* w = recorder.world_at(at_ns);
    if (w == nullptr || w->objects().empty()) continue;
    const Eigen::Isometry3d cylinder = pose(w->objects()[0].world_from_object());
    for (std::size_t f = 0; f < 5; ++f) {
      const hx::FingerSensors& finger = state->second->fingers()[f];
      const bool held_there = finger.applied_stiffness() > 0.0 && finger.bend() >= finger.applied_target() - 1e-3;
      bool on_cylinder = true;
      for (uint64_t back = 0; back < 3 && on_cylinder; ++back) {
        const auto earlier = grasp_of_state.find(frame.glove_state_seq() - back);
        on_cylinder = earlier != grasp_of_state.end() && earlier->second->finger_objects()[f] == 0;
      }
      if (!held_there || !on_cylinder) continue;
      gap_mm.push_back(1e3 * std::abs(surface_distance(cylinder, vec(frame.fingertip_world()[f]))));
      ++per_finger[f];

    }
  }
  ASSERT_GT(gap_mm.size(), 100u) << "too few fingers at their stops while lifting\n" << logs();
  const double worst = *std::max_element(gap_mm.begin(), gap_mm.end());
  std::printf("[world grasp] lifting at 8 cm/s (sim 4.2-5.0 s): %zu finger stops on the cylinder (thumb %zu, index "
              "%zu, middle %zu, ring %zu, little %zu): fingertip to surface p50 %.3f mm, p95 %.3f mm, max %.3f mm\n",
              gap_mm.size(), per_finger[0], per_finger[1], per_finger[2], per_finger[3], per_finger[4],
              quantile(gap_mm, 0.5), quantile(gap_mm, 0.95), worst);
  EXPECT_GT(per_finger[0], 0u) << "the thumb was never at its stop on the cylinder";
  EXPECT_LE(worst, 1.0) << "a finger at its stop was more than 1 mm from the cylinder's surface";

  // Let go: it falls onto the table and rests there.
  double fastest_fall = 0.0;
  for (const hx::WorldObjects& w : recorder.worlds)
    if (!w.objects().empty() && recorder.sim_time_at(w.header().stamp_ns()) > held_until)
      fastest_fall = std::min(fastest_fall, w.objects()[0].linear_velocity().z());
  const hx::WorldObject& last = recorder.worlds.back().objects()[0];
  std::printf("[world grasp] let go: fell at up to %.3f m/s, at rest at z %.4f m (the table: %.4f m)\n", -fastest_fall,
              last.world_from_object().position().z(), kTableTop + kHalfHeight);
  // An 8 cm fall: sqrt(2 g h) = 1.25 m/s at the table.
  EXPECT_LT(fastest_fall, -1.0) << "the cylinder did not fall when the hand opened";
  EXPECT_NEAR(last.world_from_object().position().z(), kTableTop + kHalfHeight, 0.003);
  EXPECT_LT(vec(last.linear_velocity()).norm(), 0.05) << "not at rest on the table";
}

}  // namespace
}  // namespace hx::test
