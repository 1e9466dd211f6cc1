// curve_query: first hit along a polyline, against hand-computed cases and a
// brute-force double-precision Möller–Trumbore reference over every triangle.
#include "hx/scene/curve_query.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>

#include "finger_arcs.h"

namespace hx::scene {
namespace {

std::string scene_path(const std::string& name) {
  const char* root = std::getenv("HX_SOURCE_DIR");
  return std::string(root != nullptr ? root : "/work/main") + "/config/scenes/" + name;
}

const SceneModel& small_model() {
  static const SceneModel model = load_scene(scene_path("small.yaml"));
  return model;
}

// Reference: every segment in curve order against every triangle (double).
CurveHit brute_force_first_hit(const SceneModel& model, const std::vector<Eigen::Vector3d>& world) {
  CurveHit best;
  for (std::size_t i = 0; i + 1 < world.size(); ++i) {
    const Eigen::Vector3d& a = world[i];
    const Eigen::Vector3d& b = world[i + 1];
    Eigen::AlignedBox3d segment_box(a.cwiseMin(b), a.cwiseMax(b));
    double best_s = 2.0;
    for (std::size_t c = 0; c < model.colliders.size(); ++c) {
      const Collider& collider = model.colliders[c];
      if (!collider.world_bounds.intersects(segment_box)) continue;
      for (std::size_t t = 0; t < collider.triangles.size(); ++t) {
        const auto& tri = collider.triangles[t];
        double s = 0.0;
        if (intersect_segment_triangle(a, b, collider.world_vertices[tri[0]].cast<double>(),
                                       collider.world_vertices[tri[1]].cast<double>(),
                                       collider.world_vertices[tri[2]].cast<double>(), s) &&
            s < best_s) {
          best_s = s;
          best.hit = true;
          best.segment = static_cast<int>(i);
          best.fraction = s;
          best.point_world = a + s * (b - a);
          best.collider_id = static_cast<int>(c);
          best.material_id = collider.material_id;
        }
      }
    }
    if (best.hit) return best;
  }
  return best;
}

TEST(IntersectSegmentTriangle, HandComputedHitAndMisses) {
  const Eigen::Vector3d v0(0, 0, 0), v1(1, 0, 0), v2(0, 1, 0);
  double s = -1.0;
  ASSERT_TRUE(intersect_segment_triangle({0.2, 0.2, 1.0}, {0.2, 0.2, -1.0}, v0, v1, v2, s));
  EXPECT_NEAR(s, 0.5, 1e-15);
  EXPECT_FALSE(intersect_segment_triangle({0.2, 0.2, 1.0}, {0.2, 0.2, 0.5}, v0, v1, v2, s));  // stops short
  EXPECT_FALSE(intersect_segment_triangle({0.8, 0.8, 1.0}, {0.8, 0.8, -1.0}, v0, v1, v2, s));  // outside
  EXPECT_FALSE(intersect_segment_triangle({0.2, 0.2, 1.0}, {0.3, 0.2, 1.0}, v0, v1, v2, s));   // parallel
}

TEST(CurveQuery, VerticalLineHitsBookTopAtZeroWithUpNormal) {
  const SceneModel& model = small_model();
  const CurveScene scene(model);
  CurveQueryWorkspace workspace(128);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 11; ++i) points.emplace_back(0.01, 0.02, 0.1 - 0.02 * i);  // z = 0.1 ... -0.1
  CurveView view{points.data(), points.size(), Eigen::Isometry3d::Identity()};
  CurveHit hit;
  ASSERT_TRUE(query_curve(scene, view, workspace, hit));
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.segment, 4);  // z from 0.02 to 0.0: the hit is at the segment's end
  EXPECT_NEAR(hit.fraction, 1.0, 1e-6);
  EXPECT_NEAR(hit.point_world.z(), 0.0, 1e-6);
  EXPECT_NEAR(hit.normal_world.z(), 1.0, 1e-9);
  EXPECT_EQ(model.colliders[hit.collider_id].name, "book");
  EXPECT_EQ(model.materials[hit.material_id].name, "paper");
}

TEST(CurveQuery, WorldFromCurveMovesTheCurveAndFarCurvesMiss) {
  const SceneModel& model = small_model();
  const CurveScene scene(model);
  CurveQueryWorkspace workspace(128);
  std::vector<Eigen::Vector3d> points = {{0, 0, 0.05}, {0, 0, -0.005}};
  CurveView view{points.data(), points.size(), Eigen::Isometry3d::Identity()};
  view.world_from_curve.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);  // lifted: stops 9.5 cm above the book
  CurveHit hit;
  ASSERT_TRUE(query_curve(scene, view, workspace, hit));
  EXPECT_FALSE(hit.hit);
  view.world_from_curve.translation() = Eigen::Vector3d(5.0, 0.0, 0.0);  // outside the scene bounds
  ASSERT_TRUE(query_curve(scene, view, workspace, hit));
  EXPECT_FALSE(hit.hit);
  // Too many points for the workspace: refused, not truncated.
  std::vector<Eigen::Vector3d> long_curve(200, Eigen::Vector3d::Zero());
  CurveView too_long{long_curve.data(), long_curve.size(), Eigen::Isometry3d::Identity()};
  EXPECT_FALSE(query_curve(scene, too_long, workspace, hit));
}

TEST(CurveQuery, FirstHitIsInCurveOrderNotNearestToStart) {
  // A curve that passes over the book, comes back and only then goes down
  // through it: the hit must be on the late segment, not the closest point.
  const SceneModel& model = small_model();
  const CurveScene scene(model);
  CurveQueryWorkspace workspace(16);
  std::vector<Eigen::Vector3d> points = {{0, 0, 0.01}, {0.5, 0.5, 0.3}, {0.05, 0.0, 0.02}, {0.05, 0.0, -0.01}};
  CurveView view{points.data(), points.size(), Eigen::Isometry3d::Identity()};
  CurveHit hit;
  ASSERT_TRUE(query_curve(scene, view, workspace, hit));
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.segment, 2);
  EXPECT_NEAR(hit.point_world.z(), 0.0, 1e-6);
}

// Randomized: finger arcs around the book and random polylines; every answer
// (hit or miss, segment, point, collider) agrees with the brute-force reference.
TEST(CurveQuery, AgreesWithBruteForceOnRandomCurves) {
  const SceneModel& model = small_model();
  const CurveScene scene(model);
  CurveQueryWorkspace workspace(128);
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 200; ++trial) {
    testing::HandCurves hand;
    testing::make_hand_curves(hand, rng, 128, 0.05 + 0.03 * unit(rng),
                              Eigen::Vector2d(0.4 * unit(rng), 0.3 * unit(rng)));
    std::array<CurveHit, kFingerCount> result;
    ASSERT_EQ(query_curves(scene, hand.views, workspace, result), 0);
    for (int f = 0; f < kFingerCount; ++f) {
      std::vector<Eigen::Vector3d> world;
      for (const auto& p : hand.local_points[f]) world.push_back(hand.views[f].world_from_curve * p);
      const CurveHit expected = brute_force_first_hit(model, world);
      ASSERT_EQ(result[f].hit, expected.hit) << "trial " << trial << " finger " << f;
      if (!expected.hit) {
        ++misses;
        continue;
      }
      ++hits;
      EXPECT_EQ(result[f].segment, expected.segment) << "trial " << trial << " finger " << f;
      EXPECT_LT((result[f].point_world - expected.point_world).norm(), 1e-5) << "trial " << trial;
      EXPECT_EQ(result[f].collider_id, expected.collider_id);
      EXPECT_EQ(result[f].material_id, expected.material_id);
      EXPECT_NEAR(result[f].normal_world.norm(), 1.0, 1e-9);
    }
  }
  // Random walks through the whole table region (many hits on the legs too).
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<Eigen::Vector3d> local(64);
    local[0] = Eigen::Vector3d(0.6 * unit(rng), 0.45 * unit(rng), -0.2 + 0.3 * unit(rng));
    for (std::size_t i = 1; i < local.size(); ++i) local[i] = local[i - 1] + 0.03 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    Eigen::Isometry3d world_from_curve = Eigen::Isometry3d::Identity();
    world_from_curve.linear() = Eigen::AngleAxisd(unit(rng), Eigen::Vector3d(unit(rng), unit(rng), 1).normalized()).toRotationMatrix();
    world_from_curve.translation() = Eigen::Vector3d(0.05 * unit(rng), 0.05 * unit(rng), 0.05 * unit(rng));
    CurveView view{local.data(), local.size(), world_from_curve};
    CurveHit hit;
    ASSERT_TRUE(query_curve(scene, view, workspace, hit));
    std::vector<Eigen::Vector3d> world;
    for (const auto& p : local) world.push_back(world_from_curve * p);
    const CurveHit expected = brute_force_first_hit(model, world);
    ASSERT_EQ(hit.hit, expected.hit) << "walk " << trial;
    if (!expected.hit) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_EQ(hit.segment, expected.segment) << "walk " << trial;
    EXPECT_LT((hit.point_world - expected.point_world).norm(), 1e-5) << "walk " << trial;
  }
  EXPECT_GT(hits, 400);
  EXPECT_GT(misses, 200);
  std::printf("reference comparison: %d hits, %d misses\n", hits, misses);
}

// The paper-scale scene (904k triangles, large house triangles in the
// occupancy grid): hands touching the book agree with the reference too.
TEST(CurveQuery, AgreesWithBruteForceOnPaperScaleSceneNearTheBook) {
  const SceneModel model = load_scene(scene_path("paper_scale.yaml"));
  const CurveScene scene(model);
  CurveQueryWorkspace workspace(128);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hits = 0;
  for (int trial = 0; trial < 30; ++trial) {
    testing::HandCurves hand;
    testing::make_hand_curves(hand, rng, 128, 0.045 + 0.02 * unit(rng),
                              Eigen::Vector2d(0.12 * unit(rng), 0.08 * unit(rng)));
    std::array<CurveHit, kFingerCount> result;
    ASSERT_EQ(query_curves(scene, hand.views, workspace, result), 0);
    for (int f = 0; f < kFingerCount; ++f) {
      std::vector<Eigen::Vector3d> world;
      for (const auto& p : hand.local_points[f]) world.push_back(hand.views[f].world_from_curve * p);
      const CurveHit expected = brute_force_first_hit(model, world);
      ASSERT_EQ(result[f].hit, expected.hit) << "trial " << trial << " finger " << f;
      if (!expected.hit) continue;
      ++hits;
      EXPECT_EQ(result[f].segment, expected.segment);
      EXPECT_LT((result[f].point_world - expected.point_world).norm(), 1e-5);
      EXPECT_EQ(result[f].collider_id, expected.collider_id);
    }
  }
  EXPECT_GT(hits, 60);
}

}  // namespace
}  // namespace hx::scene
