// hand_model_test: the DH model loads from config/hand/right.yaml with the
// cited segment ratios, its hash tracks every change, and config errors name file:line.
#include "hx/hand/hand_model.h"

#include "hx/core/config.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hx::hand {
namespace {

HandModel load_right() { return load_hand_model_file(hx_source_path("config/hand/right.yaml")); }

TEST(HandModel, SegmentLengthsAreBuchholzRatiosTimesHandLength) {
  const HandModel model = load_right();
  EXPECT_DOUBLE_EQ(model.hand_length_m(), 0.19);
  EXPECT_EQ(model.side(), Side::right);
  // index proximal 0.265, middle 0.143, distal 0.097 (Buchholz et al. 1992).
  const FingerModel& index = model.finger(kIndex);
  ASSERT_EQ(index.joints.size(), 4u);
  EXPECT_NEAR(index.joints[1].a_m, 0.265 * 0.19, 1e-12);
  EXPECT_NEAR(index.joints[2].a_m, 0.143 * 0.19, 1e-12);
  EXPECT_NEAR(index.joints[3].a_m, 0.097 * 0.19, 1e-12);
  EXPECT_NEAR(model.finger_length_m(kIndex), (0.265 + 0.143 + 0.097) * 0.19, 1e-12);
  EXPECT_NEAR(model.finger_length_m(kThumb), (0.196 + 0.158) * 0.19, 1e-12);
}

TEST(HandModel, FirstDrivenJointFollowsTheSensedJoints) {
  const HandModel model = load_right();
  EXPECT_EQ(model.finger(kThumb).first_driven, 2);  // after CMC abduction + CMC flex
  for (int f = kIndex; f <= kLittle; ++f) EXPECT_EQ(model.finger(f).first_driven, 1);  // after MCP abduction
}

TEST(HandModel, PowerGraspCouplingDipIsTwoThirdsPip) {
  const HandModel model = load_right();
  for (int f = kIndex; f <= kLittle; ++f) {
    const auto& j = model.finger(f).joints;
    EXPECT_NEAR(j[3].angle_at_bend1_rad / j[2].angle_at_bend1_rad, 2.0 / 3.0, 2e-3) << finger_name(f);
  }
}

TEST(HandModel, HashChangesWithEveryParameterAndSide) {
  const HandModel model = load_right();
  EXPECT_EQ(model.hash(), load_right().hash());
  EXPECT_NE(model.hash(), mirrored(model).hash());
  EXPECT_EQ(model.hash(), mirrored(mirrored(model)).hash());
  std::array<FingerModel, kFingerCount> fingers;
  for (int f = 0; f < kFingerCount; ++f) fingers[static_cast<std::size_t>(f)] = model.finger(f);
  fingers[kRing].joints[2].a_m += 1e-9;
  EXPECT_NE(HandModel(Side::right, model.hand_length_m(), fingers).hash(), model.hash());
}

TEST(HandModel, MirrorXIsAProperRigidTransformAndAnInvolution) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  t.translation() << 0.1, -0.2, 0.3;
  const Eigen::Isometry3d m = mirror_x(t);
  EXPECT_NEAR(m.linear().determinant(), 1.0, 1e-12);
  const Eigen::Matrix3d s = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  EXPECT_TRUE(m.linear().isApprox(s * t.linear() * s, 1e-15));
  EXPECT_TRUE(mirror_x(m).isApprox(t, 1e-15));
  // A point: mirror(T) (S p) == S (T p).
  const Eigen::Vector3d p(0.3, 0.1, -0.4);
  EXPECT_TRUE((m * (s * p)).isApprox(s * (t * p), 1e-14));
}

std::string error_of(const std::string& yaml) {
  try {
    load_hand_model(parse_config(yaml, "hand.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kOneFinger =
    "    wrist_from_base: {xyz_ratio: [0, 0.4, 0], rpy_deg: [0, 0, 90]}\n"
    "    joints:\n"
    "      - {name: abd, sensed: abduction, a_ratio: 0, alpha_deg: -90, range_deg: [-15, 15]}\n"
    "      - {name: mcp, driven_deg: [0, 80], a_ratio: 0.3, range_deg: [0, 90]}\n";

std::string hand_yaml(const std::string& thumb_joint_line) {
  std::string text = "hand_length_m: 0.19\nfingers:\n";
  for (const char* name : {"thumb", "index", "middle", "ring", "little"}) {
    text += std::string("  ") + name + ":\n" + kOneFinger;
    if (std::string(name) == "thumb") text += thumb_joint_line;
  }
  return text;
}

TEST(HandModel, ConfigErrorsNameFileLineAndValue) {
  EXPECT_TRUE(error_of(hand_yaml("")).empty());
  const std::string out_of_range =
      error_of(hand_yaml("      - {name: pip, driven_deg: [0, 120], a_ratio: 0.1, range_deg: [0, 110]}\n"));
  EXPECT_NE(out_of_range.find("hand.yaml:8:"), std::string::npos) << out_of_range;
  EXPECT_NE(out_of_range.find("120"), std::string::npos) << out_of_range;
  const std::string sensed_after =
      error_of(hand_yaml("      - {name: x, sensed: abduction, a_ratio: 0, range_deg: [0, 1]}\n"));
  EXPECT_NE(sensed_after.find("hand.yaml:8:"), std::string::npos) << sensed_after;
  const std::string bad_input =
      error_of(hand_yaml("      - {name: x, sensed: wrist, a_ratio: 0, range_deg: [0, 1]}\n"));
  EXPECT_NE(bad_input.find("'wrist'"), std::string::npos) << bad_input;
  EXPECT_NE(error_of("hand_length_m: 2.0\nfingers: {}\n").find("hand.yaml:1:"), std::string::npos);
  EXPECT_NE(error_of("hand_length_m: 0.19\nside: left\nfingers: {}\n").find("hand.yaml:2:"), std::string::npos);
}

}  // namespace
}  // namespace hx::hand
