// Scripted hand trajectories (tests' inputs) and the trajectory config loader.
#include "hx/cable_gateway/hand_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hx::cable_gateway {
namespace {

tension::EffectorPose pose_at(const Eigen::Vector3d& p, double radius = 0.085) {
  tension::EffectorPose pose;
  pose.position_m = p;
  pose.grasp_radius_m = radius;
  return pose;
}

TEST(HandTrajectoryTest, ConstantHolds) {  // same pose at all times
  const ConstantHandTrajectory t(pose_at(Eigen::Vector3d(0.1, 0.0, -0.1)));
  EXPECT_TRUE(t.sample(0.0).pose.position_m.isApprox(Eigen::Vector3d(0.1, 0.0, -0.1)));
  EXPECT_TRUE(t.sample(12.3).pose.position_m.isApprox(Eigen::Vector3d(0.1, 0.0, -0.1)));
  EXPECT_EQ(t.sample(1.0).push_force_n.norm(), 0.0);
}

TEST(HandTrajectoryTest, LineAtConstantSpeedThenHolds) {  // p0 + v t, clamped to the duration
  const LineHandTrajectory t(pose_at(Eigen::Vector3d::Zero()), Eigen::Vector3d(1.0, 0.0, 0.0), 0.1);
  EXPECT_NEAR(t.sample(0.05).pose.position_m.x(), 0.05, 1e-12);
  EXPECT_NEAR(t.sample(0.5).pose.position_m.x(), 0.1, 1e-12);
}

TEST(HandTrajectoryTest, SinusoidPeakSpeed) {  // 2 pi f A
  const SinusoidHandTrajectory t(pose_at(Eigen::Vector3d::Zero()), Eigen::Vector3d(0.06, 0.0, 0.0), 2.65);
  const double h = 1e-6;
  const double speed = (t.sample(h).pose.position_m.x() - t.sample(-h).pose.position_m.x()) / (2 * h);
  EXPECT_NEAR(speed, 2 * M_PI * 2.65 * 0.06, 1e-6);
}

TEST(HandTrajectoryTest, WallPushGoesPastTheWallAndPushes) {  // intent beyond the wall + ramped force
  const WallPushHandTrajectory t(pose_at(Eigen::Vector3d::Zero()), 0.065, 0.5, 10.0, 0.02);
  EXPECT_NEAR(t.sample(0.1).pose.position_m.x(), 0.05, 1e-12);
  EXPECT_EQ(t.sample(0.1).push_force_n.x(), 0.0);
  const double t_wall = 0.065 / 0.5;
  EXPECT_NEAR(t.sample(t_wall + 0.025).push_force_n.x(), 5.0, 1e-9);
  EXPECT_NEAR(t.sample(1.0).push_force_n.x(), 10.0, 1e-12);
  EXPECT_NEAR(t.sample(1.0).pose.position_m.x(), 0.085, 1e-12);
}

TEST(HandTrajectoryTest, GraspClosesAtRateToTheEnd) {  // r(t) = r0 - rate (t - t0), floored
  const GraspClosingHandTrajectory t(pose_at(Eigen::Vector3d::Zero(), 0.085), 0.055, 0.1, 0.2);
  EXPECT_DOUBLE_EQ(t.sample(0.1).pose.grasp_radius_m, 0.085);
  EXPECT_NEAR(t.sample(0.3).pose.grasp_radius_m, 0.075, 1e-12);
  EXPECT_DOUBLE_EQ(t.sample(2.0).pose.grasp_radius_m, 0.055);
}

TEST(HandTrajectoryTest, GraspThenMoveTranslatesAfterClosing) {  // p0 + move * clamp(v (t - t1) / |move|, 0, 1)
  const Eigen::Vector3d p0(0.0, 0.0, -0.05), move(0.03, 0.0, 0.04);  // |move| = 50 mm
  const GraspClosingHandTrajectory t(pose_at(p0, 0.085), 0.040, 0.05, 0.5, move, 0.1, 2.0);
  EXPECT_TRUE(t.sample(1.9).pose.position_m.isApprox(p0));
  EXPECT_DOUBLE_EQ(t.sample(1.9).pose.grasp_radius_m, 0.040);
  // 0.25 s at 0.1 m/s: 25 mm of the 50 mm, along the move direction.
  EXPECT_LT((t.sample(2.25).pose.position_m - (p0 + 0.5 * move)).norm(), 1e-12);
  EXPECT_LT((t.sample(9.0).pose.position_m - (p0 + move)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(t.sample(9.0).pose.grasp_radius_m, 0.040);
  // Without a move it is the plain closing trajectory.
  const GraspClosingHandTrajectory still(pose_at(p0, 0.085), 0.040, 0.05, 0.5);
  EXPECT_TRUE(still.sample(9.0).pose.position_m.isApprox(p0));
}

TEST(HandTrajectoryTest, WaypointsAreStraightLinesHeldAtTheEnds) {  // linear in t between timed positions
  const WaypointHandTrajectory t(pose_at(Eigen::Vector3d::Zero(), 0.085),
                                 {{0.5, Eigen::Vector3d(-0.06, 0, -0.15)},
                                  {1.1, Eigen::Vector3d(0, 0, -0.15)},
                                  {2.6, Eigen::Vector3d(0, 0, -0.15)},
                                  {3.6, Eigen::Vector3d(0, 0, -0.07)}});
  EXPECT_TRUE(t.sample(0.0).pose.position_m.isApprox(Eigen::Vector3d(-0.06, 0, -0.15)));
  EXPECT_LT((t.sample(0.8).pose.position_m - Eigen::Vector3d(-0.03, 0, -0.15)).norm(), 1e-12);
  EXPECT_LT((t.sample(2.0).pose.position_m - Eigen::Vector3d(0, 0, -0.15)).norm(), 1e-12);
  EXPECT_LT((t.sample(3.1).pose.position_m - Eigen::Vector3d(0, 0, -0.11)).norm(), 1e-12);
  EXPECT_LT((t.sample(9.0).pose.position_m - Eigen::Vector3d(0, 0, -0.07)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(t.sample(9.0).pose.grasp_radius_m, 0.085);
  try {
    load_hand_trajectory(hx::parse_config("type: waypoints\nwaypoints:\n  - {t_s: 1, position_m: [0, 0, 0]}\n"
                                          "  - {t_s: 1, position_m: [0, 0, 0.1]}\n",
                                          "w.yaml"));
    FAIL();
  } catch (const hx::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("after the waypoint before"), std::string::npos) << e.what();
  }
  auto loaded = load_hand_trajectory(hx::parse_config(
      "type: waypoints\nwaypoints:\n  - {t_s: 0, position_m: [0, 0, 0]}\n  - {t_s: 2, position_m: [0.1, 0, 0]}\n",
      "w.yaml"));
  EXPECT_NEAR(loaded->sample(0.5).pose.position_m.x(), 0.025, 1e-12);
}

TEST(HandTrajectoryTest, LoaderBuildsEachTypeAndNamesBadKeys) {  // config/cable/gateway.yaml trajectory section
  auto constant = load_hand_trajectory(hx::parse_config("type: constant\nposition_m: [0.1, 0, 0]\n", "t.yaml"));
  EXPECT_NEAR(constant->sample(1.0).pose.position_m.x(), 0.1, 1e-12);
  auto sinusoid = load_hand_trajectory(
      hx::parse_config("type: sinusoid\namplitude_m: [0, 0.05, 0]\nfrequency_hz: 1\n", "t.yaml"));
  EXPECT_NEAR(sinusoid->sample(0.25).pose.position_m.y(), 0.05, 1e-12);
  auto grasp_move = load_hand_trajectory(
      hx::parse_config("type: grasp_closing\nposition_m: [0, 0, -0.05]\nclosed_radius_m: 0.04\nrate_mps: 0.05\n"
                       "move_m: [0.05, 0, 0]\nmove_speed_mps: 0.1\nmove_start_s: 1.0\n",
                       "t.yaml"));
  EXPECT_NEAR(grasp_move->sample(1.2).pose.position_m.x(), 0.02, 1e-12);
  EXPECT_NEAR(grasp_move->sample(1.2).pose.grasp_radius_m, 0.040, 1e-12);
  try {
    load_hand_trajectory(hx::parse_config("type: spiral\n", "t.yaml"));
    FAIL();
  } catch (const hx::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:1"), std::string::npos) << e.what();
  }
  try {
    load_hand_trajectory(hx::parse_config("type: bvh\nfile: /nonexistent.bvh\n", "t.yaml"));
    FAIL();
  } catch (const hx::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hx::cable_gateway
