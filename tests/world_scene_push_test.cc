// The push scenario of issue 27 with the scene service as the platform's
// environment (docs/scene.md, "The effector against the moving objects"),
// between real processes: hx_world (the box of config/scenes/push.yaml),
// hx_frames (platform a at the world's origin), hx_scene_service (the
// static scene: the table top; its FCL god object of 40 mm, 1 cm above the
// table, plus the coupling with hx_world's box), the tension solver and the
// simulated cable gateway on its lockstep clock (support/world_push.h), the
// hand moving at 0.1 m/s along +x into the box (config/cable/trajectories/
// push_box.yaml, its start moved 45 mm on for the 40 mm sphere: it touches
// at 0.85 s, as in world_push_test).
//  - the felt force while the box slides matches friction, mu m g (within 10 %);
//  - each reaction sent to hx_world is exactly minus the force the hand was
//    given for the same effector estimate (the static scene not touched);
//  - the box slid, stayed on its line and on the table;
//  - the effector contact report names the box (its face, its normal).
// And the world lost mid-push (kill -9 of hx_world): the scene service stops
// rendering the box within its --world-timeout-ms, is degraded and counts
// it, and holds back the box the hand is inside when the world resumes
// (support/world_push.h's check_world_loss, as for the demo environment).
// Domain 177. Figures as [world scene push] lines; the streams in its scratch dir.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "hx/scene/scene_model.h"
#include "support/child_process.h"
#include "support/world_push.h"

namespace hx::test {
namespace {

constexpr int kDomain = 177;
constexpr double kSphereRadiusM = 0.04;

/// config/cable/trajectories/push_box.yaml started 35 mm short of the box's
/// -x face for the 40 mm sphere (it touches at 0.85 s, as in world_push_test).
YAML::Node push_trajectory() {
  YAML::Node trajectory = YAML::LoadFile(source_dir() + "/config/cable/trajectories/push_box.yaml");
  trajectory["position_m"][0] = -0.06 - 0.035 - kSphereRadiusM;
  return trajectory;
}

/// hx_frames and hx_scene_service on push.yaml, their files written to `dir`.
std::vector<EnvironmentProcess> scene_service_environment(const std::string& dir) {
  std::ofstream(dir + "/frames.yaml") << "transforms:\n  - {parent: world, child: platform_a, position: [0, 0, 0], "
                                         "rpy_deg: [0, 0, 0]}\n";
  std::ofstream(dir + "/service.yaml")
      << "scene: " << source_dir() << "/config/scenes/push.yaml\n"
      << "contact_region_m: {min: [-0.6, -0.6, -0.6], max: [0.6, 0.6, 0.6]}\n"
      << "fingertip_proxy: {radius_m: 0.008}\n"
      << "haptics: {proxy_radius_m: " << kSphereRadiusM << ", stiffness_n_per_m_per_a: 1000, damping_n_s_per_m: 5, "
      << "force_limit_n: 30, object_stiffness_n_per_m: 3000, object_damping_n_s_per_m: 20}\n";
  return {{"hx_frames", {"--config", dir + "/frames.yaml", "--log-level", "warn"}, "frames"},
          {"hx_scene_service", {"--config", dir + "/service.yaml", "--log-level", "info"}, "scene_service"}};
}

TEST(WorldScenePush, TheSceneServicesHandPushesTheBoxFeelingItsFrictionAndTheBoxGetsItsOpposite) {
  const std::string dir = scratch_dir("world_scene_push_files");
  const YAML::Node trajectory = push_trajectory();
  PushRecorder recorder(kDomain);  // before hx_world: every step it publishes
  PushLab lab("world_scene_push", kDomain, {}, scene_service_environment(dir), trajectory);
  const bool reached = recorder.record_until_sim_time(2.6, 25.0);
  lab.stop();
  const auto logs = [&] { return lab.logs(); };
  ASSERT_TRUE(reached) << "the simulation did not reach 2.6 s\n" << logs();
  ASSERT_FALSE(recorder.worlds.empty()) << logs();

  const scene::SceneModel scene = scene::load_scene(source_dir() + "/config/scenes/push.yaml");
  const scene::MovableObject& box = scene.movable_objects.at(0);
  const double friction_n = box.friction * box.mass_kg * 9.81;

  // Felt force while sliding, as world_push_test: touching at 0.85 s, sliding from 1.2 s to the move's end at 2.5 s.
  std::vector<double> felt_x, felt_yz;
  for (const hx::CableSimTruth& t : recorder.truths) {
    if (t.sim_time_s() < 1.2 || t.sim_time_s() > 2.45) continue;
    felt_x.push_back(t.felt_force_n().x());
    felt_yz.push_back(std::hypot(t.felt_force_n().y(), t.felt_force_n().z()));
  }
  ASSERT_GT(felt_x.size(), 1000u) << logs();
  std::size_t n = 0;
  const double mean_x = mean_felt_x(recorder.truths, 1.2, 2.45, n);
  const Percentiles px = percentiles(felt_x), pyz = percentiles(felt_yz);
  std::printf("[world scene push] felt force along x while sliding (1.2-2.45 s, %zu samples): mean %.3f N, p5 %.3f, "
              "p50 %.3f, p95 %.3f; mu m g = %.3f N; |felt y,z| p50 %.3f N p95 %.3f N\n",
              n, mean_x, px.p5, px.p50, px.p95, friction_n, pyz.p50, pyz.p95);
  EXPECT_NEAR(-mean_x, friction_n, 0.10 * friction_n);

  // Each reaction against the request answering the same estimate (platform a is the world's frame here).
  std::map<uint64_t, Eigen::Vector3d> requested;
  for (const hx::WrenchRequest& w : recorder.requests) requested[w.effector_seq()] = vec(w.force_n());
  std::size_t with_force = 0, matched = 0;
  double worst = 0.0;
  for (const hx::ObjectWrench& w : recorder.wrenches) {
    if (w.forces().empty()) continue;
    ++with_force;
    const auto it = requested.find(w.effector_seq());
    if (it == requested.end()) continue;
    ++matched;
    EXPECT_EQ(w.forces().size(), 1u);
    EXPECT_EQ(w.forces()[0].object_index(), 0u);
    worst = std::max(worst, (vec(w.forces()[0].force_n()) + it->second).norm());
  }
  std::printf("[world scene push] %zu object wrenches of %zu with a force, %zu matched to their request: "
              "|reaction + request| at most %.3g N\n",
              with_force, recorder.wrenches.size(), matched, worst);
  EXPECT_GT(with_force, 1000u);
  EXPECT_GT(matched, 0.9 * static_cast<double>(with_force));
  EXPECT_EQ(worst, 0.0) << "a reaction that is not exactly minus what the hand was given";

  // The box's motion.
  const hx::WorldObject& last = recorder.worlds.back().objects().at(0);
  const Eigen::Vector3d end = vec(last.world_from_object().position());
  const hx::Quaternion& q = last.world_from_object().orientation();
  const double turned_rad = Eigen::AngleAxisd(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())).angle();
  std::printf("[world scene push] box to (%.4f, %.4f, %.4f) m, turned %.4f rad; %zu world states\n", end.x(), end.y(),
              end.z(), turned_rad, recorder.worlds.size());
  EXPECT_GT(end.x(), 0.10);
  EXPECT_NEAR(end.y(), 0.0, 2e-3);
  EXPECT_NEAR(end.z(), -0.05, 1e-3);
  EXPECT_LT(turned_rad, 0.02);

  // The contact report while pushing: the box's -x face, its outward normal.
  std::size_t reports = 0, on_box = 0;
  for (const hx::EffectorContact& c : recorder.contacts) {
    if (c.effector_point().x() < -0.09 || c.effector_point().x() > 0.05) continue;  // from touching to near the end
    ++reports;
    on_box += c.in_contact() && c.normal().x() < -0.999 && c.penetration_m() > 0.0;
  }
  std::printf("[world scene push] %zu of %zu effector contact reports while pushing are on the box's face\n", on_box,
              reports);
  EXPECT_GT(reports, 50u);
  EXPECT_EQ(on_box, reports);
}

TEST(WorldScenePush, TheWorldKilledMidPushTheSceneServicesHandMeetsFreeSpace) {
  const std::string dir = scratch_dir("world_scene_loss_files");
  check_world_loss("world_scene_loss", kDomain, scene_service_environment(dir), "scene_service", "scene_service",
                   push_trajectory());
}

}  // namespace
}  // namespace hx::test
