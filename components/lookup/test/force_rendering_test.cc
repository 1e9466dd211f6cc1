// force_rendering_test: force = torque / power-grasp radius with the paper's fits.
#include "hx/lookup/force_rendering.h"

#include "hx/hand/dexmo_torque.h"
#include "hx/hand/forward_kinematics.h"
#include "test_paths.h"

#include <gtest/gtest.h>

namespace hx::lookup {
namespace {

TEST(ForceRendering, HoldingForceIsTorqueOverRadius) {
  EXPECT_NEAR(holding_force_n(1.0, 0.1), hand::holding_torque_nm(1.0) / 0.1, 1e-12);
  EXPECT_EQ(holding_force_n(0.0, 0.1), 0.0);  // τ(0) < 0 clamps to no force
  EXPECT_EQ(holding_force_n(1.0, 0.0), 0.0);
}

TEST(ForceRendering, StiffnessForForceUsesTheStallFitAndClamps) {
  EXPECT_NEAR(stiffness_for_force(0.5, 0.1), hand::stiffness_for_stall_torque(0.05), 1e-12);
  EXPECT_EQ(stiffness_for_force(100.0, 0.1), 1.5);
  EXPECT_EQ(stiffness_for_force(-1.0, 0.1), 0.0);
  EXPECT_EQ(stiffness_for_force(std::nan(""), 0.1), 0.0);
}

TEST(ForceRendering, RadiusFromTheModelGivesPlausibleFingertipForces) {
  const hand::HandModel model = hand::load_hand_model_file(hx_source_path("config/hand/right.yaml"));
  hand::HandData data(model);
  hand::forward_kinematics(model, Eigen::Isometry3d::Identity(), hand::GloveParameters{}, data);
  const double r = hand::power_grasp_radius_m(model, data, hand::kIndex);
  EXPECT_NEAR(r, model.finger_length_m(hand::kIndex), 1e-12);
  // a = 1.5: 0.457 N·m over ~0.096 m ≈ 4.8 N.
  EXPECT_NEAR(holding_force_n(1.5, r), hand::holding_torque_nm(1.5) / r, 1e-12);
  EXPECT_GT(holding_force_n(1.5, r), 4.0);
  EXPECT_LT(holding_force_n(1.5, r), 6.0);
}

}  // namespace
}  // namespace hx::lookup
