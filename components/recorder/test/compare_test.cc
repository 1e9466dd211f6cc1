// OutputComparison (hx replay --compare): matching by the echoed seq, the
// default and given tolerances, ignore rules, NaN, and the figures it keeps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hx/cablePubSubTypes.h"
#include "hx/glovePubSubTypes.h"
#include "hx/idl_text.h"
#include "hx/recorder/compare.h"

namespace hx::recorder {
namespace {

template <class PubSubType, class Message>
std::vector<uint8_t> serialize_as(Message& m) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}
std::vector<uint8_t> serialize(hx::CableCommand& c) { return serialize_as<hx::CableCommandPubSubType>(c); }
std::vector<uint8_t> serialize(hx::GloveCommand& c) { return serialize_as<hx::GloveCommandPubSubType>(c); }

/// The lookup's command for glove state `state_seq`: the safe one (what it
/// publishes when the frame's hits are late) or the one from the hits.
hx::GloveCommand glove_command(uint64_t state_seq, bool safe) {
  hx::GloveCommand c;
  c.glove_state_seq(state_seq);
  c.frame_seq(state_seq + 7);
  for (std::size_t f = 0; f < c.fingers().size(); ++f) {
    c.fingers()[f].enabled(!safe);
    c.fingers()[f].target(safe ? 0.0 : 0.1 * static_cast<double>(f + 1));
    c.fingers()[f].stiffness(safe ? 0.0 : 0.5);
  }
  return c;
}

hx::CableCommand command(uint64_t state_seq, double tension) {
  hx::CableCommand c;
  c.header().seq(state_seq + 100);
  c.header().stamp_ns(static_cast<int64_t>(state_seq) * 1000);
  c.cable_state_seq(state_seq);
  c.wrench_seq(state_seq - 1);
  for (int i = 0; i < 8; ++i) c.tension_n()[i] = tension + i;
  return c;
}

const IdlTypes& types() {
  static const IdlTypes t = IdlTypes::parse(all_idl());
  return t;
}

TEST(OutputComparison, MatchesByTheEchoedSeqAndIgnoresTheHeader) {
  OutputComparison c(types(), "hx/cable/a/command", "hx::CableCommand", {});
  for (uint64_t k = 1; k <= 3; ++k) {
    auto recorded = command(k, 10.0);
    const auto bytes = serialize(recorded);
    c.add_recorded(bytes.data(), bytes.size());
  }
  // Replayed in another order, with the component's own header.
  for (uint64_t k : {3, 1, 2}) {
    auto replayed = command(k, 10.0);
    replayed.header().seq(k);
    replayed.header().stamp_ns(42);
    replayed.header().source("under_test");
    replayed.wrench_fresh(k == 2);  // ignored by default for CableCommand
    const auto bytes = serialize(replayed);
    EXPECT_TRUE(c.add_replayed(bytes.data(), bytes.size()));
  }
  EXPECT_EQ(c.matched(), 3u);
  EXPECT_EQ(c.mismatched(), 0u);
  EXPECT_EQ(c.unanswered(), 0u);
  EXPECT_EQ(c.replayed_header_seq(3), 3u);
  EXPECT_EQ(c.recorded_field(2, "wrench_seq").value(), 1.0);
  EXPECT_FALSE(c.first_mismatch().has_value());
  EXPECT_EQ(c.worst().count("header.seq"), 0u);
}

TEST(OutputComparison, RealsWithinOneNanoIntegersExactAndTheFirstMismatchNamed) {
  OutputComparison c(types(), "hx/cable/a/command", "hx::CableCommand", {});
  for (uint64_t k = 1; k <= 4; ++k) {
    auto recorded = command(k, 10.0);
    const auto bytes = serialize(recorded);
    c.add_recorded(bytes.data(), bytes.size());
  }
  auto within = command(1, 10.0 + 5e-10);
  auto past = command(2, 10.0 + 2e-9);
  auto integer = command(3, 10.0);
  integer.wrench_seq(99);
  auto nan = command(4, 10.0);
  nan.tension_n()[7] = std::numeric_limits<double>::quiet_NaN();
  for (auto* m : {&within, &past, &integer, &nan}) {
    const auto bytes = serialize(*m);
    c.add_replayed(bytes.data(), bytes.size());
  }
  EXPECT_EQ(c.matched(), 1u);
  EXPECT_EQ(c.mismatched(), 3u);
  ASSERT_TRUE(c.first_mismatch().has_value());
  EXPECT_EQ(c.first_mismatch()->echo, 2u);
  EXPECT_EQ(c.first_mismatch()->path, "tension_n[0]");
  EXPECT_TRUE(std::isinf(c.worst().at("tension_n[7]").difference));
  EXPECT_EQ(c.worst().at("wrench_seq").difference, 97.0);
  // An output for an input the recording has no answer to is counted apart.
  auto extra = command(9, 1.0);
  const auto bytes = serialize(extra);
  c.add_replayed(bytes.data(), bytes.size());
  EXPECT_EQ(c.unrecorded(), 1u);
}

TEST(OutputComparison, GivenRulesWidenTolerancesButNeverBringTheHeaderBack) {
  OutputComparison c(types(), "hx/cable/a/command", "hx::CableCommand",
                     {parse_tolerance_rule("*=1e-6"), parse_tolerance_rule("wrench_seq=ignore")});
  auto recorded = command(1, 10.0);
  auto bytes = serialize(recorded);
  c.add_recorded(bytes.data(), bytes.size());
  auto replayed = command(1, 10.0 + 5e-7);
  replayed.header().seq(1);
  replayed.wrench_seq(5);
  bytes = serialize(replayed);
  EXPECT_TRUE(c.add_replayed(bytes.data(), bytes.size()));
  EXPECT_EQ(c.matched(), 1u);
}

// The original lookup's hits for frame 446 came after its answer timeout:
// it published the safe command, then the command from the hits. The
// component under test, given the hits at once, answers with the second;
// the last answer on each side is the one compared.
TEST(OutputComparison, EachSidesLastAnswerToAnInputIsTheOneCompared) {
  OutputComparison c(types(), "hx/glove/right/command", "hx::GloveCommand", {});
  for (auto m : {glove_command(445, false), glove_command(446, true), glove_command(446, false),
                 glove_command(447, true)}) {
    const auto bytes = serialize(m);
    c.add_recorded(bytes.data(), bytes.size());
  }
  EXPECT_EQ(c.recorded(), 3u);
  EXPECT_EQ(c.recorded_repeats(), 1u);
  EXPECT_EQ(c.recorded_field(446, "fingers[0].enabled").value(), 1.0);
  // 445 at once; 446 safe first (its own timeout), then from the hits; 447
  // from hits the original never got in time, never replaced: a difference.
  for (auto m : {glove_command(445, false), glove_command(446, true), glove_command(446, false),
                 glove_command(447, false)}) {
    const auto bytes = serialize(m);
    c.add_replayed(bytes.data(), bytes.size());
  }
  EXPECT_EQ(c.replayed_repeats(), 1u);
  EXPECT_EQ(c.matched(), 2u);
  EXPECT_EQ(c.mismatched(), 1u);
  EXPECT_EQ(c.unanswered(), 0u);
  ASSERT_TRUE(c.first_mismatch().has_value());
  EXPECT_EQ(c.first_mismatch()->echo, 447u);
  EXPECT_EQ(c.first_mismatch()->path, "fingers[0].target");  // the IDL's first field
  EXPECT_EQ(c.worst().at("fingers[4].target").difference, 0.5);
  // A later answer can also turn a match into a mismatch: the last is compared.
  hx::GloveCommand safe = glove_command(445, true);
  const auto late = serialize(safe);
  c.add_replayed(late.data(), late.size());
  EXPECT_EQ(c.matched(), 1u);
  EXPECT_EQ(c.mismatched(), 2u);
  EXPECT_EQ(c.first_mismatch()->echo, 445u);
}

TEST(ToleranceRule, BadTextIsNamed) {
  EXPECT_EQ(parse_tolerance_rule("tension_n*=1e-6").tolerance, 1e-6);
  EXPECT_TRUE(parse_tolerance_rule("wrench_fresh=ignore").ignore);
  for (const char* bad : {"tension_n", "=1", "x=", "x=abc", "x=-1", "x=nan"}) {
    try {
      parse_tolerance_rule(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(OutputComparison, ATypeThatEchoesNoInputIsRefused) {
  EXPECT_THROW(OutputComparison(types(), "hx/frames/static", "hx::FrameTransforms", {}), std::invalid_argument);
}

}  // namespace
}  // namespace hx::recorder
