// In-process closed loop of the local grasp stop: the sim hand closes its
// fingers (1 kN/m towards 40 mm, i.e. ~20 N of squeeze at 60 mm) around an
// object of radius 60 mm; each 1 kHz cycle the "solver" runs the real forward
// kinematics on the reported lengths, the optimal tensions for a zero wrench
// and the grasp stop terms, and the gateway's inner loop closes the stop.
// Checked against the simulation's truth: the radius the sim hand reaches.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/sim_driver.h"
#include "hx/tension/forward_kinematics.h"
#include "hx/tension/grasp_stop.h"
#include "hx/tension/tension_distribution.h"

namespace hx::cable_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct GraspRun {
  double min_m = 1, max_m = 0, mean_m = 0;  // over the last second
  double stop_force_n = 0;                  // at the end
  double worst_estimate_error_m = 0;        // |r_hat - r_true| over the last second
};

GraspRun run_grasp(bool with_stop, double stiffness, double damping, double integral, double controller_rate_hz) {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  const Platform p = load_platform(hx::load_config(std::string(dir ? dir : HX_SOURCE_DIR_FALLBACK) +
                                                   "/config/cable/platform.yaml"));
  tension::EffectorPose start;
  start.position_m = Eigen::Vector3d(0.0, 0.0, -0.05);
  start.grasp_radius_m = 0.085;
  constexpr double kObjectRadius = 0.060;
  auto driver = std::make_unique<SimCableDriver>(
      p, std::make_unique<GraspClosingHandTrajectory>(start, 0.040, 0.05, /*start_s=*/0.3));
  SimCableDriver* sim = driver.get();
  SafetyParams safety;
  safety.command = cable_command_limits(p.geometry);
  CableGateway gateway(std::move(driver), safety);
  const std::string section = "{hand: {}, controller: {rate_hz: " + std::to_string(controller_rate_hz) + "}}";
  EXPECT_TRUE(gateway.configure(hx::parse_config(section, "inline"), 0).ok);
  const auto fk_model = tension::make_forward_kinematics_model(p.geometry);
  tension::ForwardKinematicsData fk_data;
  const auto td_model = tension::make_tension_distribution_model(p.geometry);
  tension::TensionDistributionData td_data;
  tension::GraspStopData stop_data;

  CableReading reading;
  EXPECT_TRUE(sim->read(0, reading) == DriverStatus::ok);
  GraspRun run;
  int n = 0;
  constexpr int kCycles = 2500;
  for (int k = 1; k <= kCycles; ++k) {
    const tension::ForwardKinematicsResult fk = tension::solve_forward_kinematics(fk_model, fk_data, reading.lengths_m);
    EXPECT_EQ(fk.status, tension::ForwardKinematicsStatus::kConverged) << "cycle " << k;
    const tension::TensionResult t = tension::distribute_tension(
        td_model, td_data, tension::structure_matrix(p.geometry, fk.pose), tension::Wrench6::Zero());
    CableSetpoint command;
    for (int s = 0; s < kStringCount; ++s) command.tensions_n[s] = t.tension_n[s];
    const tension::GraspStopTerms terms = tension::grasp_stop_terms(tension::structure_matrix_with_grasp(p.geometry, fk.pose), stop_data);
    EXPECT_TRUE(terms.valid);
    GraspStop& stop = command.grasp_stop;
    stop.active = with_stop && terms.valid;
    stop.radius_m = kObjectRadius;
    stop.stiffness_n_per_m = stiffness;
    stop.damping_n_s_per_m = damping;
    stop.integral_n_per_m_s = integral;
    stop.force_limit_n = 30.0;
    stop.reference_radius_m = fk.pose.grasp_radius_m;
    command.lengths_m = reading.lengths_m;  // the linearisation point: the lengths the pose was solved from
    stop.radius_per_length = terms.radius_per_length;
    stop.tension_per_grasp_n = terms.tension_per_grasp_n;
    gateway.submit_command(command, k * kMs);
    EXPECT_TRUE(gateway.cycle(k * kMs, reading).ok());
    const SimDiagnostics& d = sim->diagnostics();
    if (k > kCycles - 1000) {
      const double r = d.hand_pose.grasp_radius_m;
      run.min_m = std::min(run.min_m, r);
      run.max_m = std::max(run.max_m, r);
      run.mean_m += r;
      ++n;
      if (with_stop) {
        run.worst_estimate_error_m = std::max(run.worst_estimate_error_m, std::abs(d.grasp_stop_radius_estimate_m - r));
      }
    }
    run.stop_force_n = d.grasp_stop_force_n;
  }
  run.mean_m /= n;
  return run;
}

TEST(GraspStopLoopTest, FingersStopAtTheObjectWithin1mm) {
  // Without the stop the fingers close to 45 mm (40 mm minus what the strings' Tmin opens).
  const GraspRun free = run_grasp(false, 0, 0, 0, 1000);
  std::printf("without the stop: radius %.2f-%.2f mm\n", free.min_m * 1e3, free.max_m * 1e3);
  EXPECT_LT(free.max_m, 0.050);
  // The stop of config/cable/demo_env.yaml at the paper's 1 kHz inner rate.
  // (Sweep at 1 kHz: 20 kN/m without integral holds 59.24 mm, 30 kN/m and
  // more oscillate +-1 mm; k_i 1e6 oscillates.)
  const GraspRun held = run_grasp(true, 10000, 30, 2e5, 1000);
  std::printf("with the stop (10 kN/m, 30 N s/m, k_i 2e5 N/(m s)): radius %.3f-%.3f mm (mean %.3f), stop force %.2f N, "
              "worst |r_hat - r| %.3f mm\n",
              held.min_m * 1e3, held.max_m * 1e3, held.mean_m * 1e3, held.stop_force_n,
              held.worst_estimate_error_m * 1e3);
  EXPECT_NEAR(held.min_m, 0.060, 1e-3);
  EXPECT_NEAR(held.max_m, 0.060, 1e-3);
  EXPECT_LT(held.max_m - held.min_m, 0.2e-3);  // at rest: no oscillation
  EXPECT_LT(held.worst_estimate_error_m, 0.2e-3);
  EXPECT_GT(held.stop_force_n, 5.0);  // the stop, not the strings' Tmin, holds the squeeze
}

}  // namespace
}  // namespace hx::cable_gateway
