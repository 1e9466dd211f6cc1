// In-process: the hand pushes 10 N into the demo scene's wall (as in
// wall_contact_test), then the commands stop. The guard times out and ramps
// to Tmin; the measured tensions must follow to Tmin within the timeout +
// 10 ms and stay there (no slack, no snap).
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

struct SafeRun {
  double settle_ms = -1;          // after the last command: every measured |T - Tmin| <= band from here on
  double worst_after_15ms_n = 0;  // max measured |T - Tmin| from timeout + 10 ms on
  double commanded_at_15ms_n = 0; // max |commanded - Tmin| at timeout + 10 ms
  double lowest_n = 1e9, highest_n = 0;  // true string tensions after the last command
};

SafeRun run_safe(const std::string& section, double slew, double band_n, double ramp_ms = 7) {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  const Platform p = load_platform(hx::load_config(std::string(dir ? dir : HX_SOURCE_DIR_FALLBACK) +
                                                   "/config/cable/platform.yaml"));
  demo_env::DemoEnvironmentModel scene;
  scene.wall_stiffness_n_per_m = 15000;
  demo_env::DemoEnvironmentData scene_data = demo_env::make_demo_environment_data(scene);
  tension::EffectorPose start;
  start.grasp_radius_m = p.geometry.grasp_radius_max_m;
  const double touch_x = scene.frame_half_width_m.x() - start.grasp_radius_m;
  auto driver = std::make_unique<SimCableDriver>(
      p, std::make_unique<WallPushHandTrajectory>(start, touch_x, 0.3, 5.0, 0.005));
  SimCableDriver* sim = driver.get();
  SafetyParams safety;
  safety.command = cable_command_limits(p.geometry);
  safety.slew_rate_n_per_s = slew;
  safety.safe_ramp_ns = static_cast<std::int64_t>(ramp_ms * 1e6);
  CableGateway gateway(std::move(driver), safety);
  EXPECT_TRUE(gateway.configure(hx::parse_config(section, "inline"), 0).ok);
  const auto solver = tension::make_tension_distribution_model(p.geometry);
  tension::TensionDistributionData solver_data;
  CableReading reading;
  constexpr int kLastCommand = 1500;
  SafeRun run;
  const double tmin = p.geometry.tension_min_n;
  for (int k = 1; k <= kLastCommand + 100; ++k) {
    if (k <= kLastCommand) {
      const testing::DemoSceneStep step =
          testing::demo_scene_step(scene, scene_data, solver, solver_data, p.geometry, sim->diagnostics());
      gateway.submit_command(step.command, k * kMs);
    }
    EXPECT_TRUE(gateway.cycle(k * kMs, reading).ok());
    if (k <= kLastCommand) continue;
    const double after_ms = k - kLastCommand;
    double deviation = 0;
    for (int s = 0; s < kStringCount; ++s) {
      const double t = sim->diagnostics().true_tensions_n[s];
      deviation = std::max(deviation, std::abs(reading.tensions_n[s] - tmin));
      run.lowest_n = std::min(run.lowest_n, t);
      run.highest_n = std::max(run.highest_n, t);
    }
    if (deviation > band_n) run.settle_ms = -1;
    else if (run.settle_ms < 0) run.settle_ms = after_ms;
    if (after_ms >= 15) run.worst_after_15ms_n = std::max(run.worst_after_15ms_n, deviation);
    if (after_ms == 15) {
      for (int s = 0; s < kStringCount; ++s) {
        run.commanded_at_15ms_n =
            std::max(run.commanded_at_15ms_n, std::abs(gateway.last_setpoint().tensions_n[s] - tmin));
      }
    }
  }
  return run;
}

// Criteria, from timeout + 10 ms = 15 ms after the last command on: the
// gateway commands Tmin, and every measured tension stays within 1 N of it
// (within the hybrid loop's tracking error while the released hand
// accelerates: the free-space test allows 1 N of felt force), and no string
// snaps above what it carried before.
TEST(SafeStateTest, MeasuredTensionsReachTminWithinTheTimeoutPlus10ms) {
  const SafeRun r = run_safe("{hand: {}}", 3000, 0.25);  // the default 7 ms ramp
  std::printf("safe ramp 7 ms: commanded at 15 ms within %.3f N of Tmin; measured within 0.25 N from %.0f ms on, worst "
              "|T - Tmin| from 15 ms on %.2f N; true tensions after the last command %.2f..%.2f N\n",
              r.commanded_at_15ms_n, r.settle_ms, r.worst_after_15ms_n, r.lowest_n, r.highest_n);
  EXPECT_LT(r.commanded_at_15ms_n, 1e-9);
  EXPECT_LT(r.worst_after_15ms_n, 1.0);
  EXPECT_LT(r.highest_n, 9.7 + 0.1);  // the most any string carried before (9.68 N): no snap
  EXPECT_GT(r.settle_ms, 0.0);
  EXPECT_LE(r.settle_ms, 25.0);
  // The reason for the ramp: released in one step (at the slew rate, 3 ms
  // here) the pulleys are thrown outward, the strings go slack and snap.
  const SafeRun step = run_safe("{hand: {}}", 3000, 0.25, 0.0);
  std::printf("released at the slew rate: true tensions %.2f..%.2f N, worst |T - Tmin| from 15 ms on %.2f N\n",
              step.lowest_n, step.highest_n, step.worst_after_15ms_n);
  EXPECT_EQ(step.lowest_n, 0.0);
  EXPECT_GT(step.worst_after_15ms_n, 2.0);
  EXPECT_GT(step.worst_after_15ms_n, 3.0 * r.worst_after_15ms_n);
}

}  // namespace
}  // namespace hx::cable_gateway
