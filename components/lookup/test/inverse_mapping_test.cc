// inverse_mapping_test: γ from hits (hand cases), closest point vs brute
// force, and the accuracy of F⁻¹ from the sampled curve with and without
// refinement against random reachable targets F(β) (fixed seeds).
#include "hx/lookup/inverse_mapping.h"

#include "hx/core/config.h"
#include "hx/lookup/analytic_world.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace hx::lookup {
namespace {

hand::HandModel load_right() { return hand::load_hand_model_file(hx_source_path("config/hand/right.yaml")); }

TEST(InverseMapping, BendFromHitInterpolatesTheVertexAttribute) {
  FingerCurve c;
  c.points_curve.resize(3, Eigen::Vector3d::Zero());
  c.attribute_names = {"bend"};
  c.attributes = {0.0, 0.5, 1.0};
  EXPECT_DOUBLE_EQ(bend_from_hit(c, 0, 0.5), 0.25);
  EXPECT_DOUBLE_EQ(bend_from_hit(c, 1, 0.2), 0.6);
  EXPECT_DOUBLE_EQ(bend_from_hit(c, 1, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(bend_from_hit(c, 7, 0.5), 0.75);  // clamped segment
}

TEST(InverseMapping, ClosestPointMatchesDensePolylineSampling) {
  const hand::HandModel model = load_right();
  LookupOptions options;
  options.samples = 32;
  const LookupTables tables = build_lookup_tables(model, options);
  const FingerCurve& c = tables.fingers[hand::kMiddle];
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const CurvePoint cp = closest_point_on_curve(c, p);
    double best = 1e9;
    for (int s = 0; s < c.segment_count(); ++s) {
      for (int k = 0; k <= 1000; ++k) {
        const Eigen::Vector3d q = c.points_curve[static_cast<std::size_t>(s)] +
            (k / 1000.0) * (c.points_curve[static_cast<std::size_t>(s + 1)] - c.points_curve[static_cast<std::size_t>(s)]);
        best = std::min(best, (q - p).norm());
      }
    }
    EXPECT_LE(cp.distance_m, best + 1e-12);
    EXPECT_GE(cp.distance_m, best - 1e-5);
  }
}

struct SamplingBound {
  double max_chord_m = 0.0;     // spatial resolution (paper: ≈1.7 mm)
  double max_sagitta_m = 0.0;   // max chord-to-arc deviation
};

SamplingBound sampling_bound(const hand::HandModel& model, const LookupTables& tables) {
  SamplingBound b;
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const FingerCurve& c = tables.fingers[static_cast<std::size_t>(f)];
    for (int s = 0; s < c.segment_count(); ++s) {
      const Eigen::Vector3d a = c.points_curve[static_cast<std::size_t>(s)];
      const Eigen::Vector3d d = c.points_curve[static_cast<std::size_t>(s + 1)] - a;
      b.max_chord_m = std::max(b.max_chord_m, d.norm());
      for (int k = 1; k < 64; ++k) {
        const double bend = c.bend(s) + (k / 64.0) * (c.bend(s + 1) - c.bend(s));
        const Eigen::Vector3d p = hand::fingertip_in_curve_frame(model, f, bend) - a;
        const double t = std::clamp(p.dot(d) / d.squaredNorm(), 0.0, 1.0);
        b.max_sagitta_m = std::max(b.max_sagitta_m, (p - t * d).norm());
      }
    }
  }
  return b;
}

struct AccuracyResult {
  double max_error_linear_m = 0.0;
  double max_error_refined_m = 0.0;
  int cases = 0;
};

// Random target β, target point x' = F(β); a plane through x' with a random
// normal (|n·tangent| >= 0.3) stands for the object surface. The sampled
// polyline is intersected with the solid side of the plane near the target
// (the hit the scene would report), then γ = interpolation, optionally refined.
AccuracyResult measure_accuracy(const hand::HandModel& model, const LookupTables& tables, int trials,
                                unsigned seed) {
  AccuracyResult result;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.02, 0.98), u(-1.0, 1.0);
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const FingerCurve& c = tables.fingers[static_cast<std::size_t>(f)];
    for (int trial = 0; trial < trials; ++trial) {
      const double bend = u01(rng);
      const Eigen::Vector3d target = hand::fingertip_in_curve_frame(model, f, bend);
      const Eigen::Vector3d tangent =
          (hand::fingertip_in_curve_frame(model, f, bend + 1e-6) - hand::fingertip_in_curve_frame(model, f, bend - 1e-6))
              .normalized();
      Eigen::Vector3d n;
      do { n = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized(); } while (std::abs(n.dot(tangent)) < 0.3);
      if (n.dot(tangent) > 0.0) n = -n;  // outward normal faces the approaching fingertip
      HalfSpaceSolid solid;
      solid.normal = n;
      solid.offset_m = n.dot(target);
      const int s_target = std::min(c.segment_count() - 1, static_cast<int>(bend * c.segment_count()));
      // The crossing of the polyline nearest the target (±1 segment): the
      // plane may cut a curly curve elsewhere too.
      int segment = -1;
      double fraction = 0.0, nearest = 1e9;
      for (int s = std::max(0, s_target - 1); s <= std::min(c.segment_count() - 1, s_target + 1); ++s) {
        const Eigen::Vector3d& p0 = c.points_curve[static_cast<std::size_t>(s)];
        const Eigen::Vector3d& p1 = c.points_curve[static_cast<std::size_t>(s + 1)];
        const double g0 = n.dot(p0) - solid.offset_m, g1 = n.dot(p1) - solid.offset_m;
        if (!(g0 > 0.0 && g1 <= 0.0)) continue;  // entering the solid side within this segment
        const SegmentEntry e = intersect_segment(solid, p0, p1);
        const double gap = std::abs(bend_from_hit(c, s, e.t) - bend);
        if (e.hit && gap < nearest) { nearest = gap; segment = s; fraction = e.t; }
      }
      if (segment < 0) continue;
      const Eigen::Vector3d a = c.points_curve[static_cast<std::size_t>(segment)];
      const Eigen::Vector3d hit = a + fraction * (c.points_curve[static_cast<std::size_t>(segment + 1)] - a);
      const double linear = bend_from_hit(c, segment, fraction);
      const double refined = refine_bend_on_surface(model, f, c, segment, fraction, hit, n, 6);
      result.max_error_linear_m =
          std::max(result.max_error_linear_m, (hand::fingertip_in_curve_frame(model, f, linear) - target).norm());
      result.max_error_refined_m =
          std::max(result.max_error_refined_m, (hand::fingertip_in_curve_frame(model, f, refined) - target).norm());
      ++result.cases;
    }
  }
  return result;
}

TEST(InverseMapping, AccuracyWith128SamplesAndRefinement) {
  const hand::HandModel model = load_right();
  const LookupTables tables = build_lookup_tables(model);
  const SamplingBound bound = sampling_bound(model, tables);
  const AccuracyResult r = measure_accuracy(model, tables, 2000, 11);
  std::printf("[accuracy] samples=128 cases=%d max_chord=%.4f mm max_sagitta=%.6f mm "
              "max_err_linear=%.6f mm max_err_refined=%.3g mm\n",
              r.cases, bound.max_chord_m * 1e3, bound.max_sagitta_m * 1e3, r.max_error_linear_m * 1e3,
              r.max_error_refined_m * 1e3);
  ASSERT_GT(r.cases, 9000);
  // Paper: ≈1.7 mm resolution for a 10 cm finger over 130°; our longest chord is of that order.
  EXPECT_LT(bound.max_chord_m, 2.5e-3);
  EXPECT_LT(r.max_error_linear_m, bound.max_chord_m);
  EXPECT_LE(r.max_error_refined_m, 1e-4);  // brief: ≤ 0.1 mm
  EXPECT_LE(r.max_error_refined_m, r.max_error_linear_m);
}

TEST(InverseMapping, RefinementRescuesACoarseTable) {
  const hand::HandModel model = load_right();
  LookupOptions options;
  options.samples = 8;
  const LookupTables tables = build_lookup_tables(model, options);
  const SamplingBound bound = sampling_bound(model, tables);
  const AccuracyResult r = measure_accuracy(model, tables, 2000, 12);
  std::printf("[accuracy] samples=8 cases=%d max_chord=%.3f mm max_sagitta=%.4f mm "
              "max_err_linear=%.4f mm max_err_refined=%.3g mm\n",
              r.cases, bound.max_chord_m * 1e3, bound.max_sagitta_m * 1e3, r.max_error_linear_m * 1e3,
              r.max_error_refined_m * 1e3);
  EXPECT_GT(r.max_error_linear_m, 1e-4);  // the linear table alone is not enough here
  EXPECT_LE(r.max_error_refined_m, 1e-4);
}

TEST(InverseMapping, ClosestRefinementFindsTheExactClosestCurvePoint) {
  const hand::HandModel model = load_right();
  LookupOptions options;
  options.samples = 16;
  const LookupTables tables = build_lookup_tables(model, options);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u01(0.05, 0.95), u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int f = trial % hand::kFingerCount;
    const FingerCurve& c = tables.fingers[static_cast<std::size_t>(f)];
    // A god object 1 mm off the exact curve.
    const Eigen::Vector3d p = hand::fingertip_in_curve_frame(model, f, u01(rng)) +
                              1e-3 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const CurvePoint cp = closest_point_on_curve(c, p);
    const double refined = refine_bend_closest(model, f, c, cp.segment, cp.fraction, p, 8);
    double lo = 0, hi = 0;
    lo = c.bend(std::max(0, cp.segment - 1));
    hi = c.bend(std::min(c.vertex_count() - 1, cp.segment + 2));
    double best = 1e9;
    for (int k = 0; k <= 20000; ++k) {
      best = std::min(best, (hand::fingertip_in_curve_frame(model, f, lo + (hi - lo) * k / 20000.0) - p).norm());
    }
    EXPECT_LE((hand::fingertip_in_curve_frame(model, f, refined) - p).norm(), best + 1e-8) << trial;
  }
}

TEST(InverseMapping, CommandsFromHitsUseMaterialsAndZeroWithoutHit) {
  const hand::HandModel model = load_right();
  const LookupTables tables = build_lookup_tables(model);
  MaterialTable materials;
  materials.set(2, 1.2);
  CurveFrames frames;
  frames.fill(Eigen::Isometry3d::Identity());
  CurveHits hits;
  hits[1].hit = true;
  hits[1].segment = 63;
  hits[1].fraction = 0.5;
  hits[1].material_id = 2;
  hits[2].hit = true;
  hits[2].material_id = 9;  // unknown material
  FingerTargets targets;
  commands_from_hits(model, tables, materials, InverseOptions{}, frames, hits, targets);
  EXPECT_FALSE(targets[0].engaged);
  EXPECT_EQ(targets[0].stiffness, 0.0);
  EXPECT_TRUE(targets[1].engaged);
  EXPECT_DOUBLE_EQ(targets[1].target_bend, 63.5 / 127.0);
  EXPECT_EQ(targets[1].stiffness, 1.2);
  EXPECT_EQ(targets[2].stiffness, 0.0);
}

// A god object on the curve gives back its β; no contact gives stiffness 0.
TEST(InverseMapping, GodObjectsOnTheCurveGiveTheirBend) {
  const hand::HandModel model = load_right();
  const LookupTables tables = build_lookup_tables(model);
  MaterialTable materials;
  materials.set(1, 0.7);
  CurveFrames frames;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Eigen::Isometry3d& t : frames) {
    t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    t.translation() << u(rng), u(rng), u(rng);
  }
  GodObjects god_objects;
  const std::array<double, hand::kFingerCount> bends{0.1, 0.25, 0.5, 0.8, 0.0};
  for (int f = 0; f < hand::kFingerCount - 1; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    god_objects[fs].contact = true;
    god_objects[fs].material_id = 1;
    god_objects[fs].point_world = frames[fs] * hand::fingertip_in_curve_frame(model, f, bends[fs]);
  }
  FingerTargets targets;
  InverseOptions options;
  options.mode = GoalMode::god_object;
  options.refinement = Refinement::exact;
  commands_from_god_objects(model, tables, materials, options, frames, god_objects, targets);
  for (int f = 0; f < hand::kFingerCount - 1; ++f) {
    EXPECT_TRUE(targets[static_cast<std::size_t>(f)].engaged);
    EXPECT_NEAR(targets[static_cast<std::size_t>(f)].target_bend, bends[static_cast<std::size_t>(f)], 1e-6) << f;
    EXPECT_EQ(targets[static_cast<std::size_t>(f)].stiffness, 0.7);
  }
  EXPECT_FALSE(targets[4].engaged);
  EXPECT_EQ(targets[4].stiffness, 0.0);
}

TEST(InverseMapping, MaterialTableRejectsOutOfRange) {
  MaterialTable m;
  EXPECT_THROW(m.set(0, 1.6), std::invalid_argument);
  EXPECT_THROW(m.set(0, std::nan("")), std::invalid_argument);
  m.set(5, 0.5);
  m.set(1, 0.25);
  m.set(5, 0.75);
  EXPECT_EQ(m.stiffness(5), 0.75);
  EXPECT_EQ(m.stiffness(1), 0.25);
  EXPECT_EQ(m.stiffness(2), 0.0);
}

TEST(InverseMapping, ServiceConfigLoadsAndReportsFileLine) {
  const LookupServiceConfig c = load_lookup_service_config(load_config(hx_source_path("config/glove/lookup.yaml")));
  EXPECT_EQ(c.lookup.samples, 128);
  EXPECT_EQ(c.inverse.mode, GoalMode::intersection);
  EXPECT_EQ(c.materials.stiffness(0), 1.0);
  try {
    load_lookup_service_config(parse_config("samples: 64\nmaterials:\n  - {id: 1, stiffness: 2.0}\n", "l.yaml"));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("l.yaml:3:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_lookup_service_config(parse_config("mode: sticky\n", "l.yaml")), ConfigError);
}

}  // namespace
}  // namespace hx::lookup
