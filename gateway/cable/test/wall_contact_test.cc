// In-process closed loop of the platform on the paper's sec. 6 scene: sim
// hand pushing into a virtual wall -> demo_env wrench request -> hx_tension
// optimal tensions -> CableGateway (guard + sim driver, hybrid loop). Checks
// that the wall is felt at the requested force and the hand rests at the
// predicted penetration (paper: 1 mm precision at virtual surfaces).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/sim_driver.h"
#include "hx/demo_env/demo_environment.h"
#include "hx/tension/tension_distribution.h"
#include "demo_scene_step.h"

namespace hx::cable_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(WallContactTest, HandRestsAgainstTheWallAtTheRequestedForce) {  // equilibrium and tracking
  const char* dir = std::getenv("HX_SOURCE_DIR");
  ASSERT_NE(dir, nullptr);
  const Platform p = load_platform(hx::load_config(std::string(dir) + "/config/cable/platform.yaml"));
  demo_env::DemoEnvironmentModel scene;  // walls at +-150 mm, k = 3000 N/m
  demo_env::DemoEnvironmentData scene_data = demo_env::make_demo_environment_data(scene);
  // Exoskeleton blocked at its largest radius (paper sec. 6): touches the +x wall at x = 65 mm.
  tension::EffectorPose start;
  start.grasp_radius_m = p.geometry.grasp_radius_max_m;
  const double touch_x = scene.frame_half_width_m.x() - start.grasp_radius_m;
  const double overshoot = 0.005, push = 5.0;
  auto driver = std::make_unique<SimCableDriver>(
      p, std::make_unique<WallPushHandTrajectory>(start, touch_x, 0.3, push, overshoot));
  SimCableDriver* sim = driver.get();
  SafetyParams safety;
  safety.command = cable_command_limits(p.geometry);
  CableGateway gateway(std::move(driver), safety);
  ASSERT_TRUE(gateway.configure(hx::parse_config("{hand: {}}", "inline"), 0).ok);
  tension::TensionDistributionOptions options;
  options.continuity = true;
  options.continuity_slack_n = 0.5;
  const auto solver = tension::make_tension_distribution_model(p.geometry, options);
  tension::TensionDistributionData solver_data;

  CableReading reading;
  double worst_force_error = 0.0, speed_at_rest = 0.0, max_penetration = 0.0;
  int contact_cycles = 0;
  for (int k = 1; k <= 1500; ++k) {
    // Stand-in for forward kinematics: the hand pose of the previous cycle.
    const testing::DemoSceneStep step =
        testing::demo_scene_step(scene, scene_data, solver, solver_data, p.geometry, sim->diagnostics());
    const demo_env::WrenchRequest& request = step.request;
    ASSERT_EQ(step.solved.status, tension::TensionStatus::kOptimal) << "cycle " << k;
    gateway.submit_command(step.command, k * kMs);
    ASSERT_TRUE(gateway.cycle(k * kMs, reading).ok());
    const SimDiagnostics& after = sim->diagnostics();
    max_penetration = std::max(max_penetration, after.hand_pose.position_m.x() - touch_x);
    if (request.wall_contact) ++contact_cycles;
    if (k > 1000) {
      // At rest against the wall: the felt force is the requested one.
      worst_force_error = std::max(worst_force_error, (after.felt.force_n - request.force_n).norm());
      speed_at_rest = std::max(speed_at_rest, after.hand_velocity_mps.norm());
    }
  }
  const SimDiagnostics& d = sim->diagnostics();
  // Equilibrium: k_hand (touch + overshoot - x) + push = k_wall (x - touch).
  const SimParams params;
  const double k_hand = params.hand.stiffness_n_per_m, k_wall = scene.wall_stiffness_n_per_m;
  const double expected_depth = (k_hand * overshoot + push) / (k_hand + k_wall);
  const double depth = d.hand_pose.position_m.x() - touch_x;
  std::printf("wall: penetration %.2f mm (predicted %.2f mm, max %.2f mm), felt x %.2f N, worst |felt - requested| "
              "%.3f N at rest, speed at rest %.4f m/s\n",
              depth * 1e3, expected_depth * 1e3, max_penetration * 1e3, d.felt.force_n.x(), worst_force_error,
              speed_at_rest);
  EXPECT_GT(contact_cycles, 500);
  EXPECT_NEAR(depth, expected_depth, 1e-3);
  EXPECT_LT(d.felt.force_n.x(), -0.5 * k_wall * expected_depth);
  EXPECT_LT(worst_force_error, 1.0);
  EXPECT_LT(speed_at_rest, 0.01);
  EXPECT_EQ(gateway.safety_counters().commands_rejected_non_finite, 0u);
}

}  // namespace
}  // namespace hx::cable_gateway
