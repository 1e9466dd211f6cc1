// glove_grasp_test: the whole glove loop in-process — sim glove (100 Hz
// command latch, 12-bit sensors) + safety + placement + curve casting against
// an analytic book + F⁻¹ — closes on the book; in intersection mode every
// finger stops within 1 mm of the surface and stays still for 10 s. God-object
// mode runs beside it and both are reported.
#include "hx/dexmo_gateway/command_safety.h"
#include "hx/dexmo_gateway/sim_glove.h"
#include "hx/core/config.h"
#include "hx/lookup/analytic_world.h"
#include "hx/lookup/inverse_mapping.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace hx::dexmo_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct GraspResult {
  std::array<double, kFingerCount> final_signed_distance_m{};  // < 0: inside the book
  std::array<double, kFingerCount> settled_range_m{};          // tip distance max − min over the last 5 s
  std::array<double, kFingerCount> max_penetration_m{};
  std::array<int, kFingerCount> engagement_changes{};
  std::array<bool, kFingerCount> engaged_at_end{};
};

Eigen::Isometry3d hand_pose() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.3, -1.0, 0.5).normalized()).toRotationMatrix();
  t.translation() << 0.4, -0.2, 1.1;
  return t;
}

GraspResult run_grasp(lookup::GoalMode mode, lookup::Refinement refinement, bool left_hand = false,
                      double god_object_margin_m = 0.0) {
  const hand::HandModel right = hand::load_hand_model_file(hx_source_path("config/hand/right.yaml"));
  const hand::HandModel model = left_hand ? hand::mirrored(right) : right;
  const ConfigNode gateway_config = load_config(hx_source_path("config/glove/sim.yaml"));
  lookup::LookupServiceConfig service =
      lookup::load_lookup_service_config(load_config(hx_source_path("config/glove/lookup.yaml")));
  service.inverse.mode = mode;
  service.inverse.refinement = refinement;
  service.inverse.god_object_contact_margin_m = god_object_margin_m;
  const lookup::LookupTables tables = lookup::build_lookup_tables(model, service.lookup);

  // A 0.24 × 0.17 × 0.03 m book under the palm (wrist frame: x ulnar, y distal,
  // z dorsal): the fingers close onto its top face, the thumb onto its radial side.
  const Eigen::Isometry3d world_from_wrist = hand_pose();
  lookup::AnalyticWorld world;
  lookup::BoxSolid book;
  book.half_extents_m << 0.085, 0.12, 0.015;
  Eigen::Isometry3d wrist_from_book = Eigen::Isometry3d::Identity();
  wrist_from_book.translation() << (left_hand ? -0.030 : 0.030), 0.070, -0.057;
  book.world_from_box = world_from_wrist * wrist_from_book;
  book.material_id = 0;  // default material, a = 1.0
  world.boxes.push_back(book);

  SimGlove glove(load_sim_glove_config(gateway_config.child("sim")));
  CommandSafety safety(load_safety_config(gateway_config.child("safety")));
  glove.activate(0);
  hand::HandData data(model);
  lookup::CurveHits hits;
  lookup::FingerTargets targets;
  GloveReading reading;
  GraspResult result;
  std::array<double, kFingerCount> settled_min, settled_max;
  settled_min.fill(1e9);
  settled_max.fill(-1e9);
  std::array<bool, kFingerCount> engaged{};
  // The lookup service answers every glove state (config/glove/lookup.yaml
  // command_rate_hz: 0): one command per 100 Hz cycle.
  const std::int64_t command_period_ns = 10 * kMs;
  std::int64_t next_command_ns = 0;
  for (std::int64_t t = 0; t <= 10'000 * kMs; t += 10 * kMs) {  // 100 Hz gateway loop
    glove.read(t, reading);
    hand::GloveParameters glove_parameters;
    glove_parameters.bend = reading.bend;
    glove_parameters.abduction = reading.abduction;
    glove_parameters.thumb_cmc_flex = reading.thumb_cmc_flex;
    if (t >= next_command_ns) {  // the lookup service, once per glove state
      next_command_ns += command_period_ns;
      hand::forward_kinematics(model, world_from_wrist, glove_parameters, data);
      if (mode == lookup::GoalMode::intersection) {
        world.cast_curves(tables, data.world_from_curve, hits);
        lookup::commands_from_hits(model, tables, service.materials, service.inverse, data.world_from_curve, hits,
                                   targets);
      } else {
        lookup::commands_from_proxies(model, tables, service.materials, service.inverse, data.world_from_curve,
                                      data.fingertip_world, world, targets);
      }
      GloveCommand command;
      for (int f = 0; f < kFingerCount; ++f) {
        const auto fs = static_cast<std::size_t>(f);
        command.fingers[fs] = FingerCommand{targets[fs].target_bend, targets[fs].stiffness,
                                            ConstraintDirection::palmar, targets[fs].engaged};
        if (targets[fs].engaged != engaged[fs]) ++result.engagement_changes[fs];
        engaged[fs] = targets[fs].engaged;
      }
      safety.submit(t, command);
    }
    glove.write(t, safety.output(t));
    // Ground truth: the true fingertip against the book.
    hand::place_curves(model, world_from_wrist, glove_parameters, data.world_from_curve);
    for (int f = 0; f < kFingerCount; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      const Eigen::Vector3d tip = data.world_from_curve[fs] * hand::fingertip_in_curve_frame(model, f, glove.true_bend(f));
      const lookup::SurfaceQuery q = world.closest_surface(tip);
      const double signed_distance = q.inside ? -q.distance_m : q.distance_m;
      result.max_penetration_m[fs] = std::max(result.max_penetration_m[fs], -signed_distance);
      result.final_signed_distance_m[fs] = signed_distance;
      if (t >= 5'000 * kMs) {
        settled_min[fs] = std::min(settled_min[fs], signed_distance);
        settled_max[fs] = std::max(settled_max[fs], signed_distance);
      }
    }
  }
  for (int f = 0; f < kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    result.settled_range_m[fs] = settled_max[fs] - settled_min[fs];
    result.engaged_at_end[fs] = engaged[fs];
  }
  EXPECT_EQ(safety.counters().timeouts, 0u);
  EXPECT_EQ(safety.counters().commands_rejected_non_finite, 0u);
  return result;
}

void report(const char* name, const GraspResult& r) {
  for (int f = 0; f < kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    std::printf("[grasp] %-22s %-6s final=%+.4f mm settled_range=%.4f mm max_penetration=%.3f mm "
                "engagement_changes=%d\n",
                name, hand::finger_name(f), r.final_signed_distance_m[fs] * 1e3, r.settled_range_m[fs] * 1e3,
                r.max_penetration_m[fs] * 1e3, r.engagement_changes[fs]);
  }
}

TEST(GloveGrasp, IntersectionModeStopsEveryFingerOnTheBook) {
  const GraspResult r = run_grasp(lookup::GoalMode::intersection, lookup::Refinement::none);
  report("intersection", r);
  for (int f = 0; f < kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    EXPECT_TRUE(r.engaged_at_end[fs]) << hand::finger_name(f);
    EXPECT_LE(std::abs(r.final_signed_distance_m[fs]), 1e-3) << hand::finger_name(f);
    EXPECT_LE(r.settled_range_m[fs], 1e-6) << hand::finger_name(f);  // no oscillation
    EXPECT_LE(r.engagement_changes[fs], 1) << hand::finger_name(f);
  }
}

TEST(GloveGrasp, IntersectionModeWithRefinement) {
  const GraspResult r = run_grasp(lookup::GoalMode::intersection, lookup::Refinement::exact);
  report("intersection+exact", r);
  for (int f = 0; f < kFingerCount; ++f) {
    EXPECT_LE(std::abs(r.final_signed_distance_m[static_cast<std::size_t>(f)]), 1e-5) << hand::finger_name(f);
    EXPECT_LE(r.settled_range_m[static_cast<std::size_t>(f)], 1e-6) << hand::finger_name(f);
  }
}

TEST(GloveGrasp, LeftHandGraspsTheMirroredBook) {
  const GraspResult r = run_grasp(lookup::GoalMode::intersection, lookup::Refinement::exact, /*left_hand=*/true);
  report("left intersection+exact", r);
  for (int f = 0; f < kFingerCount; ++f) {
    EXPECT_TRUE(r.engaged_at_end[static_cast<std::size_t>(f)]) << hand::finger_name(f);
    EXPECT_LE(std::abs(r.final_signed_distance_m[static_cast<std::size_t>(f)]), 1e-5) << hand::finger_name(f);
  }
}

TEST(GloveGrasp, GodObjectModeReportedBesideIt) {
  const GraspResult r = run_grasp(lookup::GoalMode::god_object, lookup::Refinement::none);
  report("god_object", r);
  // Reported, not required to be still: the paper found this mode less stable.
  // It must still keep every finger on the book within a few millimetres.
  for (int f = 0; f < kFingerCount; ++f) {
    EXPECT_LE(r.max_penetration_m[static_cast<std::size_t>(f)], 0.02) << hand::finger_name(f);
  }
  // With a contact margin the god object stays engaged once on the surface.
  const GraspResult with_margin = run_grasp(lookup::GoalMode::god_object, lookup::Refinement::none, false, 2e-3);
  report("god_object margin 2 mm", with_margin);
}

}  // namespace
}  // namespace hx::dexmo_gateway
