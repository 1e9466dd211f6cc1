// Sim driver + inner loop + gateway: tension tracking with the hand still,
// sensor noise and encoder quantization seen through read(), free-space
// felt force in hybrid vs position-only mode, the real BVH hand, and the
// gateway's timeout ramp on the simulated units. Fixed seeds throughout.
#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/sim_driver.h"
#include "hx/tension/tension_distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

namespace hx::cable_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::string source_dir() {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  return dir ? dir : HX_SOURCE_DIR_FALLBACK;
}

Platform platform() { return load_platform(hx::load_config(source_dir() + "/config/cable/platform.yaml")); }

tension::EffectorPose centre_pose() {
  tension::EffectorPose pose;
  pose.grasp_radius_m = 0.085;
  return pose;
}

CableSetpoint equal_tensions(double t) {
  CableSetpoint s;
  s.tensions_n.fill(t);
  return s;
}

TEST(SimDriverTest, ReadBeforeConfigureFails) {  // lifecycle
  const Platform p = platform();
  SimCableDriver driver(p, std::make_unique<ConstantHandTrajectory>(centre_pose()));
  CableReading reading;
  EXPECT_EQ(driver.read(0, reading), DriverStatus::not_configured);
  EXPECT_EQ(driver.write(0, CableSetpoint{}), DriverStatus::not_configured);
  EXPECT_EQ(driver.activate(0), DriverStatus::not_configured);
  EXPECT_EQ(driver.deactivate(0), DriverStatus::not_configured);
}

TEST(SimDriverTest, StartsWithCommandEqualsState) {  // taut at Tmin, hand at rest
  const Platform p = platform();
  SimCableDriver driver(p, std::make_unique<ConstantHandTrajectory>(centre_pose()));
  ASSERT_TRUE(driver.configure(SimParams{}).ok);
  CableReading reading;
  ASSERT_EQ(driver.read(0, reading), DriverStatus::ok);
  const auto lengths = tension::string_lengths(p.geometry, centre_pose());
  for (int s = 0; s < kStringCount; ++s) {
    EXPECT_NEAR(driver.diagnostics().true_tensions_n[s], p.geometry.tension_min_n, 1e-9);
    EXPECT_NEAR(reading.lengths_m[s], lengths[s], 2e-4);
  }
}

TEST(SimDriverTest, TracksConstantTensionWithHandStill) {  // inner loop: error < 0.1 N after settling
  const Platform p = platform();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> tension(2.0, 12.0);
  for (int trial = 0; trial < 3; ++trial) {
    SimCableDriver driver(p, std::make_unique<ConstantHandTrajectory>(centre_pose()));
    SimParams params;
    params.seed = 10 + trial;
    ASSERT_TRUE(driver.configure(params).ok);
    CableSetpoint set = equal_tensions(5.0);
    if (trial > 0) {
      for (double& t : set.tensions_n) t = tension(rng);
    }
    double worst = 0.0;
    for (int cycle = 0; cycle < 1000; ++cycle) {
      ASSERT_EQ(driver.write(0, set), DriverStatus::ok);
      if (cycle >= 300) {
        for (int s = 0; s < kStringCount; ++s) {
          worst = std::max(worst, std::abs(driver.diagnostics().true_tensions_n[s] - set.tensions_n[s]));
        }
      }
    }
    std::printf("trial %d: worst tension error after 0.3 s: %.4f N\n", trial, worst);
    EXPECT_LT(worst, 0.1) << "trial " << trial;
  }
}

TEST(SimDriverTest, SensorNoiseAndEncoderQuantizationSeenThroughRead) {  // sigma / 2 on T, q steps on l
  const Platform p = platform();
  SimCableDriver driver(p, std::make_unique<SinusoidHandTrajectory>(centre_pose(), Eigen::Vector3d(0.03, 0.0, 0.0), 0.5));
  SimParams params;
  params.stretch_compensation = false;
  params.unit.force_sensor.noise_sigma_n = 0.2;
  ASSERT_TRUE(driver.configure(params).ok);
  const double q = p.encoder.length_quantum_m();
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  CableReading first, reading;
  driver.read(0, first);
  double largest_change = 0.0;
  for (int cycle = 0; cycle < 3000; ++cycle) {
    driver.write(0, equal_tensions(3.0));
    driver.read(0, reading);
    for (int s = 0; s < kStringCount; ++s) {
      const double steps = (reading.lengths_m[s] - first.lengths_m[s]) / q;
      ASSERT_NEAR(steps, std::round(steps), 1e-6);
      largest_change = std::max(largest_change, std::abs(reading.lengths_m[s] - first.lengths_m[s]));
    }
    // The sample was taken at the end of the cycle: compare with the true tension then.
    const double e = reading.tensions_n[0] - driver.diagnostics().true_tensions_n[0];
    sum += e;
    sum2 += e * e;
    ++n;
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sigma, 0.1, 0.01);  // reading noise 0.2 N on 2 T -> 0.1 N on T
  // The string moved: many counts.
  EXPECT_GT(largest_change / q, 100.0);
}

struct FeltForce {
  double max_n = 0.0;
  double rms_n = 0.0;
  double max_dynamic_n = 0.0;  // felt minus the static wrench of the set tensions at the hand's pose
  double max_speed_mps = 0.0;
  int slack_cycles = 0;
  int solver_failures = 0;
};

enum class Setpoints { equal_tmin, optimal_zero_wrench };

/// Closed loop in process. The set tensions are either constant and equal
/// (Tmin: a zero wrench at the centre pose only) or hx_tension's optimal
/// distribution for a zero wrench (6-DOF, continuity on) at the hand pose of
/// the previous cycle. That pose, a stand-in for a 1 ms old forward
/// kinematics result, also gives the length references of position-only mode.
void run_free_space(ControlMode mode, std::unique_ptr<HandTrajectory> trajectory, double seconds, FeltForce& felt,
                    Setpoints setpoints = Setpoints::equal_tmin) {
  const Platform p = platform();
  SimCableDriver driver(p, std::move(trajectory));
  EXPECT_TRUE(driver.configure(SimParams{}).ok);
  CableSetpoint set = equal_tensions(p.geometry.tension_min_n);
  set.mode = mode;
  tension::TensionDistributionOptions options;
  options.continuity = true;
  options.continuity_slack_n = 0.5;
  const tension::TensionDistributionModel solver = tension::make_tension_distribution_model(p.geometry, options);
  tension::TensionDistributionData solver_data;
  double sum2 = 0.0;
  int n = 0;
  const int cycles = static_cast<int>(seconds * 1000);
  for (int cycle = 0; cycle < cycles; ++cycle) {
    const tension::EffectorPose& estimate = driver.diagnostics().hand_pose;
    set.lengths_m = tension::string_lengths(p.geometry, estimate);
    if (setpoints == Setpoints::optimal_zero_wrench) {
      const tension::TensionResult solved = tension::distribute_tension(
          solver, solver_data, tension::structure_matrix(p.geometry, estimate), tension::Wrench6::Zero());
      // Outside the zero-wrench-feasible workspace (strongly rotated
      // effector) the solver returns Tmin everywhere: counted.
      if (solved.status != tension::TensionStatus::kOptimal) ++felt.solver_failures;
      for (int s = 0; s < kStringCount; ++s) set.tensions_n[s] = solved.tension_n[s];
    }
    EXPECT_EQ(driver.write(0, set), DriverStatus::ok);
    if (cycle < 500) continue;  // start-up transient
    const SimDiagnostics& d = driver.diagnostics();
    const double f = d.felt.force_n.norm();
    const StringWrench expected = string_wrench(p.geometry, d.hand_pose, set.tensions_n);
    felt.max_n = std::max(felt.max_n, f);
    felt.max_dynamic_n = std::max(felt.max_dynamic_n, (d.felt.force_n - expected.force_n).norm());
    felt.max_speed_mps = std::max(felt.max_speed_mps, d.hand_velocity_mps.norm());
    for (double t : d.true_tensions_n) {
      if (t <= 0.0) {
        ++felt.slack_cycles;
        break;
      }
    }
    sum2 += f * f;
    ++n;
  }
  felt.rms_n = std::sqrt(sum2 / std::max(1, n));
}

TEST(SimDriverTest, FreeSpaceFeltForceHybridVersusPositionOnly) {  // paper sec. 4: < 1 N hybrid
  // +-60 mm along a diagonal at 2.65 Hz: peak speed 2 pi 2.65 0.06 = 1.0 m/s.
  const Eigen::Vector3d amplitude = Eigen::Vector3d(0.08, 0.04, 0.04).normalized() * 0.06;
  auto make = [&] { return std::make_unique<SinusoidHandTrajectory>(centre_pose(), amplitude, 2.65); };
  FeltForce hybrid, position, optimal;
  run_free_space(ControlMode::hybrid, make(), 3.0, hybrid);
  run_free_space(ControlMode::position_only, make(), 3.0, position);
  run_free_space(ControlMode::hybrid, make(), 3.0, optimal, Setpoints::optimal_zero_wrench);
  std::printf("free space, optimal zero-wrench tensions, hybrid: felt max %.3f N, rms %.3f N, slack cycles %d\n",
              optimal.max_n, optimal.rms_n, optimal.slack_cycles);
  EXPECT_LT(optimal.max_n, 1.0);
  EXPECT_EQ(optimal.slack_cycles, 0);
  EXPECT_EQ(optimal.solver_failures, 0);
  std::printf("free space, equal Tmin tensions, hand up to %.2f m/s:\n"
              "  hybrid:        felt max %.3f N, rms %.3f N, dynamic max %.3f N, slack cycles %d\n"
              "  position only: felt max %.3f N, rms %.3f N, dynamic max %.3f N, slack cycles %d\n",
              hybrid.max_speed_mps, hybrid.max_n, hybrid.rms_n, hybrid.max_dynamic_n, hybrid.slack_cycles,
              position.max_n, position.rms_n, position.max_dynamic_n, position.slack_cycles);
  EXPECT_GT(hybrid.max_speed_mps, 0.9);
  EXPECT_LT(hybrid.max_n, 1.0);
  EXPECT_EQ(hybrid.slack_cycles, 0);
  EXPECT_GT(position.max_n, 2.0 * hybrid.max_n);
  EXPECT_GT(position.rms_n, 2.0 * hybrid.rms_n);
  EXPECT_GT(position.max_dynamic_n, 2.0 * hybrid.max_dynamic_n);
}

TEST(SimDriverTest, FreeSpaceWithMotionCaptureHand) {  // real RightHand motion, both modes
  const BvhClip clip = load_bvh_file("/usr/share/assimp/models/BVH/01_01.bvh");
  for (double rotation_scale : {0.0, 0.5}) {
    BvhMapping mapping;
    mapping.fit_half_extent_m = Eigen::Vector3d::Constant(0.15);
    mapping.rotation_scale = rotation_scale;
    FeltForce hybrid, position;
    run_free_space(ControlMode::hybrid, std::make_unique<BvhHandTrajectory>(clip, mapping), 8.0, hybrid);
    run_free_space(ControlMode::position_only, std::make_unique<BvhHandTrajectory>(clip, mapping), 8.0, position);
    std::printf("BVH RightHand (rotation scale %.1f), hand up to %.2f m/s:\n"
                "  hybrid:        felt max %.3f N, rms %.3f N, dynamic max %.3f N, slack cycles %d\n"
                "  position only: felt max %.3f N, rms %.3f N, dynamic max %.3f N, slack cycles %d\n",
                rotation_scale, hybrid.max_speed_mps, hybrid.max_n, hybrid.rms_n, hybrid.max_dynamic_n,
                hybrid.slack_cycles, position.max_n, position.rms_n, position.max_dynamic_n, position.slack_cycles);
    EXPECT_LT(hybrid.max_dynamic_n, 1.0);
    EXPECT_EQ(hybrid.slack_cycles, 0);
    EXPECT_GT(position.max_dynamic_n, 2.0 * hybrid.max_dynamic_n);
    FeltForce optimal;
    run_free_space(ControlMode::hybrid, std::make_unique<BvhHandTrajectory>(clip, mapping), 8.0, optimal,
                   Setpoints::optimal_zero_wrench);
    std::printf("  hybrid, optimal zero-wrench tensions: felt max %.3f N, rms %.3f N, slack cycles %d, "
                "cycles outside the zero-wrench workspace %d\n",
                optimal.max_n, optimal.rms_n, optimal.slack_cycles, optimal.solver_failures);
    // With the mocap rotation the effector leaves the zero-wrench-feasible
    // workspace at times; the solver's fallback (Tmin everywhere) then jumps
    // (no guard slew limiting here): reported, not asserted.
    if (rotation_scale == 0.0) {
      EXPECT_EQ(optimal.slack_cycles, 0);
      EXPECT_EQ(optimal.solver_failures, 0);
      EXPECT_LT(optimal.max_n, 1.0);
    }
  }
}

TEST(SimDriverTest, RepoConfigRunsThroughGateway) {  // config/cable/gateway.yaml end to end
  const GatewayConfig config = load_gateway_config(source_dir() + "/config/cable/gateway.yaml");
  CableGateway gateway(make_driver(config.driver_name, config.platform), config.safety);
  const ConfigureResult result = gateway.configure(config.driver_section, 0);
  ASSERT_TRUE(result.ok) << result.message;
  CableReading reading;
  for (int k = 1; k <= 2000; ++k) {
    gateway.submit_command(equal_tensions(2.0), k * kMs);
    ASSERT_TRUE(gateway.cycle(k * kMs, reading).ok());
  }
  for (int s = 0; s < kStringCount; ++s) {
    EXPECT_NEAR(reading.tensions_n[s], 2.0, 0.3);
    EXPECT_TRUE(std::isfinite(reading.lengths_m[s]));
  }
  EXPECT_EQ(reading.stamp_ns, 1999 * kMs);  // read before the cycle's write
  ASSERT_NE(gateway.driver().ground_truth(), nullptr);  // the sim says what only it knows
  EXPECT_TRUE(tension::pose_inside_frame(config.platform.geometry, gateway.driver().ground_truth()->hand_pose));
}

TEST(SimDriverTest, TheUnitsLoopTakesTheirMotorStringAndStretchCompensation) {  // unit_inner_loop_params
  const GatewayConfig config = load_gateway_config(source_dir() + "/config/cable/gateway.yaml");
  SimParams sim = load_sim_params(config.driver_section, config.platform);
  sim.unit.motor.max_force_n = 31.5;
  sim.unit.string.axial_stiffness_n = 12345.0;
  sim.stretch_compensation = !sim.stretch_compensation;
  const InnerLoopParams loop = unit_inner_loop_params(sim);
  EXPECT_EQ(loop.max_force_n, 31.5);
  EXPECT_EQ(loop.axial_stiffness_n, 12345.0);
  EXPECT_EQ(loop.stretch_compensation, sim.stretch_compensation);
  // The rest is the controller section as it was read.
  EXPECT_EQ(loop.rate_hz, sim.controller.rate_hz);
  EXPECT_EQ(loop.min_force_n, sim.controller.min_force_n);
}

// gateway.clock: realtime by default; lockstep parsed; a bad value names file:line and the value.
TEST(SimDriverTest, GatewayClockIsRealtimeUnlessLockstepAndABadOneIsNamed) {
  const std::string repo = source_dir() + "/config/cable/gateway.yaml";
  EXPECT_FALSE(load_gateway_config(repo).lockstep);
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& gateway_keys) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << "gateway:\n  platform: " << source_dir() << "/config/cable/platform.yaml\n  driver: sim\n"
                        << gateway_keys << "sim: {}\n";
    return path;
  };
  const GatewayConfig lockstep = load_gateway_config(write("lockstep.yaml", "  clock: lockstep\n  lockstep_wait_ms: 20\n"));
  EXPECT_TRUE(lockstep.lockstep);
  EXPECT_EQ(lockstep.lockstep_wait_ns, 20'000'000);
  const std::string bad = write("bad_clock.yaml", "  clock: wallclock\n");
  try {
    load_gateway_config(bad);
    ADD_FAILURE() << "clock: wallclock accepted";
  } catch (const hx::ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(bad + ":4"), std::string::npos) << message;
    EXPECT_NE(message.find("'wallclock'"), std::string::npos) << message;
  }
  EXPECT_THROW(load_gateway_config(write("bad_wait.yaml", "  clock: lockstep\n  lockstep_wait_ms: 0\n")), hx::ConfigError);
}

TEST(SimDriverTest, GatewayTimeoutRampsUnitsToTmin) {  // safe state on the simulated units
  const Platform p = platform();
  SafetyParams safety;
  safety.command = cable_command_limits(p.geometry);
  auto driver = std::make_unique<SimCableDriver>(p, std::make_unique<ConstantHandTrajectory>(centre_pose()));
  SimCableDriver* sim = driver.get();
  CableGateway gateway(std::move(driver), safety);
  ASSERT_TRUE(gateway.configure(hx::parse_config("{hand: {}}", "inline"), 0).ok);
  CableReading reading;
  std::int64_t now = 0;
  for (int k = 1; k <= 300; ++k) {
    now = k * kMs;
    gateway.submit_command(equal_tensions(20.0), now);
    gateway.cycle(now, reading);
  }
  EXPECT_NEAR(sim->diagnostics().true_tensions_n[0], 20.0, 0.2);
  const std::int64_t stop = now;
  std::int64_t setpoint_reached = -1, units_reached = -1;
  for (int k = 1; k <= 50; ++k) {
    now = stop + k * kMs;
    gateway.cycle(now, reading);
    if (setpoint_reached < 0 && gateway.last_setpoint().tensions_n[0] == p.geometry.tension_min_n) setpoint_reached = now;
    double worst = 0.0;
    for (double t : sim->diagnostics().true_tensions_n) worst = std::max(worst, std::abs(t - p.geometry.tension_min_n));
    if (units_reached < 0 && worst < 0.5) units_reached = now;
  }
  std::printf("timeout: setpoint at Tmin %.1f ms after the last command, units within 0.5 N after %.1f ms\n",
              (setpoint_reached - stop) * 1e-6, (units_reached - stop) * 1e-6);
  ASSERT_GT(setpoint_reached, 0);
  EXPECT_LE(setpoint_reached - stop, safety.command_timeout_ns + 10 * kMs);
  ASSERT_GT(units_reached, 0);
  // The units follow the ramp through the inner loop: allow its settling.
  EXPECT_LE(units_reached - stop, safety.command_timeout_ns + 10 * kMs + 15 * kMs);
  EXPECT_EQ(gateway.safety_counters().timeouts, 1u);
  EXPECT_TRUE(gateway.safety_counters().timed_out);
}

}  // namespace
}  // namespace hx::cable_gateway
