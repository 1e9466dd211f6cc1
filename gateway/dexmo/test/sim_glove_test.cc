// sim_glove_test: the simulated glove and wearer — free closing against the
// closed-form solution, stopping at γ when τ(a) exceeds the user's torque,
// passing it otherwise, dorsal constraints, 12-bit readings, latching at the
// file's 100 Hz and at the paper's 30 Hz.
#include "hx/dexmo_gateway/sim_glove.h"

#include "hx/core/config.h"
#include "hx/hand/dexmo_torque.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hx::dexmo_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

SimGloveConfig file_config() {
  return load_sim_glove_config(load_config(hx_source_path("config/glove/sim.yaml")).child("sim"));
}

/// The file's glove with the paper's 30 Hz command slot (seed 000 VII-C):
/// the latching tests below, whose ticks are 33.33 ms apart.
SimGloveConfig paper_rate_config() {
  SimGloveConfig c = file_config();
  c.command_rate_hz = 30.0;
  return c;
}

GloveCommand constant_command(double gamma, double stiffness, ConstraintDirection direction) {
  GloveCommand c;
  for (FingerCommand& f : c.fingers) f = FingerCommand{gamma, stiffness, direction, true};
  return c;
}

TEST(SimGlove, FreeClosingMatchesTheClosedFormSolution) {
  SimGloveConfig c = file_config();
  c.physics_step_ns = 10'000;  // 10 µs steps: integration error well below the tolerance
  c.user.fill(SimUserConfig{1.0, 0.15, 1000.0});  // saturated: constant τ_user
  SimGlove glove(c);
  ASSERT_EQ(glove.activate(0), DriverStatus::ok);
  GloveReading r;
  ASSERT_EQ(glove.read(100 * kMs, r), DriverStatus::ok);
  // J θ̈ = τ − b θ̇ from rest: θ(t) = (τ/b) (t − (J/b)(1 − e^{−b t / J})).
  const double tau = 0.15, b = c.damping_nm_s_per_rad, J = c.inertia_kg_m2, t = 0.1;
  const double theta = tau / b * (t - J / b * (1.0 - std::exp(-b * t / J)));
  EXPECT_NEAR(glove.true_bend(2), theta / c.bar_range_rad, 2e-3 * theta / c.bar_range_rad);
  ASSERT_EQ(glove.read(3000 * kMs, r), DriverStatus::ok);
  for (int f = 0; f < kFingerCount; ++f) EXPECT_EQ(glove.true_bend(f), 1.0);  // no command: closes fully
}

TEST(SimGlove, StopsAtTargetWhenDeviceTorqueExceedsTheUsers) {
  SimGlove glove(file_config());
  glove.activate(0);
  ASSERT_GT(hand::holding_torque_nm(1.0), 0.15);
  glove.write(0, constant_command(0.4, 1.0, ConstraintDirection::palmar));
  GloveReading r;
  glove.read(2000 * kMs, r);
  for (int f = 0; f < kFingerCount; ++f) {
    EXPECT_EQ(glove.true_bend(f), 0.4);
    EXPECT_NEAR(glove.device_torque_nm(f), hand::holding_torque_nm(1.0), 1e-12);
  }
}

TEST(SimGlove, UserOvercomesAWeakDriver) {
  SimGlove glove(file_config());
  glove.activate(0);
  ASSERT_LT(hand::holding_torque_nm(0.1), 0.15);
  glove.write(0, constant_command(0.4, 0.1, ConstraintDirection::palmar));
  GloveReading r;
  glove.read(3000 * kMs, r);
  // Passes γ and settles where the user's torque equals τ(0.1) (gain 0.5 N·m/rad).
  const double tau = hand::holding_torque_nm(0.1);
  const double expected = 1.0 - tau / (0.5 * file_config().bar_range_rad);
  for (int f = 0; f < kFingerCount; ++f) EXPECT_NEAR(glove.true_bend(f), expected, 1e-6);
}

TEST(SimGlove, DorsalConstraintStopsExtension) {
  SimGloveConfig c = file_config();
  c.initial_bend = 0.8;
  c.user.fill(SimUserConfig{0.0, 0.15, 0.5});  // the wearer opens the hand
  SimGlove glove(c);
  glove.activate(0);
  glove.write(0, constant_command(0.5, 1.0, ConstraintDirection::dorsal));
  GloveReading r;
  glove.read(2000 * kMs, r);
  for (int f = 0; f < kFingerCount; ++f) EXPECT_EQ(glove.true_bend(f), 0.5);
}

TEST(SimGlove, ReadingsAreQuantizedTo12Bits) {
  SimGlove glove(file_config());
  glove.activate(0);
  GloveReading r;
  for (int k = 1; k <= 30; ++k) {
    glove.read(k * 7 * kMs, r);
    for (int f = 0; f < kFingerCount; ++f) {
      const double levels = r.bend[static_cast<std::size_t>(f)] * 4095.0;
      EXPECT_NEAR(levels, std::round(levels), 1e-9);
      EXPECT_LE(std::abs(r.bend[static_cast<std::size_t>(f)] - glove.true_bend(f)), 0.5 / 4095.0 + 1e-15);
    }
  }
  EXPECT_NEAR(r.abduction[1], std::round(0.5 * 4095.0) / 4095.0, 1e-15);
}

// Activates `glove` and writes a new command every 1 ms of its clock for 1 s
// (reading it each time, as its gateway does), then reads once more.
void write_for_one_second_at_1khz(SimGlove& glove) {
  glove.activate(0);
  GloveReading r;
  for (int k = 0; k < 1000; ++k) {
    glove.read(k * kMs, r);
    glove.write(k * kMs, constant_command(0.001 * k, 0.5, ConstraintDirection::palmar));
  }
  glove.read(1000 * kMs, r);
}

// The file's glove takes a command once per device period: the 100 Hz of
// its gateway loop (config/glove/sim.yaml loop_rate_hz).
TEST(SimGlove, TheFilesGloveLatchesCommandsOncePerDevicePeriod) {
  const ConfigNode root = load_config(hx_source_path("config/glove/sim.yaml"));
  const SimGloveConfig c = load_sim_glove_config(root.child("sim"));
  EXPECT_EQ(c.command_rate_hz, root.get<double>("loop_rate_hz"));
  SimGlove glove(c);
  write_for_one_second_at_1khz(glove);
  EXPECT_GE(glove.counters().commands_latched, 100u);
  EXPECT_LE(glove.counters().commands_latched, 101u);
}

TEST(SimGlove, CommandsAreLatchedAt30Hz) {
  SimGlove glove(paper_rate_config());
  write_for_one_second_at_1khz(glove);
  EXPECT_EQ(glove.counters().commands_written, 1000u);
  EXPECT_GE(glove.counters().commands_latched, 30u);
  EXPECT_LE(glove.counters().commands_latched, 31u);
}

TEST(SimGlove, ACommandTakesEffectAtTheNextTickOnly) {
  SimGlove glove(paper_rate_config());
  glove.activate(0);
  GloveReading r;
  glove.write(0, constant_command(0.2, 0.5, ConstraintDirection::palmar));
  glove.read(1 * kMs, r);  // tick 0 latched it
  EXPECT_EQ(glove.active_command().fingers[0].target_bend, 0.2);
  glove.write(2 * kMs, constant_command(0.7, 0.5, ConstraintDirection::palmar));
  glove.read(33 * kMs, r);  // next tick at 33.33 ms
  EXPECT_EQ(glove.active_command().fingers[0].target_bend, 0.2);
  glove.read(35 * kMs, r);
  EXPECT_EQ(glove.active_command().fingers[0].target_bend, 0.7);
  EXPECT_EQ(glove.counters().commands_latched, 2u);
}

// A release of every finger (stiffness 0: the gateway's safe state) does not
// wait for the 30 Hz command slot.
TEST(SimGlove, AReleaseTakesEffectAtOnce) {
  SimGlove glove(paper_rate_config());
  glove.activate(0);
  GloveReading r;
  glove.write(0, constant_command(0.2, 0.5, ConstraintDirection::palmar));
  glove.read(1 * kMs, r);
  EXPECT_EQ(glove.active_command().fingers[0].stiffness, 0.5);
  glove.write(5 * kMs, constant_command(0.2, 0.0, ConstraintDirection::palmar));
  glove.read(6 * kMs, r);  // long before the next tick at 33.33 ms
  EXPECT_EQ(glove.active_command().fingers[0].stiffness, 0.0);
  EXPECT_EQ(r.applied_stiffness[0], 0.0);
}

// The reading reports what the device applies: the latched command, not the last written.
TEST(SimGlove, ReadingReportsTheLatchedCommand) {
  SimGlove glove(paper_rate_config());
  glove.activate(0);
  GloveReading r;
  glove.read(0, r);
  EXPECT_EQ(r.applied_stiffness[1], 0.0);  // starts without force
  glove.write(1 * kMs, constant_command(0.3, 1.2, ConstraintDirection::palmar));
  glove.read(2 * kMs, r);
  EXPECT_EQ(r.applied_stiffness[1], 0.0);  // written after tick 0: not applied yet
  glove.read(35 * kMs, r);                 // tick at 33.33 ms (taken at the 34 ms step)
  EXPECT_EQ(r.applied_target[1], 0.3);
  EXPECT_EQ(r.applied_stiffness[1], 1.2);
  GloveCommand disabled = constant_command(0.3, 1.2, ConstraintDirection::palmar);
  disabled.fingers[2].enabled = false;
  glove.write(36 * kMs, disabled);
  glove.read(69 * kMs, r);  // tick at 66.67 ms
  EXPECT_EQ(r.applied_stiffness[2], 0.0);  // a disabled finger applies no force
  EXPECT_EQ(r.applied_stiffness[1], 1.2);
}

TEST(SimGlove, StatusBeforeStartAndNonFiniteCommands) {
  SimGlove glove(file_config());
  GloveReading r;
  EXPECT_EQ(glove.read(0, r), DriverStatus::not_configured);
  glove.activate(0);
  GloveCommand bad = constant_command(0.5, 1.0, ConstraintDirection::palmar);
  bad.fingers[3].stiffness = std::nan("");
  EXPECT_EQ(glove.write(0, bad), DriverStatus::invalid_command);
  EXPECT_EQ(glove.counters().commands_written, 0u);
}

TEST(SimGlove, ConfigErrorsNameFileAndLine) {
  try {
    make_glove_driver(parse_config("driver: sim\nsim:\n  sensor_bits: 40\n", "g.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("g.yaml:3:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_glove_driver(parse_config("driver: usb\n", "g.yaml")), ConfigError);
  EXPECT_NE(make_glove_driver(load_config(hx_source_path("config/glove/sim.yaml"))), nullptr);
}

}  // namespace
}  // namespace hx::dexmo_gateway
