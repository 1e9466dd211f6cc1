// command_safety_test: clamping, non-finite rejection, and the 100 ms
// command timeout that drops every stiffness to 0.
#include "hx/dexmo_gateway/command_safety.h"

#include "hx/core/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hx::dexmo_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

GloveCommand command(double gamma, double stiffness) {
  GloveCommand c;
  for (FingerCommand& f : c.fingers) f = FingerCommand{gamma, stiffness, ConstraintDirection::palmar, true};
  return c;
}

TEST(CommandSafety, SafeBeforeTheFirstCommand) {
  CommandSafety safety(SafetyConfig{});
  EXPECT_EQ(safety.output(0).fingers[0].stiffness, 0.0);
  EXPECT_TRUE(safety.timed_out());
  EXPECT_EQ(safety.counters().timeouts, 0u);
}

TEST(CommandSafety, ClampsTargetAndStiffness) {
  CommandSafety safety(SafetyConfig{});
  GloveCommand c = command(0.5, 1.0);
  c.fingers[0].target_bend = 1.2;
  c.fingers[1].target_bend = -0.1;
  c.fingers[2].stiffness = 2.0;
  c.fingers[3].stiffness = -1.0;
  ASSERT_TRUE(safety.submit(0, c));
  const GloveCommand& out = safety.output(0);
  EXPECT_EQ(out.fingers[0].target_bend, 1.0);
  EXPECT_EQ(out.fingers[1].target_bend, 0.0);
  EXPECT_EQ(out.fingers[2].stiffness, 1.5);
  EXPECT_EQ(out.fingers[3].stiffness, 0.0);
  EXPECT_EQ(out.fingers[4].stiffness, 1.0);
  EXPECT_EQ(safety.counters().values_clamped, 4u);
}

TEST(CommandSafety, RejectsNonFiniteAndKeepsThePreviousCommand) {
  CommandSafety safety(SafetyConfig{});
  ASSERT_TRUE(safety.submit(0, command(0.3, 0.7)));
  GloveCommand bad = command(0.9, 1.0);
  bad.fingers[2].target_bend = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(safety.submit(10 * kMs, bad));
  bad.fingers[2].target_bend = 0.5;
  bad.fingers[4].stiffness = std::nan("");
  EXPECT_FALSE(safety.submit(20 * kMs, bad));
  EXPECT_EQ(safety.counters().commands_rejected_non_finite, 2u);
  EXPECT_EQ(safety.output(30 * kMs).fingers[2].target_bend, 0.3);
  EXPECT_EQ(safety.output(30 * kMs).fingers[2].stiffness, 0.7);
}

TEST(CommandSafety, TimeoutDropsStiffnessAndRecovers) {
  CommandSafety safety(SafetyConfig{100 * kMs, 1.5});
  ASSERT_TRUE(safety.submit(0, command(0.4, 1.2)));
  EXPECT_EQ(safety.output(100 * kMs).fingers[1].stiffness, 1.2);
  EXPECT_FALSE(safety.timed_out());
  EXPECT_EQ(safety.output(100 * kMs + 1).fingers[1].stiffness, 0.0);
  EXPECT_EQ(safety.output(100 * kMs + 1).fingers[1].target_bend, 0.4);
  EXPECT_TRUE(safety.timed_out());
  safety.output(200 * kMs);
  EXPECT_EQ(safety.counters().timeouts, 1u);  // counted once per episode
  ASSERT_TRUE(safety.submit(250 * kMs, command(0.4, 1.0)));
  EXPECT_EQ(safety.output(260 * kMs).fingers[1].stiffness, 1.0);
  EXPECT_FALSE(safety.timed_out());
}

TEST(CommandSafety, ConfigParses) {
  const SafetyConfig c = load_safety_config(parse_config("command_timeout_ms: 50\nmax_stiffness: 1.0\n", "s.yaml"));
  EXPECT_EQ(c.command_timeout_ns, 50 * kMs);
  EXPECT_EQ(c.max_stiffness, 1.0);
  EXPECT_THROW(load_safety_config(parse_config("max_stiffness: 3\n", "s.yaml")), ConfigError);
}

}  // namespace
}  // namespace hx::dexmo_gateway
