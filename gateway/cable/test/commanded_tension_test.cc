// What the gateway reports as commanded is what the inner loop set (issue
// 22, point 6), and the motor limit holds under a stop with extreme gains.
//  - A third-party sequence: a grasp stop at its force limit with a pattern
//    of 0.1 N per N, then the pattern jumping to 1e300 per N (clamped to
//    100 per N by the guard). The reading's commanded tensions must equal
//    what the loop regulated towards in that period (the setpoint written
//    plus the stop force the loop applied times the pattern it applied) and
//    stay within Tmax; the old report (the previous period's stop force
//    times the new pattern) would have said about 1005 N.
//  - A stop with the largest gains the guard lets through, squeezed by the
//    simulated hand: the motors never pull past max_force_n, and a measured
//    string tension above it happens only while that string's reel is being
//    pulled out by it (a back-driven reel: the string's tension exceeds the
//    saturated motor's force, and the difference accelerates the reel).
#include <gtest/gtest.h>

#include <cmath>
#include <array>
#include <cstdlib>

#include "hx/cable_gateway/cable_gateway.h"
#include "hx/cable_gateway/sim_driver.h"

namespace hx::cable_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

Platform platform() {
  const char* dir = std::getenv("HX_SOURCE_DIR");
  return load_platform(
      hx::load_config(std::string(dir ? dir : HX_SOURCE_DIR_FALLBACK) + "/config/cable/platform.yaml"));
}

/// The simulated hand closes its fingers towards 40 mm from 85 mm at 50 mm/s.
struct SqueezedStop {
  explicit SqueezedStop(const Platform& p) {
    tension::EffectorPose start;
    start.position_m = Eigen::Vector3d(0.0, 0.0, -0.05);
    start.grasp_radius_m = 0.085;
    auto driver = std::make_unique<SimCableDriver>(
        p, std::make_unique<GraspClosingHandTrajectory>(start, 0.040, 0.05, /*start_s=*/0.05));
    sim = driver.get();
    SafetyParams safety;
    safety.command = cable_command_limits(p.geometry);
    gateway = std::make_unique<CableGateway>(std::move(driver), safety);
    EXPECT_TRUE(gateway->configure(hx::parse_config("{hand: {}}", "inline"), 0).ok);
  }
  /// 5 N on every string; an active stop at 85 mm, the fingers estimated at 60 mm (25 mm inside it).
  static CableSetpoint command(const CableReading& reading, double tension_per_grasp, double stiffness,
                               double integral, double force_limit_n) {
    CableSetpoint c;
    c.tensions_n.fill(5.0);
    c.lengths_m = reading.lengths_m;
    GraspStop& stop = c.grasp_stop;
    stop.active = true;
    stop.radius_m = 0.085;
    stop.reference_radius_m = 0.060;
    stop.stiffness_n_per_m = stiffness;
    stop.damping_n_s_per_m = 0.0;
    stop.integral_n_per_m_s = integral;
    stop.force_limit_n = force_limit_n;
    stop.radius_per_length.fill(0.0);  // r_hat = the reference radius
    stop.tension_per_grasp_n.fill(tension_per_grasp);
    return c;
  }
  SimCableDriver* sim = nullptr;
  std::unique_ptr<CableGateway> gateway;
};

TEST(CommandedTensionTest, StateReportsTheTensionsTheInnerLoopSetWhenThePatternJumps) {
  const Platform p = platform();
  const double tmax = p.geometry.tension_max_n;
  SqueezedStop run(p);
  CableReading reading;
  ASSERT_EQ(run.sim->read(0, reading), DriverStatus::ok);
  double worst_excess_n = -1e9, worst_mismatch_n = 0.0, old_report_max_n = 0.0;
  int jumps = 0;
  for (int k = 1; k <= 2000; ++k) {
    // Every 100 ms the pattern jumps for 10 ms from 0.1 to 1e300 per N.
    const bool jump = k % 100 >= 90;
    jumps += jump;
    const CableSetpoint command =
        SqueezedStop::command(reading, jump ? 1e300 : 0.1, /*stiffness=*/10'000.0, /*integral=*/2e5, /*limit=*/10.0);
    // What the loop will run with next period, and the force it applied last period.
    const CableSetpoint written_before = run.gateway->last_setpoint();
    const double stop_force_before = run.sim->diagnostics().grasp_stop_force_n;
    run.gateway->submit_command(command, k * kMs);
    ASSERT_TRUE(run.gateway->cycle(k * kMs, reading).ok()) << "cycle " << k;
    const GraspStop& guarded = run.gateway->last_setpoint().grasp_stop;
    if (k == 1) continue;  // the first reading covers activate()'s Tmin, not a setpoint written
    for (int s = 0; s < kStringCount; ++s) {
      // Recomputed from what was written and applied in the period the reading covers.
      const double set = written_before.tensions_n[s] + reading.grasp_stop_force_n * written_before.grasp_stop.tension_per_grasp_n[s];
      worst_mismatch_n = std::max(worst_mismatch_n, std::abs(reading.commanded_tensions_n[s] - set));
      worst_excess_n = std::max(worst_excess_n, reading.commanded_tensions_n[s] - tmax);
      // The report before issue 22: the previous period's stop force times the new pattern.
      old_report_max_n = std::max(old_report_max_n, run.gateway->last_setpoint().tensions_n[s] +
                                                        stop_force_before * guarded.tension_per_grasp_n[s]);
    }
  }
  std::printf("[commanded] %d jump cycles: commanded - Tmax at most %.3f N, |commanded - recomputed| at most %.2e N; "
              "the old report would have said up to %.1f N\n",
              jumps, worst_excess_n, worst_mismatch_n, old_report_max_n);
  EXPECT_GT(old_report_max_n, 500.0) << "the sequence must reach the case the old report got wrong";
  EXPECT_LE(worst_excess_n, 1e-9);
  EXPECT_LE(worst_mismatch_n, 1e-9);
}

TEST(CommandedTensionTest, MotorsNeverPassTheirLimitATensionAboveItOnlyBackDrivesItsReel) {
  const Platform p = platform();
  SqueezedStop run(p);
  const InnerLoopParams& loop = run.sim->params().controller;
  const tension::GraspStopLimits limits = tension::grasp_stop_limits(p.geometry);
  CableReading reading;
  ASSERT_EQ(run.sim->read(0, reading), DriverStatus::ok);
  // The free (paid-out) length of each string over the last 3 cycles.
  std::array<StringArray, 3> payout{};
  payout.fill(run.sim->diagnostics().free_lengths_m);
  std::array<int, kStringCount> run_above{};
  double highest_tension_n = 0.0, highest_motor_n = -1e9, lowest_motor_n = 1e9;
  int above_limit = 0, above_limit_reel_not_pulled_out = 0;
  for (int k = 1; k <= 2000; ++k) {
    // The largest gains the guard lets through, every 10th command with the pattern at its clamp.
    const CableSetpoint command = SqueezedStop::command(reading, k % 10 == 0 ? 1e300 : 2.0, 1e12, 1e12, 1e12);
    run.gateway->submit_command(command, k * kMs);
    ASSERT_TRUE(run.gateway->cycle(k * kMs, reading).ok());
    const SimDiagnostics& d = run.sim->diagnostics();
    for (int s = 0; s < kStringCount; ++s) {
      highest_motor_n = std::max(highest_motor_n, d.motor_forces_n[s]);
      lowest_motor_n = std::min(lowest_motor_n, d.motor_forces_n[s]);
      highest_tension_n = std::max(highest_tension_n, d.true_tensions_n[s]);
      // Above the motor's limit the string wins: m a = T - u - friction, so a
      // string held above it (3 cycles) either pays out against the reel's
      // friction or accelerates its reel outward (a reel still winding in,
      // slower: the tension above u is what stops it).
      run_above[s] = d.true_tensions_n[s] > loop.max_force_n ? run_above[s] + 1 : 0;
      above_limit += run_above[s] > 0;
      const double velocity_now = d.free_lengths_m[s] - payout[(k + 2) % 3][s];  // per cycle
      const double velocity_before = payout[(k + 2) % 3][s] - payout[(k + 1) % 3][s];
      if (run_above[s] >= 3 && !(velocity_now > 0.0 || velocity_now > velocity_before)) ++above_limit_reel_not_pulled_out;
    }
    payout[k % 3] = d.free_lengths_m;  // the oldest of the three is replaced
  }
  std::printf("[motor limit] gains at the guard's limits (k %.0f N/m, k_i %.0f N/(m s)): motor forces %.2f..%.2f N "
              "(limit %.1f N), highest string tension %.2f N; %d string-cycles above the motor limit, %d of them "
              "with the reel neither paying out nor accelerated outward\n",
              limits.stiffness_max_n_per_m, limits.integral_max_n_per_m_s, lowest_motor_n, highest_motor_n,
              loop.max_force_n, highest_tension_n, above_limit, above_limit_reel_not_pulled_out);
  EXPECT_LE(highest_motor_n, loop.max_force_n);
  EXPECT_GE(lowest_motor_n, loop.min_force_n);
  EXPECT_GT(above_limit, 0) << "the squeeze must reach the case (a string above the motor limit)";
  EXPECT_EQ(above_limit_reel_not_pulled_out, 0);
}

}  // namespace
}  // namespace hx::cable_gateway
