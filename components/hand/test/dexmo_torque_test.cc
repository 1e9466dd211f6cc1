// dexmo_torque_test: eq. (1)/(2) of seed 000 exactly, and the exact inverse
// of eq. (1): a(τ(a)) = a over [0, 1.5].
#include "hx/hand/dexmo_torque.h"

#include <gtest/gtest.h>

#include <random>

namespace hx::hand {
namespace {

TEST(DexmoTorque, HoldingTorqueHandComputed) {
  EXPECT_DOUBLE_EQ(holding_torque_nm(0.0), -0.04523);
  EXPECT_NEAR(holding_torque_nm(1.0), 0.2016 - 0.614 + 0.802 - 0.04523, 1e-15);
  EXPECT_NEAR(holding_torque_nm(1.5), 0.2016 * 3.375 - 0.614 * 2.25 + 0.802 * 1.5 - 0.04523, 1e-15);
}

TEST(DexmoTorque, StallFitHandComputed) {
  EXPECT_DOUBLE_EQ(stiffness_for_stall_torque(0.0), -0.03613);
  EXPECT_NEAR(stiffness_for_stall_torque(0.1), -203.3e-3 + 163.8e-2 + 0.1826 - 0.03613, 1e-13);
}

TEST(DexmoTorque, HoldingTorqueIsStrictlyIncreasing) {
  double previous = holding_torque_nm(0.0);
  for (int i = 1; i <= 1500; ++i) {
    const double t = holding_torque_nm(i * 1e-3);
    EXPECT_GT(t, previous);
    previous = t;
  }
}

TEST(DexmoTorque, InverseOfHoldingTorqueRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, kMaxStiffness);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double a = i == 0 ? 0.0 : (i == 1 ? kMaxStiffness : u(rng));
    worst = std::max(worst, std::abs(stiffness_for_holding_torque(holding_torque_nm(a)) - a));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(stiffness_for_holding_torque(-1.0), 0.0);
  EXPECT_EQ(stiffness_for_holding_torque(10.0), kMaxStiffness);
}

TEST(DexmoTorque, StallFitIsNotTheInverseOfTheHoldingFit) {
  // Documented property of the paper's two fits (different torques): the
  // stall fit applied to the holding torque of a = 1 is far from 1.
  EXPECT_GT(stiffness_for_stall_torque(holding_torque_nm(1.0)), 5.0);
}

}  // namespace
}  // namespace hx::hand
