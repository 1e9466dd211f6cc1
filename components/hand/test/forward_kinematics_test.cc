// forward_kinematics_test: F against an independent Eigen composition, the
// curve-frame fingertip, placement, radius and the left-hand mirror.
#include "hx/hand/forward_kinematics.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hx::hand {
namespace {

HandModel load_right() { return load_hand_model_file(hx_source_path("config/hand/right.yaml")); }

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  t.translation() << u(rng), u(rng), u(rng);
  return t;
}

GloveParameters random_glove(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GloveParameters g;
  for (int f = 0; f < kFingerCount; ++f) {
    g.bend[static_cast<std::size_t>(f)] = u(rng);
    g.abduction[static_cast<std::size_t>(f)] = u(rng);
  }
  g.thumb_cmc_flex = u(rng);
  return g;
}

TEST(DhTransform, MatchesRotZTransZTransXRotX) {
  DhJoint j;
  j.a_m = 0.05; j.alpha_rad = -0.9; j.d_m = 0.01; j.theta_offset_rad = 0.2;
  const double q = 0.7;
  const Eigen::Isometry3d expected = Eigen::Isometry3d(Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ())) *
                                     Eigen::Translation3d(0, 0, 0.01) * Eigen::Translation3d(0.05, 0, 0) *
                                     Eigen::AngleAxisd(-0.9, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(dh_transform(j, q).isApprox(expected, 1e-14));
}

TEST(ForwardKinematics, ExtendedFingerTipDistanceEqualsFingerLength) {
  const HandModel model = load_right();
  HandData data(model);
  GloveParameters glove;  // bend 0
  forward_kinematics(model, Eigen::Isometry3d::Identity(), glove, data);
  for (int f = 0; f < kFingerCount; ++f) {
    EXPECT_NEAR(power_grasp_radius_m(model, data, f), model.finger_length_m(f), 1e-12) << finger_name(f);
  }
  // Extended index finger points distally (+y) from its MCP in the palm plane.
  const Eigen::Vector3d d = data.fingertip_world[kIndex] - data.world_from_curve[kIndex].translation();
  EXPECT_GT(d.y(), 0.09);
  EXPECT_NEAR(d.z(), 0.0, 1e-12);
}

TEST(ForwardKinematics, FlexionMovesFingertipsPalmarAndShortensTheRadius) {
  const HandModel model = load_right();
  HandData data(model);
  GloveParameters glove;
  glove.bend.fill(0.5);
  forward_kinematics(model, Eigen::Isometry3d::Identity(), glove, data);
  for (int f = kIndex; f <= kLittle; ++f) {
    EXPECT_LT(data.fingertip_world[static_cast<std::size_t>(f)].z(), -0.03) << finger_name(f);
    EXPECT_LT(power_grasp_radius_m(model, data, f), model.finger_length_m(f));
  }
}

TEST(ForwardKinematics, JointAnglesAreLinearInBend) {
  const HandModel model = load_right();
  HandData data(model);
  GloveParameters glove;
  glove.bend[kMiddle] = 0.25;
  compute_joint_angles(model, glove, data);
  const auto& joints = model.finger(kMiddle).joints;
  EXPECT_NEAR(data.joint_angles_rad[kMiddle][2], 0.25 * joints[2].angle_at_bend1_rad, 1e-15);
  EXPECT_NEAR(data.joint_angles_rad[kMiddle][3] / data.joint_angles_rad[kMiddle][2], 66.7 / 100.0, 1e-12);
}

TEST(ForwardKinematics, RandomPosesAgreeWithIndependentChainAndCurveFrame) {
  const HandModel model = load_right();
  HandData data(model);
  std::mt19937 rng(1234);
  std::array<Eigen::Isometry3d, kFingerCount> placed;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d world_from_wrist = random_pose(rng);
    const GloveParameters glove = random_glove(rng);
    forward_kinematics(model, world_from_wrist, glove, data);
    place_curves(model, world_from_wrist, glove, placed);
    for (int f = 0; f < kFingerCount; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      // Independent chain: explicit Eigen composition from the joint angles.
      const FingerModel& finger = model.finger(f);
      Eigen::Affine3d t = Eigen::Affine3d(world_from_wrist.matrix()) * Eigen::Affine3d(finger.wrist_from_base.matrix());
      for (std::size_t j = 0; j < finger.joints.size(); ++j) {
        const DhJoint& dh = finger.joints[j];
        t = t * Eigen::AngleAxisd(dh.theta_offset_rad + data.joint_angles_rad[fs][j], Eigen::Vector3d::UnitZ()) *
            Eigen::Translation3d(dh.a_m, 0, dh.d_m) * Eigen::AngleAxisd(dh.alpha_rad, Eigen::Vector3d::UnitX());
      }
      EXPECT_TRUE(data.fingertip_world[fs].isApprox(t.translation(), 1e-12));
      EXPECT_TRUE(placed[fs].isApprox(data.world_from_curve[fs], 1e-12));
      const Eigen::Vector3d local = fingertip_in_curve_frame(model, f, glove.bend[fs]);
      EXPECT_NEAR((placed[fs] * local - data.fingertip_world[fs]).norm(), 0.0, 1e-12);
    }
  }
}

TEST(ForwardKinematics, LeftHandIsRightHandMirroredInX) {
  const HandModel right = load_right();
  const HandModel left = mirrored(right);
  HandData rd(right), ld(left);
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    const GloveParameters glove = random_glove(rng);
    forward_kinematics(right, Eigen::Isometry3d::Identity(), glove, rd);
    forward_kinematics(left, Eigen::Isometry3d::Identity(), glove, ld);
    for (int f = 0; f < kFingerCount; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      for (std::size_t k = 0; k < rd.world_from_link[fs].size(); ++k) {
        const Eigen::Vector3d r = rd.world_from_link[fs][k].translation();
        const Eigen::Vector3d l = ld.world_from_link[fs][k].translation();
        EXPECT_EQ(l.x(), -r.x());
        EXPECT_EQ(l.y(), r.y());
        EXPECT_EQ(l.z(), r.z());
        EXPECT_NEAR(ld.world_from_link[fs][k].linear().determinant(), 1.0, 1e-12);
      }
      const Eigen::Vector3d tip_local = fingertip_in_curve_frame(left, f, glove.bend[fs]);
      EXPECT_NEAR((ld.world_from_curve[fs] * tip_local - ld.fingertip_world[fs]).norm(), 0.0, 1e-12);
    }
  }
  // The right thumb is on the radial (-x) side, the left one on +x.
  forward_kinematics(right, Eigen::Isometry3d::Identity(), GloveParameters{}, rd);
  EXPECT_LT(rd.fingertip_world[kThumb].x(), rd.fingertip_world[kIndex].x());
}

TEST(ForwardKinematics, LeftFingertipsAreTheRightOnesReflectedThroughTheWristPlane) {
  // A left glove's components load mirrored(right) (a lab file's side: left):
  // for any wrist pose and any joint angles, each fingertip of the left hand
  // is the right hand's reflected through the wrist frame's y-z plane
  // (world_from_wrist * S * wrist_from_world, S = diag(-1, 1, 1)), with the
  // same joint angles, and the curve frame still puts it there.
  const HandModel right = load_right();
  const HandModel left = mirrored(right);
  HandData rd(right), ld(left);
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d world_from_wrist = random_pose(rng);
    const GloveParameters glove = random_glove(rng);
    forward_kinematics(right, world_from_wrist, glove, rd);
    forward_kinematics(left, world_from_wrist, glove, ld);
    for (int f = 0; f < kFingerCount; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      EXPECT_EQ(ld.joint_angles_rad[fs], rd.joint_angles_rad[fs]);
      Eigen::Vector3d reflected = world_from_wrist.inverse() * rd.fingertip_world[fs];
      reflected.x() = -reflected.x();
      reflected = world_from_wrist * reflected;
      EXPECT_NEAR((ld.fingertip_world[fs] - reflected).norm(), 0.0, 1e-12) << "finger " << f << ", trial " << trial;
      const Eigen::Vector3d tip_local = fingertip_in_curve_frame(left, f, glove.bend[fs]);
      EXPECT_NEAR((ld.world_from_curve[fs] * tip_local - reflected).norm(), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace hx::hand
