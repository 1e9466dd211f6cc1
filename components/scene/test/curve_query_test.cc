// curve_query: first hit along a polyline, against hand-computed cases and a
// brute-force double-precision Möller–Trumbore reference over every triangle.
#include "hx/scene/curve_query.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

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


// Curves against moving boxes (hx_world's objects) against brute force: each
// box's 12 triangles, Möller–Trumbore per segment in curve order. Random
// oriented boxes and random polylines (fixed seed), none starting inside a box.
std::array<Eigen::Vector3d, 8> box_corners(const MovingBox& b) {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i)
    c[static_cast<std::size_t>(i)] =
        b.world_from_box * Eigen::Vector3d((i & 1 ? 1 : -1) * b.half_size_m.x(), (i & 2 ? 1 : -1) * b.half_size_m.y(),
                                           (i & 4 ? 1 : -1) * b.half_size_m.z());
  return c;
}

/// A random polyline of 24 points within about 0.3 m of the origin: in two
/// trials of three it drifts toward the origin (where the objects are: hits),
/// in the third anywhere (misses).
std::vector<Eigen::Vector3d> random_polyline(std::mt19937& rng, int trial) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> local(24);
  Eigen::Vector3d p = 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  const Eigen::Vector3d drift = (trial % 3 == 0 ? 0.04 * Eigen::Vector3d(u(rng), u(rng), u(rng))
                                                : Eigen::Vector3d(-0.035 * p.normalized()));
  for (auto& q : local) {
    q = p;
    p += drift + 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
  return local;
}

/// query_curve_boxes of `local` against `objects` (object k of material k + 1)
/// against a brute-force answer (`expected`: a hit at `segment`, `s`, on
/// `object`): the same hit or miss, segment, fraction (1e-9), object and
/// material, no collider, a unit normal facing the segment's start. False
/// when hit and miss disagree (the rest is then not comparable).
bool agrees_with_brute_force(const std::vector<Eigen::Vector3d>& local, const std::vector<MovingBox>& objects,
                             bool expected, int segment, double s, int object, CurveHit& hit) {
  CurveView view;
  view.local_points = local.data();
  view.point_count = local.size();
  hit = CurveHit{};
  query_curve_boxes(view, objects.data(), objects.size(), hit);
  EXPECT_EQ(hit.hit, expected);
  if (hit.hit != expected) return false;
  if (!expected) return true;
  EXPECT_EQ(hit.segment, segment);
  EXPECT_NEAR(hit.fraction, s, 1e-9);
  EXPECT_EQ(hit.object_index, object);
  EXPECT_EQ(hit.material_id, object + 1);
  EXPECT_EQ(hit.collider_id, -1);
  const Eigen::Vector3d direction = local[static_cast<std::size_t>(segment) + 1] - local[static_cast<std::size_t>(segment)];
  EXPECT_LT(hit.normal_world.dot(direction), 0.0) << "the normal faces the segment's start";
  EXPECT_NEAR(hit.normal_world.norm(), 1.0, 1e-12);
  return true;
}

/// The first (segment, s) of `points` meeting any box's triangles; false when none does.
bool brute_force_boxes(const std::vector<Eigen::Vector3d>& points, const std::vector<MovingBox>& boxes, int& segment,
                       double& s_out, int& box_out) {
  static const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    double best = 2.0;
    int best_box = -1;
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const auto c = box_corners(boxes[k]);
      for (const auto& f : faces)
        for (const auto& tri : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
          double s = 0.0;
          if (intersect_segment_triangle(points[i], points[i + 1], c[static_cast<std::size_t>(tri[0])],
                                         c[static_cast<std::size_t>(tri[1])], c[static_cast<std::size_t>(tri[2])], s) &&
              s < best) {
            best = s;
            best_box = static_cast<int>(k);
          }
        }
    }
    if (best_box >= 0) {
      segment = static_cast<int>(i);
      s_out = best;
      box_out = best_box;
      return true;
    }
  }
  return false;
}

TEST(CurveQueryBoxes, AgreesWithBruteForceOnRandomBoxesAndCurves) {
  std::mt19937 rng(2712);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<MovingBox> boxes(1 + trial % 4);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      MovingBox& b = boxes[k];
      const Eigen::Vector3d size(0.04 + 0.1 * (u(rng) + 1.0), 0.04 + 0.1 * (u(rng) + 1.0), 0.04 + 0.1 * (u(rng) + 1.0));
      b.place(Eigen::Translation3d(0.15 * Eigen::Vector3d(u(rng), u(rng), u(rng))) *
                  Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()),
              size);
      b.material_id = static_cast<int>(k) + 1;
      b.object_index = static_cast<int>(k);
    }
    const std::vector<Eigen::Vector3d> local = random_polyline(rng, trial);
    bool starts_inside = false;
    for (const MovingBox& b : boxes)
      starts_inside |= ((b.box_from_world * local[0]).cwiseAbs().array() <= b.half_size_m.array()).all();
    if (starts_inside) continue;
    int segment = -1, box = -1;
    double s = 0.0;
    const bool expected = brute_force_boxes(local, boxes, segment, s, box);
    CurveHit hit;
    ASSERT_TRUE(agrees_with_brute_force(local, boxes, expected, segment, s, box, hit)) << "trial " << trial;
    if (!expected) {
      ++misses;
      continue;
    }
    ++hits;
    // The hit point is on the box's surface: on a face, inside the others' bounds.
    const Eigen::Vector3d q = boxes[static_cast<std::size_t>(box)].box_from_world * hit.point_world;
    const Eigen::Vector3d h = boxes[static_cast<std::size_t>(box)].half_size_m;
    EXPECT_NEAR((q.cwiseAbs() - h).maxCoeff(), 0.0, 1e-9) << "trial " << trial;
  }
  std::printf("[curve boxes] %d hits, %d misses agreed with brute force\n", hits, misses);
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 50);
}

TEST(CurveQueryBoxes, ABoxBeforeTheStaticHitReplacesItOneAfterDoesNot) {
  // A straight curve along +x from x = -0.5: a box centred at x = 0 (faces at +-0.05).
  std::vector<Eigen::Vector3d> local;
  for (int i = 0; i <= 10; ++i) local.emplace_back(-0.5 + 0.1 * i, 0.0, 0.0);
  CurveView view;
  view.local_points = local.data();
  view.point_count = local.size();
  MovingBox box;
  box.place(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.1, 0.1, 0.1));
  box.material_id = 7;
  box.object_index = 2;
  CurveHit later;  // the static scene hit at x = 0.25 (segment 7, s = 0.5)
  later.hit = true;
  later.segment = 7;
  later.fraction = 0.5;
  later.collider_id = 4;
  CurveHit h = later;
  query_curve_boxes(view, &box, 1, h);
  EXPECT_EQ(h.segment, 4);  // x from -0.1 to 0: enters at -0.05, s = 0.5
  EXPECT_NEAR(h.fraction, 0.5, 1e-12);
  EXPECT_TRUE(h.point_world.isApprox(Eigen::Vector3d(-0.05, 0.0, 0.0), 1e-12));
  EXPECT_TRUE(h.normal_world.isApprox(Eigen::Vector3d(-1.0, 0.0, 0.0), 1e-12));
  EXPECT_EQ(h.object_index, 2);
  EXPECT_EQ(h.material_id, 7);
  EXPECT_EQ(h.collider_id, -1);
  CurveHit earlier = later;  // the static scene at x = -0.35 (segment 1, s = 0.5): the box comes later
  earlier.segment = 1;
  h = earlier;
  query_curve_boxes(view, &box, 1, h);
  EXPECT_EQ(h.segment, 1);
  EXPECT_EQ(h.collider_id, 4);
  EXPECT_EQ(h.object_index, -1);
  box.place(Eigen::Translation3d(-0.5, 0.0, 0.0) * Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.1, 0.1, 0.1));  // the curve starts inside
  h = CurveHit{};
  query_curve_boxes(view, &box, 1, h);
  EXPECT_TRUE(h.hit);
  EXPECT_EQ(h.segment, 0);
  EXPECT_EQ(h.fraction, 0.0);
  box.place(Eigen::Translation3d(0.0, 0.3, 0.0) * Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.1, 0.1, 0.1));  // beside it: a miss
  h = CurveHit{};
  query_curve_boxes(view, &box, 1, h);
  EXPECT_FALSE(h.hit);
}

// Cylinders against an independent reference: no quadratic, only the
// inside test |q.xy| <= r, |q.z| <= h/2 in the cylinder's frame, sampled
// densely along each segment in curve order and the first inside sample's
// crossing bisected to 1e-13. Random upright-in-their-frame cylinders at
// random orientations (fixed seed), polylines not starting inside one.
bool inside_cylinder(const MovingBox& c, const Eigen::Vector3d& world_point) {
  const Eigen::Vector3d q = c.box_from_world * world_point;
  return q.head<2>().norm() <= c.half_size_m.x() && std::abs(q.z()) <= c.half_size_m.z();
}

bool brute_force_cylinders(const std::vector<Eigen::Vector3d>& points, const std::vector<MovingBox>& cylinders,
                           int& segment, double& s_out, int& object_out) {
  constexpr int kSamples = 4000;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector3d a = points[i], d = points[i + 1] - points[i];
    for (int j = 1; j <= kSamples; ++j) {
      const double s = static_cast<double>(j) / kSamples;
      for (std::size_t k = 0; k < cylinders.size(); ++k) {
        if (!inside_cylinder(cylinders[k], a + s * d)) continue;
        double lo = static_cast<double>(j - 1) / kSamples, hi = s;  // outside at lo (no earlier sample was inside)
        while (hi - lo > 1e-13) {
          const double mid = 0.5 * (lo + hi);
          (inside_cylinder(cylinders[k], a + mid * d) ? hi : lo) = mid;
        }
        segment = static_cast<int>(i);
        s_out = hi;
        object_out = static_cast<int>(k);
        return true;
      }
    }
  }
  return false;
}

TEST(CurveQueryCylinders, AgreesWithBruteForceOnRandomCylindersAndCurves) {
  std::mt19937 rng(2713);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0, side = 0, cap = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<MovingBox> cylinders(1 + trial % 3);
    for (std::size_t k = 0; k < cylinders.size(); ++k) {
      const double r = 0.02 + 0.05 * (u(rng) + 1.0), h = 0.04 + 0.1 * (u(rng) + 1.0);
      cylinders[k].place(Eigen::Translation3d(0.15 * Eigen::Vector3d(u(rng), u(rng), u(rng))) *
                             Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()),
                         Eigen::Vector3d(2 * r, 2 * r, h), true);
      cylinders[k].material_id = static_cast<int>(k) + 1;
      cylinders[k].object_index = static_cast<int>(k);
    }
    const std::vector<Eigen::Vector3d> local = random_polyline(rng, trial);
    bool starts_inside = false;
    for (const MovingBox& c : cylinders) starts_inside |= inside_cylinder(c, local[0]);
    if (starts_inside) continue;
    int segment = -1, object = -1;
    double s = 0.0;
    const bool expected = brute_force_cylinders(local, cylinders, segment, s, object);
    CurveHit hit;
    ASSERT_TRUE(agrees_with_brute_force(local, cylinders, expected, segment, s, object, hit)) << "trial " << trial;
    if (!expected) {
      ++misses;
      continue;
    }
    ++hits;
    // On the surface: on the side (radial normal) or on a cap (axial normal).
    const MovingBox& c = cylinders[static_cast<std::size_t>(object)];
    const Eigen::Vector3d q = c.box_from_world * hit.point_world;
    const Eigen::Vector3d n = c.box_from_world.linear() * hit.normal_world;
    if (std::abs(n.z()) > 0.5) {
      ++cap;
      EXPECT_NEAR(std::abs(q.z()), c.half_size_m.z(), 1e-9) << "trial " << trial;
      EXPECT_LE(q.head<2>().norm(), c.half_size_m.x() + 1e-9);
    } else {
      ++side;
      EXPECT_NEAR(q.head<2>().norm(), c.half_size_m.x(), 1e-9) << "trial " << trial;
      EXPECT_NEAR(n.z(), 0.0, 1e-12);
      EXPECT_NEAR(n.head<2>().dot(q.head<2>().normalized()), 1.0, 1e-9) << "radial";
      EXPECT_LE(std::abs(q.z()), c.half_size_m.z() + 1e-9);
    }
  }
  std::printf("[curve cylinders] %d hits (%d side, %d cap), %d misses agreed with brute force\n", hits, side, cap, misses);
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 50);
  EXPECT_GT(side, 20);
  EXPECT_GT(cap, 10);
}

TEST(CurveQueryCylinders, StartingInsideLeavesThroughTheNearestSurface) {
  MovingBox c;
  c.place(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.12, 0.12, 0.1), true);
  double s = 1.0;
  Eigen::Vector3d n;
  ASSERT_TRUE(intersect_segment_cylinder(Eigen::Vector3d(0.055, 0, 0), Eigen::Vector3d(1, 0, 0), c, s, n));
  EXPECT_EQ(s, 0.0);
  EXPECT_TRUE(n.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));  // 5 mm to the side, 50 mm to a cap
  ASSERT_TRUE(intersect_segment_cylinder(Eigen::Vector3d(0, 0.01, -0.048), Eigen::Vector3d(1, 0, 0), c, s, n));
  EXPECT_TRUE(n.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  // Along the axis from above: the top cap; parallel to the axis beside it: a miss.
  ASSERT_TRUE(intersect_segment_cylinder(Eigen::Vector3d(0, 0, 0.15), Eigen::Vector3d(0, 0, -0.15), c, s, n));
  EXPECT_NEAR(s, 1.0 / 3.0, 1e-12);
  EXPECT_TRUE(n.isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  EXPECT_FALSE(intersect_segment_cylinder(Eigen::Vector3d(0.07, 0, 0.15), Eigen::Vector3d(0.07, 0, -0.15), c, s, n));
}

}  // namespace
}  // namespace hx::scene
