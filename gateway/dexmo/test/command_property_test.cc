// Property test of the glove command path (issue 11): whatever arrives on
// hx/glove/right/command, what the glove driver receives is finite and within
// its limits (target γ in [0, 1], stiffness a in [0, a_max], a known
// direction), and a good command always clears what bad ones left.
// 1.2 million random commands (fixed seed): every field of every finger
// draws from ordinary values, NaN, +-inf, huge, negative, denormal, zero and
// just out of range, and the direction from unknown octets too; runs of bad
// commands alternate with a good one, with gaps that trigger the timeout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "hx/dexmo_gateway/command_safety.h"

namespace hx::dexmo_gateway {
namespace {

constexpr std::int64_t kMs = 1'000'000;

double draw(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_int_distribution<int> kind(0, 19);
  std::uniform_real_distribution<double> u(lo, hi);
  switch (kind(rng)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return 1e300;
    case 4: return -u(rng) - 1e3;
    case 5: return 4.9e-324;
    case 6: return 0.0;
    case 7: return hi + u(rng) * 5.0;
    case 8: return -std::numeric_limits<double>::max();
    default: return u(rng);
  }
}

bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

TEST(GloveCommandPropertyTest, NoCommandEverDrivesTheGloveOutsideItsLimits) {
  const SafetyConfig config;  // 100 ms timeout, a_max 1.5
  CommandSafety safety(config);
  std::mt19937_64 rng(20261216);
  std::uniform_int_distribution<int> run_length(1, 20), octet(0, 255), gap_ms(120, 300);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr std::uint64_t kCommands = 1'200'000;
  std::uint64_t commands = 0, rejected = 0, violations = 0, recovery_failures = 0, timed_out_cycles = 0;
  std::int64_t now = 0;
  auto check = [&](const GloveCommand& out) {
    for (const FingerCommand& f : out.fingers) {
      if (!in(f.target_bend, 0.0, 1.0) || !in(f.stiffness, 0.0, config.max_stiffness) ||
          static_cast<std::uint8_t>(f.direction) > 1) {
        ++violations;
      }
    }
  };
  while (commands < kCommands) {
    const int bad_run = run_length(rng);
    for (int k = 0; k < bad_run; ++k) {
      now += unit(rng) < 0.01 ? gap_ms(rng) * kMs : 10 * kMs;
      GloveCommand c;
      for (FingerCommand& f : c.fingers) {
        f.target_bend = draw(rng, 0.0, 1.0);
        f.stiffness = draw(rng, 0.0, 1.5);
        f.direction = static_cast<ConstraintDirection>(unit(rng) < 0.9 ? octet(rng) % 2 : octet(rng));
        f.enabled = unit(rng) < 0.5;
      }
      if (!safety.submit(now, c)) ++rejected;
      ++commands;
      const GloveCommand& out = safety.output(now);
      if (safety.timed_out()) ++timed_out_cycles;
      check(out);
    }
    GloveCommand good;
    for (FingerCommand& f : good.fingers) {
      f = FingerCommand{unit(rng), 1.5 * unit(rng),
                        unit(rng) < 0.5 ? ConstraintDirection::palmar : ConstraintDirection::dorsal, unit(rng) < 0.5};
    }
    now += 10 * kMs;
    ASSERT_TRUE(safety.submit(now, good));
    ++commands;
    const GloveCommand& out = safety.output(now);
    check(out);
    for (int f = 0; f < kFingerCount; ++f) {
      const FingerCommand& a = out.fingers[static_cast<std::size_t>(f)];
      const FingerCommand& b = good.fingers[static_cast<std::size_t>(f)];
      if (a.target_bend != b.target_bend || a.stiffness != b.stiffness || a.direction != b.direction ||
          a.enabled != b.enabled) {
        ++recovery_failures;
      }
    }
  }
  std::printf("%llu glove commands (%llu rejected, %llu clamped values, %llu timeouts, %llu cycles in the safe state): "
              "%llu values outside the limits, %llu good commands not taken exactly\n",
              static_cast<unsigned long long>(commands), static_cast<unsigned long long>(rejected),
              static_cast<unsigned long long>(safety.counters().values_clamped),
              static_cast<unsigned long long>(safety.counters().timeouts),
              static_cast<unsigned long long>(timed_out_cycles), static_cast<unsigned long long>(violations),
              static_cast<unsigned long long>(recovery_failures));
  EXPECT_GE(commands, 1'000'000u);
  EXPECT_EQ(violations, 0u);
  EXPECT_EQ(recovery_failures, 0u);
  EXPECT_GT(rejected, commands / 4);
  EXPECT_GT(safety.counters().timeouts, 100u);
}

TEST(GloveCommandPropertyTest, UnknownDirectionIsRejectedNotMappedToPalmar) {
  CommandSafety safety(SafetyConfig{});
  GloveCommand c;
  for (FingerCommand& f : c.fingers) f = FingerCommand{0.5, 1.0, ConstraintDirection::dorsal, true};
  ASSERT_TRUE(safety.submit(0, c));
  c.fingers[3].direction = static_cast<ConstraintDirection>(7);
  EXPECT_FALSE(safety.submit(kMs, c));
  EXPECT_STREQ(safety.last_check().rejected_field, "fingers[3].direction");
  EXPECT_EQ(safety.output(kMs).fingers[3].direction, ConstraintDirection::dorsal);
}

}  // namespace
}  // namespace hx::dexmo_gateway
