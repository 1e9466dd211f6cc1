// The glove gateway's core (glove_gateway.h), on the simulated glove: each
// cycle writes the guarded command, then reads the device, so a state shows
// the device's account of the command just written (a release at once, a
// force command from the device's next latch); the safety's timeout releases
// every finger in the same cycle's state; a rejected command is counted and
// the last good one kept; the wearer is reached through sim_input(), not a cast.
#include "hx/dexmo_gateway/glove_gateway.h"

#include <gtest/gtest.h>

#include <thread>

#include "hx/core/config.h"
#include "hx/dexmo_gateway/sim_glove.h"
#include "test_paths.h"

namespace hx::dexmo_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::unique_ptr<SimGlove> sim_glove() {
  SimGloveConfig c = load_sim_glove_config(load_config(hx_source_path("config/glove/sim.yaml")).child("sim"));
  c.command_rate_hz = 1000.0;  // latch every command at once: the test is about the gateway's order
  return std::make_unique<SimGlove>(c);
}

GloveCommand hold_at(double gamma, double stiffness) {
  GloveCommand c;
  for (FingerCommand& f : c.fingers) f = FingerCommand{gamma, stiffness, ConstraintDirection::palmar, true};
  return c;
}

TEST(GloveGateway, WritesThenReadsSoAStateShowsTheDeviceTakingTheCommandJustWritten) {
  GloveGateway gateway(sim_glove(), SafetyConfig{100 * kMs, 1.5});
  ASSERT_TRUE(gateway.configure(0).ok);
  EXPECT_TRUE(gateway.safety_counters().timed_out) << "no command yet: the safe output";
  GloveReading reading;
  ASSERT_TRUE(gateway.cycle(10 * kMs, reading).ok());
  EXPECT_EQ(reading.applied_stiffness[1], 0.0);
  ASSERT_TRUE(gateway.submit_command(15 * kMs, hold_at(0.3, 1.0)));
  ASSERT_TRUE(gateway.cycle(20 * kMs, reading).ok());
  EXPECT_EQ(gateway.last_command().fingers[1].stiffness, 1.0);
  EXPECT_FALSE(gateway.safety_counters().timed_out);
  EXPECT_EQ(reading.applied_stiffness[1], 0.0) << "written, waiting for the device's next command latch";
  ASSERT_TRUE(gateway.cycle(30 * kMs, reading).ok());
  EXPECT_EQ(reading.applied_stiffness[1], 1.0) << "latched by the device, as it reports it";
  EXPECT_EQ(reading.applied_target[1], 0.3);
  EXPECT_EQ(gateway.safety_counters().commands_accepted, 1u);
}

TEST(GloveGateway, TimesOutToNoStiffnessAndKeepsTheLastGoodCommandOverARejectedOne) {
  GloveGateway gateway(sim_glove(), SafetyConfig{100 * kMs, 1.5});
  ASSERT_TRUE(gateway.configure(0).ok);
  GloveReading reading;
  ASSERT_TRUE(gateway.submit_command(0, hold_at(0.5, 0.8)));
  GloveCommand bad = hold_at(0.5, 0.8);
  bad.fingers[2].stiffness = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(gateway.submit_command(5 * kMs, bad));
  ASSERT_TRUE(gateway.cycle(10 * kMs, reading).ok());
  EXPECT_EQ(gateway.last_command().fingers[2].stiffness, 0.8);
  EXPECT_EQ(gateway.safety_counters().commands_rejected_non_finite, 1u);
  ASSERT_TRUE(gateway.cycle(100 * kMs, reading).ok());
  EXPECT_FALSE(gateway.safety_counters().timed_out) << "100 ms after the last accepted command: not past it";
  ASSERT_TRUE(gateway.cycle(110 * kMs, reading).ok());
  EXPECT_TRUE(gateway.safety_counters().timed_out);
  EXPECT_EQ(gateway.safety_counters().timeouts, 1u);
  for (const FingerCommand& f : gateway.last_command().fingers) EXPECT_EQ(f.stiffness, 0.0);
  for (int f = 0; f < kFingerCount; ++f)
    EXPECT_EQ(reading.applied_stiffness[f], 0.0) << "finger " << f << ": released in the state of the cycle that timed out";
}

TEST(GloveGateway, CommandsFromAnotherThreadDuringCyclesAreEachCounted) {
  GloveGateway gateway(sim_glove(), SafetyConfig{100 * kMs, 1.5});
  ASSERT_TRUE(gateway.configure(0).ok);
  std::thread sender([&] {
    for (int i = 0; i < 2000; ++i) gateway.submit_command(i * kMs / 10, hold_at(0.2 + 1e-4 * i, 0.5));
  });
  GloveReading reading;
  for (int k = 1; k <= 200; ++k) ASSERT_TRUE(gateway.cycle(k * kMs, reading).ok());
  sender.join();
  ASSERT_TRUE(gateway.cycle(201 * kMs, reading).ok());
  EXPECT_EQ(gateway.safety_counters().commands_accepted, 2000u);
}

TEST(GloveGateway, TheWearerIsTheSimulationsInputAndHardwareHasNone) {
  std::unique_ptr<SimGlove> glove = sim_glove();
  SimGlove& sim = *glove;
  GloveGateway gateway(std::move(glove), SafetyConfig{100 * kMs, 1.5});
  ASSERT_TRUE(gateway.configure(0).ok);
  ASSERT_NE(gateway.driver().sim_input(), nullptr);
  gateway.driver().sim_input()->wearer_closing = false;
  GloveReading reading;
  for (int k = 1; k <= 50; ++k) ASSERT_TRUE(gateway.cycle(k * 10 * kMs, reading).ok());
  const double open_bend = sim.true_bend(1);
  gateway.driver().sim_input()->wearer_closing = true;
  for (int k = 51; k <= 100; ++k) ASSERT_TRUE(gateway.cycle(k * 10 * kMs, reading).ok());
  EXPECT_GT(sim.true_bend(1), open_bend + 0.2) << "the wearer closes once told to";
}

}  // namespace
}  // namespace hx::dexmo_gateway
