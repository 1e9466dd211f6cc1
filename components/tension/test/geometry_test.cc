#include "hx/tension/geometry.h"

#include <gtest/gtest.h>

#include <random>

#include "test_support.h"

namespace hx::tension {
namespace {

constexpr char kValidPlatform[] = R"(frame:
  half_width_x_m: 0.5
  half_width_y_m: 0.4
  half_width_z_m: 0.3
tension:
  min_n: 1.0
  max_n: 30.0
grasp_radius:
  min_m: 0.04
  max_m: 0.085
)";

// The shipped platform file loads and matches the documented values.
TEST(GeometryTest, LoadsPlatformFile) {
  const Geometry g = testing::platform_geometry();
  EXPECT_DOUBLE_EQ(g.half_width_x_m, 0.5);
  EXPECT_DOUBLE_EQ(g.tension_min_n, 1.0);
  EXPECT_DOUBLE_EQ(g.tension_max_n, 30.0);
  EXPECT_DOUBLE_EQ(g.grasp_radius_max_m, 0.085);
  const LengthEncoder encoder = load_length_encoder(hx::load_config(testing::platform_file()));
  EXPECT_EQ(encoder.counts_per_rev, 500);
  EXPECT_NEAR(encoder.length_quantum_m(), M_PI * 0.010 / 500.0, 1e-15);
}

// Anchors follow the paper's order A1..A8 (sec. 2.1).
TEST(GeometryTest, AnchorsInPaperOrder) {
  const Geometry g = load_geometry(hx::parse_config(kValidPlatform, "platform.yaml"));
  const double a = 0.5, b = 0.4, c = 0.3;
  const std::array<Eigen::Vector3d, kStringCount> expected = {
      Eigen::Vector3d(a, b, c),   Eigen::Vector3d(-a, b, c),  Eigen::Vector3d(a, -b, c),
      Eigen::Vector3d(a, -b, -c), Eigen::Vector3d(a, b, -c),  Eigen::Vector3d(-a, b, -c),
      Eigen::Vector3d(-a, -b, -c), Eigen::Vector3d(-a, -b, c)};
  for (int i = 0; i < kStringCount; ++i) {
    EXPECT_TRUE(g.frame_anchor[static_cast<std::size_t>(i)].isApprox(expected[static_cast<std::size_t>(i)]))
        << "anchor " << i + 1;
  }
}

// Bad values are rejected with file:line and the key.
TEST(GeometryTest, RejectsBadValuesWithFileAndLine) {
  std::string text = kValidPlatform;
  text.replace(text.find("max_n: 30.0"), 11, "max_n: 0.5");
  try {
    load_geometry(hx::parse_config(text, "platform.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const hx::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("platform.yaml:7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_n"), std::string::npos) << e.what();
  }
  std::string typo = kValidPlatform;
  typo.replace(typo.find("half_width_y_m"), 14, "half_width_yy_m");
  EXPECT_THROW(load_geometry(hx::parse_config(typo, "platform.yaml")), hx::ConfigError);
  std::string too_big = kValidPlatform;
  too_big.replace(too_big.find("max_m: 0.085"), 12, "max_m: 0.35");
  EXPECT_THROW(load_geometry(hx::parse_config(too_big, "platform.yaml")), hx::ConfigError);
}

// Hand-computed case: centre, identity, r = 0.05 in a unit-half-width cube.
TEST(GeometryTest, LengthsAtCentre) {
  const Geometry g = make_geometry(0.5, 0.5, 0.5, 1.0, 30.0, 0.04, 0.085);
  EffectorPose pose;
  pose.grasp_radius_m = 0.05;
  const auto points = attachment_points(g, pose);
  EXPECT_TRUE(points[0].isApprox(Eigen::Vector3d(0, 0, 0.05)));   // P1,2 = P + r k
  EXPECT_TRUE(points[2].isApprox(Eigen::Vector3d(0.05, 0, 0)));   // P3,4 = P + r i
  EXPECT_TRUE(points[4].isApprox(Eigen::Vector3d(0, 0, -0.05)));  // P5,6
  EXPECT_TRUE(points[6].isApprox(Eigen::Vector3d(-0.05, 0, 0)));  // P7,8
  const StringArray lengths = string_lengths(g, pose);
  // |(0.5, 0.5, 0.45)| for every string, by symmetry.
  const double expected = std::sqrt(0.25 + 0.25 + 0.45 * 0.45);
  for (double l : lengths) EXPECT_NEAR(l, expected, 1e-15);
}

// Random poses: the four points form a square of radius r centred on P
// (P5,6 = 2P - P1,2, P7,8 = 2P - P3,4, eq. 2 orthogonality).
TEST(GeometryTest, AttachmentPointsFormInscribedSquare) {
  const Geometry g = testing::platform_geometry();
  std::mt19937_64 rng(1);
  const testing::PoseSampler sampler;
  for (int n = 0; n < 1000; ++n) {
    const EffectorPose pose = sampler(g, rng);
    const auto p = attachment_points(g, pose);
    EXPECT_TRUE((p[4] - (2 * pose.position_m - p[0])).norm() < 1e-15);
    EXPECT_TRUE((p[6] - (2 * pose.position_m - p[2])).norm() < 1e-15);
    EXPECT_NEAR((p[0] - pose.position_m).norm(), pose.grasp_radius_m, 1e-15);
    EXPECT_NEAR((p[2] - pose.position_m).norm(), pose.grasp_radius_m, 1e-15);
    EXPECT_NEAR((p[4] - p[0]).dot(p[6] - p[2]), 0.0, 1e-15);  // eq. 2
    EXPECT_TRUE(pose_inside_frame(g, pose));
  }
}

}  // namespace
}  // namespace hx::tension
