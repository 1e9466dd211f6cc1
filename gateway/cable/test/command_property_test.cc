// Property test of the cable command path (issue 11): whatever arrives on
// hx/cable/a/command, what the actuating units receive is finite and within
// its limits, and a good command always clears what bad ones left.
//
// 1.2 million random commands (fixed seed) go through the gateway's path
// exactly as the node runs it: CommandGuard::submit (the validation unit)
// → CommandGuard::update (slew limit, timeout ramp) → InnerLoop::update
// (the hybrid / position loop and the local grasp stop, the part that
// carries state from one period to the next). Every field of every command
// draws from: ordinary values, NaN, +-inf, huge, negative, denormal, zero
// and just out of range; modes draw unknown octets too. Commands come in
// runs of bad ones followed by runs of one good command, with gaps that
// trigger the timeout ramp; the readings are sometimes non-finite as well.
// After every cycle:
//   - the setpoint: tensions finite in [Tmin, Tmax], lengths in [0, diagonal],
//     a known mode, every grasp stop value finite and within its limits;
//   - the inner loop: motor forces finite in [min_force, max_force], stop
//     force finite in [0, limit], every filter state finite;
// and at the end of every good run the output is exactly the good command
// (clamped), with no trace of the bad ones: the grasp stop's integrator
// included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "hx/cable_gateway/command_guard.h"
#include "hx/cable_gateway/command_validation.h"
#include "hx/cable_gateway/inner_loop.h"
#include "hx/tension/geometry.h"
#include "hx/tension/grasp_stop.h"
#include "hx/tension/structure_matrix.h"

namespace hx::cable_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

tension::Geometry paper_geometry() { return tension::make_geometry(0.5, 0.5, 0.5, 1.0, 30.0, 0.040, 0.085); }

/// One field's value: ordinary in [lo, hi] most of the time, else one of the
/// values that break arithmetic.
class FieldValues {
 public:
  explicit FieldValues(std::uint64_t seed) : rng_(seed) {}
  double draw(double lo, double hi) {
    switch (kind_(rng_)) {
      case 0: return kNaN;
      case 1: return kInf;
      case 2: return -kInf;
      case 3: return coin_(rng_) ? 1e300 : -1e300;
      case 4: return -uniform(0.0, 1e3);                       // negative
      case 5: return coin_(rng_) ? 4.9e-324 : -1e-310;         // denormal
      case 6: return 0.0;
      case 7: return hi + uniform(0.0, 10.0 * (hi - lo));      // just out of range
      case 8: return std::numeric_limits<double>::max();
      default: return uniform(lo, hi);
    }
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
  std::uniform_int_distribution<int> kind_{0, 19};  // 9 of 20: a bad kind
  std::bernoulli_distribution coin_{0.5};
};

CableSetpoint random_command(FieldValues& v) {
  CableSetpoint c;
  for (int s = 0; s < kStringCount; ++s) {
    c.tensions_n[s] = v.draw(1.0, 30.0);
    c.lengths_m[s] = v.draw(0.3, 1.2);
    c.grasp_stop.radius_per_length[s] = v.draw(-1.0, 1.0);
    c.grasp_stop.tension_per_grasp_n[s] = v.draw(0.0, 5.0);
  }
  c.mode = static_cast<ControlMode>(v.chance(0.9) ? v.integer(0, 1) : v.integer(0, 255));
  GraspStop& stop = c.grasp_stop;
  stop.active = v.chance(0.6);
  stop.radius_m = v.draw(0.04, 0.085);
  stop.stiffness_n_per_m = v.draw(0.0, 20000.0);
  stop.damping_n_s_per_m = v.draw(0.0, 100.0);
  stop.integral_n_per_m_s = v.draw(0.0, 5e5);
  stop.force_limit_n = v.draw(0.0, 30.0);
  stop.reference_radius_m = v.draw(0.04, 0.085);
  return c;
}

/// A good command: what the solver sends while the hand holds an object.
CableSetpoint good_command(FieldValues& v, bool with_stop) {
  CableSetpoint c;
  for (int s = 0; s < kStringCount; ++s) {
    c.tensions_n[s] = v.uniform(1.0, 30.0);
    c.lengths_m[s] = v.uniform(0.3, 1.2);
    c.grasp_stop.radius_per_length[s] = v.uniform(-1.0, 1.0);
    c.grasp_stop.tension_per_grasp_n[s] = v.uniform(0.0, 5.0);
  }
  c.mode = v.chance(0.8) ? ControlMode::hybrid : ControlMode::position_only;
  GraspStop& stop = c.grasp_stop;
  stop.active = with_stop;
  stop.radius_m = v.uniform(0.04, 0.085);
  stop.stiffness_n_per_m = v.uniform(0.0, 20000.0);
  stop.damping_n_s_per_m = v.uniform(0.0, 100.0);
  stop.integral_n_per_m_s = v.uniform(0.0, 5e5);
  stop.force_limit_n = v.uniform(0.0, 30.0);
  stop.reference_radius_m = v.uniform(0.04, 0.085);
  if (!with_stop) c.grasp_stop = GraspStop{};
  return c;
}

struct Violations {
  std::uint64_t setpoint = 0, motor = 0, state = 0, recovery = 0;
  std::uint64_t total() const { return setpoint + motor + state + recovery; }
};

bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

bool setpoint_within(const CableSetpoint& out, const CableCommandLimits& l) {
  bool ok = static_cast<std::uint8_t>(out.mode) <= 1;
  const GraspStop& g = out.grasp_stop;
  for (int s = 0; s < kStringCount; ++s) {
    ok = ok && in(out.tensions_n[s], l.tension_min_n, l.tension_max_n) && in(out.lengths_m[s], 0.0, l.length_max_m) &&
         in(g.radius_per_length[s], -l.radius_per_length_max, l.radius_per_length_max) &&
         in(g.tension_per_grasp_n[s], 0.0, l.tension_per_grasp_max);
  }
  const tension::GraspStopLimits& gl = l.grasp_stop;
  // An inactive stop is all zero, or the one the safe ramp has just faded out.
  const bool radius_ok = in(g.radius_m, gl.radius_min_m, gl.radius_max_m) || (!g.active && g.radius_m == 0.0);
  return ok && radius_ok && in(g.stiffness_n_per_m, 0.0, gl.stiffness_max_n_per_m) &&
         in(g.damping_n_s_per_m, 0.0, gl.damping_max_n_s_per_m) &&
         in(g.integral_n_per_m_s, 0.0, gl.integral_max_n_per_m_s) && in(g.force_limit_n, 0.0, gl.force_limit_max_n) &&
         in(g.reference_radius_m, 0.0, l.length_max_m);
}

TEST(CableCommandPropertyTest, NoCommandEverDrivesAnUnitOutsideItsLimits) {
  const tension::Geometry geometry = paper_geometry();
  SafetyParams params;
  params.command = cable_command_limits(geometry);
  const CableCommandLimits& limits = params.command;
  CommandGuard guard(params);
  InnerLoopParams loop_params;
  InnerLoop loop(loop_params);
  FieldValues v(20261216);

  StringArray tensions{}, lengths{};
  tensions.fill(2.0);
  lengths.fill(0.8);
  guard.reset(tensions, 0);
  loop.reset(lengths);

  constexpr std::uint64_t kCommands = 1'200'000;
  Violations bad;
  std::uint64_t commands = 0, cycles = 0, rejected = 0, good_runs = 0, timeouts_seen = 0;
  std::int64_t now = 0;
  const char* first_violation = nullptr;
  auto check_cycle = [&](const CableSetpoint& out) {
    if (!setpoint_within(out, limits)) {
      ++bad.setpoint;
      if (!first_violation) first_violation = "setpoint";
    }
    // Readings: the simulated units' typical values, now and then a sensor fault.
    for (int s = 0; s < kStringCount; ++s) {
      tensions[s] = v.chance(0.002) ? (v.chance(0.5) ? kNaN : kInf) : v.uniform(0.5, 31.0);
      lengths[s] = v.chance(0.002) ? (v.chance(0.5) ? kNaN : -kInf) : v.uniform(0.3, 1.2);
    }
    const StringArray& force = loop.update(tensions, lengths, out);
    for (int s = 0; s < kStringCount; ++s) {
      if (!in(force[s], loop_params.min_force_n, loop_params.max_force_n)) {
        ++bad.motor;
        if (!first_violation) first_violation = "motor force";
      }
      if (!std::isfinite(loop.velocity_estimate_mps()[s])) ++bad.state;
    }
    if (!in(loop.grasp_stop_force_n(), 0.0, std::max(0.0, out.grasp_stop.force_limit_n)) ||
        !std::isfinite(loop.grasp_stop_radius_estimate_m())) {
      ++bad.state;
      if (!first_violation) first_violation = "grasp stop state";
    }
    ++cycles;
  };

  while (commands < kCommands) {
    // A run of bad commands, one per cycle, sometimes with gaps (timeouts).
    const int bad_run = v.integer(1, 20);
    for (int k = 0; k < bad_run; ++k) {
      now += v.chance(0.02) ? v.integer(6, 20) * kMs : kMs;
      if (!guard.submit(random_command(v), now)) ++rejected;
      ++commands;
      if (guard.counters().timed_out) ++timeouts_seen;
      check_cycle(guard.update(now));
    }
    // A run of one good command: the output must come back to exactly it.
    const CableSetpoint good = good_command(v, v.chance(0.5));
    for (int k = 0; k < 15; ++k) {  // the slew limit needs <= 10 cycles for Tmin -> Tmax
      now += kMs;
      ASSERT_TRUE(guard.submit(good, now)) << guard.last_check().rejected_field;
      ++commands;
      check_cycle(guard.update(now));
    }
    const CableSetpoint& out = guard.update(now);
    bool same = out.mode == good.mode && out.grasp_stop.active == good.grasp_stop.active &&
                out.grasp_stop.radius_m == good.grasp_stop.radius_m &&
                out.grasp_stop.integral_n_per_m_s == good.grasp_stop.integral_n_per_m_s &&
                out.grasp_stop.force_limit_n == good.grasp_stop.force_limit_n;
    for (int s = 0; s < kStringCount; ++s) {
      same = same && out.tensions_n[s] == good.tensions_n[s] && out.lengths_m[s] == good.lengths_m[s] &&
             out.grasp_stop.tension_per_grasp_n[s] == good.grasp_stop.tension_per_grasp_n[s];
    }
    // The stop's integrator: an inactive stop (or position mode) empties it.
    if (!good.grasp_stop.active || good.mode != ControlMode::hybrid) {
      loop.update(tensions, lengths, out);
      same = same && loop.grasp_stop_force_n() == 0.0;
    }
    if (!same) {
      ++bad.recovery;
      if (!first_violation) first_violation = "recovery";
    }
    ++good_runs;
  }
  std::printf("%llu commands (%llu rejected, %llu clamped values), %llu cycles, %llu good runs, %llu cycles in the "
              "safe state, %llu inner-loop periods with a non-finite reading; violations: setpoint %llu, motor %llu, "
              "state %llu, recovery %llu\n",
              static_cast<unsigned long long>(commands), static_cast<unsigned long long>(rejected),
              static_cast<unsigned long long>(guard.counters().values_clamped),
              static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(good_runs),
              static_cast<unsigned long long>(timeouts_seen), static_cast<unsigned long long>(loop.non_finite_periods()),
              static_cast<unsigned long long>(bad.setpoint), static_cast<unsigned long long>(bad.motor),
              static_cast<unsigned long long>(bad.state), static_cast<unsigned long long>(bad.recovery));
  EXPECT_GE(commands, 1'000'000u);
  EXPECT_EQ(bad.total(), 0u) << "first violation: " << (first_violation ? first_violation : "");
  EXPECT_GT(rejected, commands / 4);       // the generator does reach the rejecting paths
  EXPECT_GT(timeouts_seen, 1000u);         // and the timeout ramp
  EXPECT_GT(loop.non_finite_periods(), 1000u);
}

TEST(CableCommandPropertyTest, TheIssueCommandIsRejectedAndCounted) {  // issue 11's defect
  // Ordinary except grasp_stop.integral_n_per_m_s = NaN, the stop active and penetrating.
  CommandGuard guard(SafetyParams{});
  StringArray start{};
  start.fill(5.0);
  guard.reset(start, 0);
  CableSetpoint c;
  c.tensions_n.fill(5.0);
  c.lengths_m.fill(0.8);
  c.grasp_stop.active = true;
  c.grasp_stop.radius_m = 0.060;
  c.grasp_stop.stiffness_n_per_m = 10000.0;
  c.grasp_stop.damping_n_s_per_m = 30.0;
  c.grasp_stop.integral_n_per_m_s = kNaN;
  c.grasp_stop.force_limit_n = 30.0;
  c.grasp_stop.reference_radius_m = 0.055;
  c.grasp_stop.tension_per_grasp_n.fill(0.5);
  EXPECT_FALSE(guard.submit(c, kMs));
  EXPECT_STREQ(guard.last_check().rejected_field, "grasp_stop.integral_n_per_m_s");
  EXPECT_EQ(guard.counters().commands_rejected_non_finite, 1u);
  EXPECT_EQ(guard.counters().commands_accepted, 0u);
  const CableSetpoint& out = guard.update(kMs);
  EXPECT_FALSE(out.grasp_stop.active);
  for (double t : out.tensions_n) EXPECT_EQ(t, 5.0);
}

TEST(CableCommandPropertyTest, TheSolversGraspTermsAreWithinTheLimits) {  // the limits never clip a genuine command
  // Random poses of the platform's workspace (+-0.2 m, <= 30 degrees): the
  // grasp model the solver sends (grasp_stop_terms) stays inside the
  // validation limits, so the limits only ever clip a broken sender.
  const tension::Geometry geometry = paper_geometry();
  const CableCommandLimits limits = cable_command_limits(geometry);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> position(-0.2, 0.2), unit(-1.0, 1.0), angle(0.0, M_PI / 6);
  std::uniform_real_distribution<double> radius(geometry.grasp_radius_min_m, geometry.grasp_radius_max_m);
  tension::GraspStopData data;
  double worst_radius_per_length = 0.0, worst_tension_per_grasp = 0.0;
  int valid = 0;
  for (int n = 0; n < 20000; ++n) {
    tension::EffectorPose pose;
    pose.position_m = Eigen::Vector3d(position(rng), position(rng), position(rng));
    pose.orientation = Eigen::Quaterniond(
        Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized()));
    pose.grasp_radius_m = radius(rng);
    const tension::GraspStopTerms terms =
        tension::grasp_stop_terms(tension::structure_matrix_with_grasp(geometry, pose), data);
    if (!terms.valid) continue;
    ++valid;
    for (int s = 0; s < kStringCount; ++s) {
      worst_radius_per_length = std::max(worst_radius_per_length, std::abs(terms.radius_per_length[s]));
      worst_tension_per_grasp = std::max(worst_tension_per_grasp, terms.tension_per_grasp_n[s]);
    }
  }
  std::printf("%d valid poses: max |dr/dl| %.3f (limit %.0f), max d %.3f N/N (limit %.0f)\n", valid,
              worst_radius_per_length, limits.radius_per_length_max, worst_tension_per_grasp,
              limits.tension_per_grasp_max);
  EXPECT_GT(valid, 10000);
  EXPECT_LT(worst_radius_per_length, limits.radius_per_length_max);
  EXPECT_LT(worst_tension_per_grasp, limits.tension_per_grasp_max);
}

}  // namespace
}  // namespace hx::cable_gateway
