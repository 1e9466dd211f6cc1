// hx::FrameTree against transforms composed by hand (Eigen), with a fixed
// seed for the random trees; every refusal; the file errors.
#include <gtest/gtest.h>

#include <random>

#include "hx/core/frames.h"

namespace hx {
namespace {

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  t.translation() << u(rng), u(rng), u(rng);
  return t;
}

double distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

TEST(FrameTree, ComposesAlongTheTreeAsByHand) {
  std::mt19937 rng(20261218);
  for (int trial = 0; trial < 200; ++trial) {
    // world -> platform -> effector -> palm, and world -> table beside it.
    const Eigen::Isometry3d wp = random_pose(rng), pe = random_pose(rng), ep = random_pose(rng), wt = random_pose(rng);
    FrameTree tree;
    tree.add("world", "platform", wp);
    tree.add("platform", "effector", pe);
    tree.add("effector", "palm", ep);
    tree.add("world", "table", wt);
    EXPECT_LT(distance(tree.get("world", "palm"), wp * pe * ep), 1e-12);
    EXPECT_LT(distance(tree.get("palm", "world"), (wp * pe * ep).inverse(Eigen::Isometry)), 1e-12);
    EXPECT_LT(distance(tree.get("table", "palm"), wt.inverse(Eigen::Isometry) * wp * pe * ep), 1e-12);
    EXPECT_LT(distance(tree.get("effector", "effector"), Eigen::Isometry3d::Identity()), 0.0 + 1e-15);
    // A point through two paths lands at the same place.
    const Eigen::Vector3d p(0.1, -0.2, 0.3);
    EXPECT_LT((tree.get("world", "effector") * p - tree.get("world", "platform") * (pe * p)).norm(), 1e-12);
  }
}

TEST(FrameTree, RollPitchYawAreTheFilesAngles) {
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(4, -6, 30), Eigen::Vector3d(0, 0, -90), Eigen::Vector3d(170, 45, -135)}) {
    const FrameTree tree = load_frame_tree(parse_config(
        "transforms:\n  - {parent: a, child: b, position: [0, 0, 0], rpy_deg: [" + std::to_string(rpy.x()) + ", " +
            std::to_string(rpy.y()) + ", " + std::to_string(rpy.z()) + "]}\n",
        "frames.yaml"));
    EXPECT_LT((rpy_deg(tree.get("a", "b").linear()) - rpy).norm(), 1e-9) << rpy.transpose();
  }
}

TEST(FrameTree, ListsFramesParentsFirstAndSaysWhatIsNotConnected) {
  FrameTree tree;
  tree.add("effector", "palm", Eigen::Isometry3d::Identity());
  tree.add("world", "platform", Eigen::Isometry3d::Identity());
  EXPECT_EQ(tree.frames(), (std::vector<std::string>{"effector", "world", "palm", "platform"}));
  EXPECT_FALSE(tree.find("world", "palm").has_value());  // effector_from_platform is the moving one
  EXPECT_FALSE(tree.find("world", "nowhere").has_value());
  try {
    tree.get("world", "palm");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'world' and 'palm' are not connected"), std::string::npos) << e.what();
  }
}

TEST(FrameTree, RefusesWhatIsNotATree) {
  FrameTree tree;
  tree.add("world", "platform", Eigen::Isometry3d::Identity());
  tree.add("platform", "effector", Eigen::Isometry3d::Identity());
  auto refused = [&](const std::string& parent, const std::string& child, const Eigen::Isometry3d& t,
                     const std::string& words) {
    try {
      tree.add(parent, child, t);
      ADD_FAILURE() << parent << "_from_" << child << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const Eigen::Isometry3d id = Eigen::Isometry3d::Identity();
  refused("effector", "world", id, "effector_from_world: closes a cycle");
  refused("world", "effector", id, "'effector' has a parent already ('platform')");
  refused("palm", "palm", id, "its own parent");
  refused("", "palm", id, "1 to 31 characters");
  refused("effector", std::string(32, 'x'), id, "1 to 31 characters");
  Eigen::Isometry3d nan = id;
  nan.translation().x() = std::nan("");
  refused("effector", "palm", nan, "not finite");
  Eigen::Isometry3d scaled = id;
  scaled.linear() *= 2.0;
  refused("effector", "palm", scaled, "not a rotation");
  Eigen::Isometry3d mirrored = id;
  mirrored.linear()(0, 0) = -1.0;
  refused("effector", "palm", mirrored, "not a rotation");
  EXPECT_EQ(tree.transforms().size(), 2u) << "a refused transform is not added";
}

TEST(FrameTree, TheFileGivesTheTreeAndItsErrorsNameTheLine) {
  const FrameTree tree = load_frame_tree(parse_config(
      "transforms:\n"
      "  - {parent: world, child: platform, position: [0, 0, 0.25], rpy_deg: [0, 0, 90]}\n"
      "  - {parent: effector, child: palm, position: [0.01, 0, 0]}\n",
      "frames.yaml"));
  const Eigen::Vector3d p = tree.get("world", "platform") * Eigen::Vector3d(1, 0, 0);
  EXPECT_LT((p - Eigen::Vector3d(0, 1, 0.25)).norm(), 1e-12);
  EXPECT_LT((tree.get("effector", "palm").translation() - Eigen::Vector3d(0.01, 0, 0)).norm(), 1e-15);
  auto error_of = [](const std::string& text) {
    try {
      load_frame_tree(parse_config(text, "frames.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error_of("transforms:\n  - {parent: world, child: platform, position: [0, 0]}\n").find("frames.yaml:2"),
            std::string::npos);
  const std::string nan = error_of("transforms:\n  - parent: world\n    child: platform\n    position: [0, .nan, 0]\n");
  EXPECT_NE(nan.find("frames.yaml:4"), std::string::npos) << nan;
  EXPECT_NE(nan.find("expected a finite number"), std::string::npos) << nan;
  const std::string twice = error_of(
      "transforms:\n  - {parent: world, child: platform, position: [0, 0, 0]}\n"
      "  - {parent: table, child: platform, position: [0, 0, 0]}\n");
  EXPECT_NE(twice.find("frames.yaml:3"), std::string::npos) << twice;
  EXPECT_NE(twice.find("has a parent already"), std::string::npos) << twice;
  EXPECT_NE(error_of("transforms:\n  - {parent: world, child: platform, position: [0, 0, 0], scale: 2}\n").find("scale"),
            std::string::npos);
  EXPECT_NE(error_of("frames: []\n").find("frames"), std::string::npos);
}

}  // namespace
}  // namespace hx
