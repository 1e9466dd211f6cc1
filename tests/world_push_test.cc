// The push scenario of issue 27 between real processes: hx_world (the box
// of config/scenes/push.yaml on the table, Bullet at 1 kHz), the demo
// environment touching it (--world: the hand-box coupling, docs/scene.md
// "Coupling"), the tension solver and the simulated cable gateway on its
// lockstep clock (cable_scenario_test's write_gateway_config says why), the
// simulated hand moving at a constant 0.1 m/s along +x into the box
// (config/cable/trajectories/push_box.yaml).
//  - the felt force while the box slides matches friction, mu m g (within 10 %);
//  - the box's motion is the engine's own: the same engine, run here without
//    any device from the same scene with the forces hx_world published as
//    applied in each step (WorldObject.applied_*), repeats every published
//    state; the box slid, stayed on its line and did not tip.
// And the world lost mid-push (kill -9 of hx_world): the demo environment
// stops rendering the box within its --world-timeout-ms (a box frozen where
// it was last seen would hold the hand), so the hand meets free space and
// the platform renders nothing; the environment is degraded and counts the
// loss; the restarted hx_world resumes from its resume file, and the box
// the hand is then inside is held back until the hand has left it (no
// snap at the force limit).
// And the platform placed in the world (hx_frames: platform_a at (0.3, -0.2,
// 0.25) m, turned 90 degrees about z) with the scene placed with it: the
// same push in the platform's frame, the box moving along the world's +y.
// Domain 169. Figures as [world push ...] lines; the streams in its scratch dir.
// The scenario's processes and recorder: support/world_push.h.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/scene/scene_model.h"
#include "hx/world/world_config.h"
#include "hx/world/world_dynamics.h"
#include "support/child_process.h"
#include "support/status.h"
#include "support/world_push.h"

namespace hx::test {
namespace {

constexpr int kDomain = 169;

/// What the engine alone gives for the recorded steps.
struct ReferenceFigures {
  std::size_t compared = 0, resyncs = 0, steps_with_force = 0;
  double max_position_error_m = 0.0, max_velocity_error_mps = 0.0;
};

/// Re-runs the engine from the scene file with the forces hx_world applied:
/// each recorded step k follows step k - 1 with its applied wrench; a step
/// the recorder missed (a gap) re-syncs the reference to the next recorded
/// state (counted: a restored state has no contact caches, so it is then
/// close, not bit-identical).
ReferenceFigures compare_with_engine(const std::vector<hx::WorldObjects>& worlds) {
  const world::WorldConfig config = world::load_world_config(source_dir() + "/config/world/world.yaml");
  world::WorldDynamics reference(scene::load_scene(config.scene_file), config.dynamics);
  ReferenceFigures f;
  for (const hx::WorldObjects& w : worlds) {
    if (w.objects().size() != reference.object_count()) continue;
    if (static_cast<int64_t>(w.step()) <= reference.step_count()) continue;  // a repeat (latched)
    const bool next = static_cast<int64_t>(w.step()) == reference.step_count() + 1;
    for (std::size_t i = 0; i < reference.object_count(); ++i) {
      const hx::WorldObject& o = w.objects()[i];
      if (next) {
        reference.apply_wrench(i, vec(o.applied_force_n()), vec(o.applied_torque_nm()));
        if (vec(o.applied_force_n()).norm() > 0.0) ++f.steps_with_force;
      }
    }
    if (next) {
      reference.step();
    } else {
      ++f.resyncs;
      for (std::size_t i = 0; i < reference.object_count(); ++i) {
        const hx::WorldObject& o = w.objects()[i];
        world::ObjectState s;
        s.position_m = vec(o.world_from_object().position());
        const hx::Quaternion& q = o.world_from_object().orientation();
        s.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
        s.linear_velocity_mps = vec(o.linear_velocity());
        s.angular_velocity_radps = vec(o.angular_velocity());
        reference.set_state(i, s);
      }
      reference.restore_step_count(static_cast<int64_t>(w.step()));
      continue;
    }
    for (std::size_t i = 0; i < reference.object_count(); ++i) {
      const world::ObjectState s = reference.state(i);
      const hx::WorldObject& o = w.objects()[i];
      f.max_position_error_m =
          std::max(f.max_position_error_m, (s.position_m - vec(o.world_from_object().position())).norm());
      f.max_velocity_error_mps =
          std::max(f.max_velocity_error_mps, (s.linear_velocity_mps - vec(o.linear_velocity())).norm());
    }
    ++f.compared;
  }
  return f;
}

TEST(WorldPush, TheHandPushesTheBoxAcrossTheTableFeelingItsFriction) {
  PushRecorder recorder(kDomain);  // before hx_world: every step it publishes
  PushLab lab("world_push", kDomain, {});
  const bool reached = recorder.record_until_sim_time(2.6, 25.0);
  lab.stop();
  const auto logs = [&] { return lab.logs(); };
  ASSERT_TRUE(reached) << "the simulation did not reach 2.6 s\n" << logs();
  ASSERT_FALSE(recorder.worlds.empty()) << logs();

  // The box: mu m g from the scene file (both surfaces wood: the contact's mu is theirs).
  const scene::SceneModel scene = scene::load_scene(source_dir() + "/config/scenes/push.yaml");
  const scene::MovableObject& box = scene.movable_objects.at(0);
  const double mu = scene.materials.at(static_cast<std::size_t>(box.material_id)).friction;
  ASSERT_DOUBLE_EQ(mu, box.friction);
  const double friction_n = mu * box.mass_kg * 9.81;

  // Felt force while sliding: the hand touches at 0.85 s; from 1.2 s to the
  // end of its move at 2.5 s it pushes the box along at 0.1 m/s.
  std::vector<double> felt_x, felt_yz;
  double sum_x = 0.0;
  if (FILE* f = std::fopen((lab.dir + "/sim_truth.csv").c_str(), "w")) {
    std::fprintf(f, "sim_time_s,x_m,felt_x_n,felt_y_n,felt_z_n\n");
    for (const hx::CableSimTruth& t : recorder.truths)
      std::fprintf(f, "%.4f,%.6f,%.4f,%.4f,%.4f\n", t.sim_time_s(), t.platform_from_hand().position().x(),
                   t.felt_force_n().x(), t.felt_force_n().y(), t.felt_force_n().z());
    std::fclose(f);
  }
  for (const hx::CableSimTruth& t : recorder.truths) {
    if (t.sim_time_s() < 1.2 || t.sim_time_s() > 2.45) continue;
    felt_x.push_back(t.felt_force_n().x());
    felt_yz.push_back(std::hypot(t.felt_force_n().y(), t.felt_force_n().z()));
    sum_x += t.felt_force_n().x();
  }
  ASSERT_GT(felt_x.size(), 1000u) << logs();
  const double mean_x = sum_x / static_cast<double>(felt_x.size());
  const Percentiles px = percentiles(felt_x), pyz = percentiles(felt_yz);
  std::printf("[world push] felt force along x while sliding (1.2-2.45 s, %zu samples): mean %.3f N, p5 %.3f, p50 %.3f, "
              "p95 %.3f; mu m g = %.3f N; |felt y,z| p50 %.3f N p95 %.3f N\n",
              felt_x.size(), mean_x, px.p5, px.p50, px.p95, friction_n, pyz.p50, pyz.p95);
  EXPECT_NEAR(-mean_x, friction_n, 0.10 * friction_n);

  if (FILE* f = std::fopen((lab.dir + "/effector.csv").c_str(), "w")) {
    std::fprintf(f, "seq,x_m,r_m,vx_mps\n");
    for (const hx::EffectorState& e : recorder.effectors)
      std::fprintf(f, "%llu,%.6f,%.6f,%.4f\n", static_cast<unsigned long long>(e.header().seq()),
                   e.platform_from_effector().position().x(), e.grasp_radius_m(), e.linear_velocity().x());
    std::fclose(f);
  }
  if (FILE* f = std::fopen((lab.dir + "/object_wrench.csv").c_str(), "w")) {
    std::fprintf(f, "effector_seq,objects_step,forces,fx_n,px_m\n");
    for (const hx::ObjectWrench& w : recorder.wrenches)
      std::fprintf(f, "%llu,%llu,%zu,%.4f,%.6f\n", static_cast<unsigned long long>(w.effector_seq()),
                   static_cast<unsigned long long>(w.objects_step()), w.forces().size(),
                   w.forces().empty() ? 0.0 : w.forces()[0].force_n().x(),
                   w.forces().empty() ? 0.0 : w.forces()[0].point_m().x());
    std::fclose(f);
  }

  // The box's motion.
  if (FILE* f = std::fopen((lab.dir + "/world.csv").c_str(), "w")) {
    std::fprintf(f, "step,x_m,y_m,z_m,vx_mps,applied_x_n\n");
    for (const hx::WorldObjects& w : recorder.worlds) {
      if (w.objects().empty()) continue;
      const hx::WorldObject& o = w.objects()[0];
      std::fprintf(f, "%llu,%.6f,%.6f,%.6f,%.4f,%.4f\n", static_cast<unsigned long long>(w.step()),
                   o.world_from_object().position().x(), o.world_from_object().position().y(),
                   o.world_from_object().position().z(), o.linear_velocity().x(), o.applied_force_n().x());
    }
    std::fclose(f);
  }
  const hx::WorldObject& last = recorder.worlds.back().objects().at(0);
  const Eigen::Vector3d end = vec(last.world_from_object().position());
  const hx::Quaternion& q = last.world_from_object().orientation();
  const double tilt_rad = Eigen::AngleAxisd(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())).angle();
  std::printf("[world push] box from (%.4f, %.4f, %.4f) to (%.4f, %.4f, %.4f) m, turned %.4f rad; %zu world states\n",
              box.world_from_object.translation().x(), box.world_from_object.translation().y(),
              box.world_from_object.translation().z(), end.x(), end.y(), end.z(), tilt_rad, recorder.worlds.size());
  EXPECT_GT(end.x(), 0.10);  // the hand's 0.2 m move less the 35 mm approach (0.165 m), less its lag
  EXPECT_NEAR(end.y(), 0.0, 2e-3);
  EXPECT_NEAR(end.z(), -0.05, 1e-3);  // on the table
  EXPECT_LT(tilt_rad, 0.02);

  const ReferenceFigures r = compare_with_engine(recorder.worlds);
  std::printf("[world push] the engine without a device: %zu steps compared, %zu with a device force, %zu re-syncs "
              "(steps the recorder missed); max error %.3g m, %.3g m/s\n",
              r.compared, r.steps_with_force, r.resyncs, r.max_position_error_m, r.max_velocity_error_mps);
  EXPECT_GT(r.steps_with_force, 1000u);
  EXPECT_GT(r.compared, 0.9 * static_cast<double>(recorder.worlds.size()));
  // Bit-identical where no step was missed; within the solver's tolerance after a re-sync.
  EXPECT_LT(r.max_position_error_m, r.resyncs == 0 ? 1e-12 : 1e-4);
}

TEST(WorldPush, TheWorldKilledMidPushTheHandMeetsFreeSpaceAndTheBoxComesBackFromItsLastState) {
  check_world_loss("world_loss", kDomain, demo_environment(), "demo_environment", "demo_env");
}

TEST(WorldPush, ThePlatformPlacedInTheWorldPushesTheBoxWhereTheWorldHasIt) {
  const std::string dir = scratch_dir("world_push_placed_world");
  const Eigen::Isometry3d world_from_platform =
      Eigen::Translation3d(0.3, -0.2, 0.25) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  std::ofstream(dir + "/frames.yaml") << "transforms:\n  - {parent: world, child: platform_a, position: [0.3, -0.2, "
                                         "0.25], rpy_deg: [0, 0, 90]}\n";
  // config/scenes/push.yaml placed as the platform is: the table and the box (both 90 degrees about z).
  const Eigen::Vector3d table = world_from_platform * Eigen::Vector3d(0.0, 0.0, -0.12);
  const Eigen::Vector3d box = world_from_platform * Eigen::Vector3d(0.0, 0.0, -0.05);
  std::ofstream(dir + "/push.yaml")
      << "name: push_placed\nmaterials:\n  - {name: wood, glove_stiffness: 1.2, friction: 0.4}\nobjects:\n"
      << "  - {name: table_top, box: [1.2, 0.8, 0.04], translation: [" << table.x() << ", " << table.y() << ", "
      << table.z() << "], rpy_deg: [0, 0, 90], material: wood}\n"
      << "  - {name: box, box: [0.12, 0.12, 0.10], translation: [" << box.x() << ", " << box.y() << ", " << box.z()
      << "], rpy_deg: [0, 0, 90], material: wood, movable: {mass_kg: 0.5, restitution: 0.0}}\n";
  std::ofstream(dir + "/world.yaml") << "scene: push.yaml\nstatic_region_m: {min: [-2, -2, -2], max: [2, 2, 2]}\n";
  PushRecorder recorder(kDomain);
  ChildProcess frames("hx_frames", {"--config", dir + "/frames.yaml", "--log-level", "warn"}, kDomain,
                      dir + "/frames.log");
  PushLab lab("world_push_placed", kDomain, {"--config", dir + "/world.yaml"});
  const bool reached = recorder.record_until_sim_time(2.6, 25.0);
  lab.stop();
  frames.signal(SIGTERM);
  EXPECT_EQ(frames.wait(std::chrono::seconds(5)), 0);
  ASSERT_TRUE(reached) << lab.logs();
  ASSERT_FALSE(recorder.worlds.empty()) << lab.logs();
  std::size_t n = 0;
  const double felt_x = mean_felt_x(recorder.truths, 1.2, 2.45, n);
  const Eigen::Vector3d end = vec(recorder.worlds.back().objects().at(0).world_from_object().position());
  const Eigen::Vector3d moved_in_platform = world_from_platform.linear().transpose() * (end - box);
  std::printf("[world push placed] felt x while sliding %.3f N (%zu); the box moved (%.4f, %.4f, %.4f) m in the world, "
              "(%.4f, %.4f, %.4f) m in the platform's frame\n",
              felt_x, n, end.x() - box.x(), end.y() - box.y(), end.z() - box.z(), moved_in_platform.x(),
              moved_in_platform.y(), moved_in_platform.z());
  EXPECT_NEAR(-felt_x, 0.4 * 0.5 * 9.81, 0.1 * 0.4 * 0.5 * 9.81);
  EXPECT_GT(end.y() - box.y(), 0.10);  // the platform's +x is the world's +y
  EXPECT_NEAR(end.x(), box.x(), 2e-3);
  EXPECT_NEAR(end.z(), box.z(), 1e-3);
  EXPECT_NE(read_file(lab.dir + "/demo_env.log").find("world_from_platform_a from hx/frames/static"), std::string::npos)
      << lab.logs();
}

}  // namespace
}  // namespace hx::test
