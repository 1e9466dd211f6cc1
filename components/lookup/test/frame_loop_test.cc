// The lookup service's frame bookkeeping (hx/lookup/frame_loop.h): the rate
// limit gives the configured average rate from faster states and restarts
// after a gap; the history finds the last 32 frames and nothing older; the
// god-object contact threshold.
#include <gtest/gtest.h>

#include "hx/lookup/frame_loop.h"

namespace hx::lookup {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(FrameSchedule, ThirtyHertzFromHundredHertzStatesOnAverage) {
  FrameSchedule schedule(30.0);
  int frames = 0;
  int64_t last = -1, shortest = INT64_MAX, longest = 0;
  for (int k = 0; k < 3000; ++k) {  // 30 s of 100 Hz states with +-0.3 ms of jitter
    const int64_t now = k * 10 * kMs + ((k * 7919) % 7 - 3) * 100'000;
    if (!schedule.due(now)) continue;
    ++frames;
    if (last >= 0) {
      shortest = std::min(shortest, now - last);
      longest = std::max(longest, now - last);
    }
    last = now;
  }
  EXPECT_NEAR(frames, 900, 2);  // 30 Hz over 30 s
  EXPECT_GE(shortest, 29 * kMs);
  EXPECT_LE(longest, 41 * kMs);
}

TEST(FrameSchedule, RestartsFromNowAfterAGap) {
  FrameSchedule schedule(30.0);
  EXPECT_TRUE(schedule.due(0));
  EXPECT_FALSE(schedule.due(10 * kMs));
  EXPECT_TRUE(schedule.due(1000 * kMs));   // after a 1 s gap: at once
  EXPECT_FALSE(schedule.due(1010 * kMs));  // and no burst of catch-up frames
  EXPECT_FALSE(schedule.due(1020 * kMs));
  EXPECT_TRUE(schedule.due(1040 * kMs));
}

// Against a motion integrated in 10 000 small steps (first order, the
// reference) and a hand case: a quarter turn about z in 0.5 s at pi rad/s.
TEST(PosePrediction, MatchesTheIntegratedConstantTwist) {
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  start.translation() << 0.1, -0.2, 0.05;
  const Eigen::Vector3d v(0.3, -0.1, 0.05), w(0.5, 1.5, -2.0);
  for (const double dt : {0.0, 0.001, 0.018, 0.033, -0.01}) {
    Eigen::Isometry3d integrated = start;
    const int steps = 10000;
    for (int i = 0; i < steps; ++i) {
      const double h = dt / steps;
      integrated.translation() += v * h;
      integrated.linear() = (Eigen::AngleAxisd(w.norm() * h, w.normalized()) * Eigen::Quaterniond(integrated.linear()))
                                .normalized()
                                .toRotationMatrix();
    }
    const Eigen::Isometry3d predicted = hx::lookup::predict_pose(start, v, w, dt);
    EXPECT_LT((predicted.translation() - integrated.translation()).norm(), 1e-12) << dt;
    EXPECT_LT((predicted.linear() - integrated.linear()).cwiseAbs().maxCoeff(), 1e-9) << dt;
  }
  const Eigen::Isometry3d quarter =
      hx::lookup::predict_pose(Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, M_PI), 0.5);
  EXPECT_LT((quarter * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
}

TEST(PosePrediction, VelocityNoiseIsTakenOutSmoothly) {
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 2, -2).normalized();
  EXPECT_LT((hx::lookup::beyond_noise(0.3 * dir, 0.05) - 0.3 * dir * (0.09 / 0.0925)).norm(), 1e-15);
  EXPECT_LT(hx::lookup::beyond_noise(0.01 * dir, 0.05).norm(), 0.01 * 0.04);  // at rest: 1/26 of the noise
  EXPECT_EQ(hx::lookup::beyond_noise(Eigen::Vector3d::Zero(), 0.05), Eigen::Vector3d::Zero());
  EXPECT_EQ(hx::lookup::beyond_noise(0.2 * dir, 0.0), 0.2 * dir);
  // Monotonic in |v|: no jump anywhere.
  double previous = 0.0;
  for (int i = 1; i <= 1000; ++i) {
    const double n = hx::lookup::beyond_noise(i * 1e-3 * dir, 0.05).norm();
    EXPECT_GT(n, previous);
    previous = n;
  }
}

TEST(FrameHistory, FindsTheLast32FramesOnly) {
  FrameHistory history;
  for (uint64_t seq = 1; seq <= 100; ++seq) {
    PublishedFrame frame;
    frame.seq = seq;
    frame.stamp_ns = static_cast<int64_t>(seq) * kMs;
    history.add(frame);
  }
  for (uint64_t seq = 69; seq <= 100; ++seq) {
    ASSERT_NE(history.find(seq), nullptr) << seq;
    EXPECT_EQ(history.find(seq)->stamp_ns, static_cast<int64_t>(seq) * kMs);
  }
  EXPECT_EQ(history.find(68), nullptr);
  EXPECT_EQ(history.find(101), nullptr);
  EXPECT_EQ(history.find(0), nullptr);
}

TEST(GodObject, InContactWhenHeldBackMoreThanATenthOfAMillimetre) {
  const Eigen::Vector3d tip(0.1, 0.2, 0.3);
  EXPECT_FALSE(god_object_in_contact(tip, tip));
  EXPECT_FALSE(god_object_in_contact(tip + Eigen::Vector3d(0, 0, 0.99e-4), tip));
  EXPECT_TRUE(god_object_in_contact(tip + Eigen::Vector3d(0, 0, 1.01e-4), tip));
}

}  // namespace
}  // namespace hx::lookup
