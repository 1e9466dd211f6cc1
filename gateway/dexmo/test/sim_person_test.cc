// sim_person_test: the glove wearer on the platform closes at the end of the
// hand's reach (sim_person.h), and the simulated glove holds the fingers
// open until then.
#include "hx/dexmo_gateway/sim_person.h"

#include <gtest/gtest.h>

#include "hx/core/config.h"
#include "hx/dexmo_gateway/sim_glove.h"
#include "test_paths.h"

namespace hx::dexmo_gateway {
namespace {

// config/deploy/glove_on_platform.yaml's reach (reach_book.yaml): 2 s
// hanging still, 41 mm down at 20 mm/s, then held on the book. 1 kHz samples.
TEST(ReachThenGrasp, ClosesOnlyAfterTheReachHasCometoRest) {
  ReachThenGrasp person;
  double closed_at = -1.0;
  for (int k = 0; k <= 6000; ++k) {
    const double t = k * 1e-3;
    const double down = std::clamp((t - 2.0) * 0.02, 0.0, 0.041);
    const double speed = t > 2.0 && down < 0.041 ? 0.02 : 0.0;
    const bool closing = person.add(t, Eigen::Vector3d(-0.03, -0.07, -0.17 - down), speed);
    if (closing && closed_at < 0.0) closed_at = t;
    if (t < 2.0) EXPECT_FALSE(closing) << "still before the reach, at " << t;  // at rest, but not reached
  }
  // The reach ends at 4.05 s; 0.3 s at rest after it.
  EXPECT_NEAR(closed_at, 4.05 + 0.3, 3e-3);  // 1 ms samples
  EXPECT_NEAR(person.reach_m(), 0.041, 1e-9);
  EXPECT_TRUE(person.add(7.0, Eigen::Vector3d(0.1, 0, 0), 0.3)) << "the intent holds while the hand slides";
}

// The grasp and lift (config/cable/trajectories/grasp_lift.yaml): the hand
// reaches 60 mm along x by 1.1 s, rests (the wearer closes at 1.4 s), lifts
// 80 mm from 2.6 s to 3.6 s and rests again: the wearer opens 1.5 s after the
// lift ends, once, and stays open.
TEST(ReachThenGrasp, OpensAfterCarryingTheObjectAndRestingWithIt) {
  ReachThenGraspConfig config;
  config.release_after_carry_m = 0.03;
  ReachThenGrasp person(config);
  double closed_at = -1.0, opened_at = -1.0;
  for (int k = 0; k <= 7000; ++k) {
    const double t = k * 1e-3;
    const double x = std::clamp((t - 0.5) * 0.1, 0.0, 0.06), z = std::clamp((t - 2.6) * 0.08, 0.0, 0.08);
    const double speed = (t > 0.5 && x < 0.06 ? 0.1 : 0.0) + (t > 2.6 && z < 0.08 ? 0.08 : 0.0);
    const bool closing = person.add(t, Eigen::Vector3d(-0.06 + x, 0.0, -0.15 + z), speed);
    if (closing && closed_at < 0.0) closed_at = t;
    if (!closing && closed_at >= 0.0 && opened_at < 0.0) opened_at = t;
    if (opened_at >= 0.0) EXPECT_FALSE(closing) << "stays open, at " << t;
  }
  EXPECT_NEAR(closed_at, 1.1 + 0.3, 3e-3);
  EXPECT_NEAR(opened_at, 3.6 + 1.5, 3e-3);
  EXPECT_NEAR(person.carry_m(), 0.08, 1e-9);
  EXPECT_TRUE(person.opened());
  EXPECT_FALSE(person.watching());
  // Without a carry distance it never opens.
  ReachThenGrasp keeps;
  keeps.add(0.0, Eigen::Vector3d::Zero(), 0.0);
  keeps.add(0.1, Eigen::Vector3d(0.02, 0, 0), 0.0);
  EXPECT_TRUE(keeps.add(0.5, Eigen::Vector3d(0.02, 0, 0), 0.0));
  EXPECT_FALSE(keeps.watching());
  EXPECT_TRUE(keeps.add(9.0, Eigen::Vector3d(0.5, 0, 0), 0.0));
}

TEST(ReachThenGrasp, AMotionBeforeTheRestTimeStartsTheRestAgain) {
  ReachThenGrasp person;
  person.add(0.0, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_FALSE(person.add(0.1, Eigen::Vector3d(0, 0, -0.02), 0.0));
  EXPECT_FALSE(person.add(0.35, Eigen::Vector3d(0, 0, -0.02), 0.0));
  EXPECT_FALSE(person.add(0.36, Eigen::Vector3d(0, 0, -0.021), 0.01));  // moves again
  EXPECT_FALSE(person.add(0.65, Eigen::Vector3d(0, 0, -0.021), 0.0));
  EXPECT_FALSE(person.add(0.94, Eigen::Vector3d(0, 0, -0.021), 0.0));
  EXPECT_TRUE(person.add(0.96, Eigen::Vector3d(0, 0, -0.021), 0.0));
}

TEST(SimGlove, AWearerNotClosingHoldsTheFingersOpen) {
  SimGloveConfig c = load_sim_glove_config(load_config(hx_source_path("config/glove/sim.yaml")).child("sim"));
  SimGlove glove(c);
  glove.sim_input()->wearer_closing = false;
  ASSERT_EQ(glove.activate(0), DriverStatus::ok);
  GloveReading r;
  ASSERT_EQ(glove.read(1'000'000'000, r), DriverStatus::ok);
  for (int f = 0; f < kFingerCount; ++f) EXPECT_NEAR(glove.true_bend(f), c.initial_bend, 1e-9);
  glove.sim_input()->wearer_closing = true;
  ASSERT_EQ(glove.read(2'000'000'000, r), DriverStatus::ok);
  for (int f = 0; f < kFingerCount; ++f) EXPECT_GT(glove.true_bend(f), 0.5) << "closes once it is asked";
}

}  // namespace
}  // namespace hx::dexmo_gateway
