// analytic_world_test: exact segment–box / segment–half-space entry against a
// dense marching reference, closest-surface queries, first hit along a curve.
#include "hx/lookup/analytic_world.h"

#include "hx/core/config.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <random>

namespace hx::lookup {
namespace {

bool inside(const BoxSolid& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = box.world_from_box.inverse() * p;
  return (q.array().abs() <= box.half_extents_m.array()).all();
}

BoxSolid random_box(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BoxSolid box;
  box.world_from_box.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  box.world_from_box.translation() << 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng);
  box.half_extents_m << 0.02 + 0.05 * std::abs(u(rng)), 0.02 + 0.05 * std::abs(u(rng)), 0.01 + 0.05 * std::abs(u(rng));
  return box;
}

TEST(AnalyticWorld, AxisAlignedBoxHandCase) {
  BoxSolid box;  // centred, half 0.05
  const SegmentEntry e = intersect_segment(box, Eigen::Vector3d(-0.1, 0, 0), Eigen::Vector3d(0.1, 0, 0));
  ASSERT_TRUE(e.hit);
  EXPECT_DOUBLE_EQ(e.t, 0.25);
  EXPECT_TRUE(e.normal.isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_FALSE(intersect_segment(box, Eigen::Vector3d(-0.1, 0.06, 0), Eigen::Vector3d(0.1, 0.06, 0)).hit);
  EXPECT_FALSE(intersect_segment(box, Eigen::Vector3d(-0.2, 0, 0), Eigen::Vector3d(-0.06, 0, 0)).hit);
  const SegmentEntry start_inside = intersect_segment(box, Eigen::Vector3d(0.04, 0, 0), Eigen::Vector3d(0.2, 0, 0));
  EXPECT_TRUE(start_inside.hit);
  EXPECT_EQ(start_inside.t, 0.0);
}

TEST(AnalyticWorld, RandomSegmentBoxEntryMatchesDenseMarching) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  int hits = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const BoxSolid box = random_box(rng);
    const Eigen::Vector3d p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng));
    const SegmentEntry e = intersect_segment(box, p0, p1);
    constexpr int kSteps = 20000;
    int first = -1;
    for (int i = 0; i <= kSteps && first < 0; ++i) {
      if (inside(box, p0 + (static_cast<double>(i) / kSteps) * (p1 - p0))) first = i;
    }
    if (first < 0) {
      EXPECT_FALSE(e.hit) << trial;  // could only miss a sliver thinner than one step
      continue;
    }
    ++hits;
    ASSERT_TRUE(e.hit) << trial;
    EXPECT_NEAR(e.t, static_cast<double>(first) / kSteps, 1.0 / kSteps + 1e-12) << trial;
    if (e.t > 0.0) {  // the entry point lies on the face with that outward normal
      const Eigen::Vector3d p = p0 + e.t * (p1 - p0);
      EXPECT_LT(e.normal.dot(p1 - p0), 0.0);
      const Eigen::Vector3d q = box.world_from_box.inverse() * p;
      const Eigen::Vector3d nb = box.world_from_box.linear().transpose() * e.normal;
      int axis = 0;
      nb.cwiseAbs().maxCoeff(&axis);
      EXPECT_NEAR(std::abs(q[axis]), box.half_extents_m[axis], 1e-12);
    }
  }
  EXPECT_GT(hits, 20);
}

TEST(AnalyticWorld, HalfSpaceCrossing) {
  HalfSpaceSolid floor;  // z <= 0
  const SegmentEntry e = intersect_segment(floor, Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0, 0, -0.1));
  ASSERT_TRUE(e.hit);
  EXPECT_DOUBLE_EQ(e.t, 0.75);
  EXPECT_FALSE(intersect_segment(floor, Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(1, 0, 0.1)).hit);
}

TEST(AnalyticWorld, ClosestSurfaceIsNoFartherThanAnySurfaceSample) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  AnalyticWorld world;
  world.boxes.push_back(random_box(rng));
  const BoxSolid& box = world.boxes[0];
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d p(0.15 * u(rng), 0.15 * u(rng), 0.15 * u(rng));
    const SurfaceQuery q = world.closest_surface(p);
    EXPECT_EQ(q.inside, inside(box, p));
    EXPECT_NEAR((q.surface_point_world - p).norm(), q.distance_m, 1e-12);
    for (int s = 0; s < 500; ++s) {  // random points on the box surface
      Eigen::Vector3d local(u(rng), u(rng), u(rng));
      const int axis = s % 3;
      local[axis] = local[axis] >= 0 ? 1.0 : -1.0;
      const Eigen::Vector3d sample = box.world_from_box * local.cwiseProduct(box.half_extents_m);
      EXPECT_LE(q.distance_m, (sample - p).norm() + 1e-12);
    }
  }
}

TEST(AnalyticWorld, CastCurvesReportsTheFirstHitAlongTheCurve) {
  LookupTables tables;
  for (auto& c : tables.fingers) {
    for (int v = 0; v <= 10; ++v) c.points_curve.emplace_back(0.01 * v, 0.0, 0.0);
    c.attribute_names = {"bend"};
    for (int v = 0; v <= 10; ++v) c.attributes.push_back(v / 10.0);
  }
  AnalyticWorld world;
  BoxSolid near_box, far_box;
  near_box.half_extents_m = Eigen::Vector3d::Constant(0.005);
  near_box.world_from_box.translation() << 0.065, 0, 0;  // entered at x = 0.06
  near_box.material_id = 3;
  far_box = near_box;
  far_box.world_from_box.translation() << 0.02, 0, 0;  // entered at x = 0.015
  far_box.material_id = 4;
  world.boxes = {near_box, far_box};
  CurveFrames frames;
  frames.fill(Eigen::Isometry3d::Identity());
  frames[1].translation() << 0, 1.0, 0;  // finger 1 misses everything
  CurveHits hits;
  world.cast_curves(tables, frames, hits);
  EXPECT_TRUE(hits[0].hit);
  EXPECT_EQ(hits[0].material_id, 4);
  EXPECT_EQ(hits[0].segment, 1);
  EXPECT_NEAR(hits[0].fraction, 0.5, 1e-12);  // middle of segment 1 (x = 0.015)
  EXPECT_NEAR(hits[0].point_world.x(), 0.015, 1e-12);
  EXPECT_TRUE(hits[0].normal_world.isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_FALSE(hits[1].hit);
}

// The scene file of hx_analytic_scene: sizes, materials and a pose by hand.
TEST(AnalyticWorld, SceneFileLoadsTheBookOnTheTable) {
  const AnalyticScene scene = load_analytic_scene_file(hx_source_path("config/scenes/analytic_book.yaml"));
  ASSERT_EQ(scene.world.boxes.size(), 2u);
  ASSERT_EQ(scene.box_names[1], "book");
  const BoxSolid& book = scene.world.boxes[1];
  EXPECT_NEAR(2 * book.half_extents_m.x(), 0.17, 1e-12);
  EXPECT_NEAR(2 * book.half_extents_m.y(), 0.24, 1e-12);
  EXPECT_NEAR(2 * book.half_extents_m.z(), 0.03, 1e-12);
  EXPECT_EQ(scene.materials[static_cast<std::size_t>(book.material_id)].name, "book");
  // The book lies on the table: its bottom face is the table's top face.
  const BoxSolid& table = scene.world.boxes[0];
  EXPECT_NEAR(book.world_from_box.translation().z() - book.half_extents_m.z(),
              table.world_from_box.translation().z() + table.half_extents_m.z(), 1e-12);
  // rpy_deg: yaw 90 deg turns x into y.
  const Eigen::Isometry3d pose =
      load_pose(parse_config("position: [1, 2, 3]\nrpy_deg: [0, 0, 90]\n", "pose.yaml"));
  EXPECT_TRUE((pose.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(AnalyticWorld, SceneFileErrorsNameFileAndLine) {
  const std::string text =
      "materials:\n  - {name: wood, stiffness: 1.0}\nboxes:\n  - name: b\n    pose: {position: [0, 0, 0]}\n"
      "    size_m: [0.1, 0.1, 0.1]\n    material: steel\n";
  try {
    load_analytic_scene(parse_config(text, "scene.yaml"));
    FAIL() << "an unknown material must be rejected";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.yaml:7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("steel"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hx::lookup
