// The lookup service's frame bookkeeping (hx/lookup/frame_loop.h): the rate
// limit gives the configured average rate from faster states and restarts
// after a gap; the history finds the last 32 frames and nothing older; the
// god-object contact threshold; the platform pose held still at rest.
#include <gtest/gtest.h>

#include <random>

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

TEST(FrameSchedule, RateZeroTakesEveryState) {
  FrameSchedule schedule(0.0);
  EXPECT_EQ(schedule.period_ns(), 0);
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(schedule.due(k * 10 * kMs + (k % 3) * 100'000)) << k;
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

// A hand at rest placed by noisy estimates (fixed seed: +-0.1 mm, +-1 mrad,
// uniform, like counts flipping), one per 10 ms: the filtered poses spread
// far less than the estimates and sit at the true pose (the reference)
// within the noise of the 15-pose mean a 150 ms window holds; moving 10 mm
// per frame, every pose passes as it is.
TEST(PoseRestFilter, HoldsARestingHandStillAndFollowsAMovingOneWithoutLag) {
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, -0.4).normalized()).toRotationMatrix();
  truth.translation() << 0.01, -0.03, -0.17;
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseRestFilter filter(0.0003, 0.003, 150 * kMs);
  double raw_lo = 1, raw_hi = -1, lo = 1, hi = -1, worst_m = 0, worst_rad = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::Isometry3d noisy = truth;
    noisy.translation() += 1e-4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    noisy.linear() = Eigen::AngleAxisd(1e-3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()) * truth.linear();
    const Eigen::Isometry3d out = filter.filter(noisy, k * 10 * kMs);
    if (k < 15) continue;  // the mean fills
    EXPECT_EQ(filter.averaged(), 15);
    raw_lo = std::min(raw_lo, noisy.translation().z());
    raw_hi = std::max(raw_hi, noisy.translation().z());
    lo = std::min(lo, out.translation().z());
    hi = std::max(hi, out.translation().z());
    worst_m = std::max(worst_m, (out.translation() - truth.translation()).norm());
    worst_rad = std::max(worst_rad, Eigen::AngleAxisd(out.linear() * truth.linear().transpose()).angle());
  }
  EXPECT_EQ(filter.restarts(), 1u);  // only the first pose started it
  EXPECT_GT(raw_hi - raw_lo, 1.8e-4);
  EXPECT_LT(hi - lo, 0.5 * (raw_hi - raw_lo));
  EXPECT_LT(worst_m, 0.6e-4);   // 1e-4 / sqrt(3 * 15) per axis, 3 axes, < 3 sigma
  EXPECT_LT(worst_rad, 0.6e-3);

  Eigen::Isometry3d moving = truth;
  for (int k = 0; k < 20; ++k) {
    moving.translation().x() += 0.010;
    const Eigen::Isometry3d out = filter.filter(moving, (300 + k) * 10 * kMs);
    EXPECT_TRUE(out.isApprox(moving, 1e-12)) << k;
    EXPECT_EQ(filter.averaged(), 1);
  }
}

// The mean rotation of +a and -a about one axis is the rotation between
// them (the reference: slerp at one half); a window of 1 or band 0 passes.
TEST(PoseRestFilter, AveragesRotationsAndCanBeTurnedOff) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Isometry3d a = base, b = base;
  a.linear() = Eigen::AngleAxisd(+0.001, Eigen::Vector3d::UnitZ()) * base.linear();
  b.linear() = Eigen::AngleAxisd(-0.001, Eigen::Vector3d::UnitZ()) * base.linear();
  PoseRestFilter filter(0.001, 0.01, 80 * kMs);
  filter.filter(a, 0);
  const Eigen::Isometry3d mean = filter.filter(b, 10 * kMs);
  const Eigen::Quaterniond half = Eigen::Quaterniond(a.linear()).slerp(0.5, Eigen::Quaterniond(b.linear()));
  EXPECT_LT(Eigen::AngleAxisd(mean.linear() * half.toRotationMatrix().transpose()).angle(), 1e-12);
  for (PoseRestFilter off : {PoseRestFilter(0.001, 0.01, 0), PoseRestFilter(0.0, 0.0, 80 * kMs)}) {
    off.filter(a, 0);
    EXPECT_TRUE(off.filter(b, 10 * kMs).isApprox(b, 1e-12));
  }
}

// The window is a time: the same 1 s holds 30 poses at 30 Hz and 100 at
// 100 Hz (the glove's rate, whatever it is); past kMaxWindow poses, the
// newest kMaxWindow.
TEST(PoseRestFilter, TheWindowIsATimeWhateverTheRate) {
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (const auto& [period_ns, expected] :
       {std::pair<int64_t, int>{33'333'334, 30}, {10 * kMs, 100}, {5 * kMs, 200}, {1 * kMs, PoseRestFilter::kMaxWindow}}) {
    PoseRestFilter filter(0.0003, 0.003, 1000 * kMs);
    for (int k = 0; k < 2000; ++k) filter.filter(pose, 1'000'000'000 + k * period_ns);
    EXPECT_EQ(filter.averaged(), expected) << period_ns;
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
