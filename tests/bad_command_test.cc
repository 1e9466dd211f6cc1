// Bad commands over real DDS into the real gateways (issue 11): a
// third-party writer on the control contract sends commands with
// non-finite fields mixed with good ones. The gateways must reject and
// count every bad one, keep the last good one, and never let a non-finite
// or out-of-range value reach the (simulated) device: every value they
// publish stays finite and within the device limits.
//  - cable: issue 11's exact command (grasp_stop.integral_n_per_m_s = NaN,
//    the stop active and penetrating), then other non-finite fields and an
//    unknown mode, alternating with good commands for 4 s;
//  - glove: NaN / inf stiffness and target, an unknown direction;
//  - cable: commands that answer no recent state, or an older state than a
//    command already taken (a recorded one sent again), are dropped;
//  - cable: a grasp stop at its force limit whose tension pattern jumps
//    (0.1 -> 1e300 per N, clamped): the state reports what the inner loop
//    set, never more than Tmax (issue 22: it once said 1005 N).
// DDS domains 106-109 and 120.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>

#include "hx/cablePubSubTypes.h"
#include "hx/core/clock.h"
#include "hx/core/participant.h"
#include "hx/core/raw.h"
#include "hx/core/topic_io.h"
#include "hx/glovePubSubTypes.h"
#include "support/child_process.h"
#include "support/deep_reader.h"

namespace hx::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTmin = 1.0, kTmax = 30.0;  // config/cable/platform.yaml

hx::CableCommand good_cable_command() {
  hx::CableCommand c;
  for (int i = 0; i < 8; ++i) {
    c.tension_n()[i] = 5.0;
    c.length_m()[i] = 0.8;
    c.grasp_radius_per_length()[i] = 0.0;  // r_hat = the reference radius: 25 mm inside the stop
    c.grasp_tension_per_n()[i] = 0.2;
  }
  c.mode(hx::CABLE_HYBRID);
  c.feasible(true);
  c.wrench_scale(1.0);
  hx::CableGraspStop& stop = c.grasp_stop();
  stop.active(true);
  stop.radius_m(0.085);
  stop.stiffness_n_per_m(10000.0);
  stop.damping_n_s_per_m(30.0);
  stop.integral_n_per_m_s(2e5);
  stop.force_limit_n(10.0);
  c.grasp_reference_radius_m(0.060);
  return c;
}

/// The command, and other bad ones, by index.
hx::CableCommand bad_cable_command(int variant) {
  hx::CableCommand c = good_cable_command();
  switch (variant % 5) {
    case 0: c.grasp_stop().integral_n_per_m_s(kNaN); break;  // issue 11
    case 1: c.tension_n()[3] = kInf; break;
    case 2: c.grasp_radius_per_length()[5] = -kInf; break;
    case 3: c.grasp_reference_radius_m(kNaN); break;
    case 4: c.mode(7); break;
  }
  return c;
}

/// A cable gateway alone, a command writer on the control contract and a deep state reader.
struct CableGatewayUnderTest {
  CableGatewayUnderTest(const std::string& dir, int domain, const std::string& writer)
      : gateway("hx_cable_gateway", {"--log-level", "warn"}, domain, dir + "/gateway.log"),
        participant(ParticipantOptions{domain, "", "hx_loopback", "bad_command_test"}),
        command_out(participant, "hx/cable/a/command", "control_fast", writer),
        state_in(participant, "hx/cable/a/state", recording_qos(participant, "control_fast")) {}
  bool matched() {
    return wait_until([&] { return command_out.matched_readers() > 0 && state_in.matched_writers() > 0; }, 15.0);
  }
  ChildProcess gateway;
  hx::Participant participant;
  hx::Writer<hx::CableCommandPubSubType> command_out;
  hx::Reader<hx::CableStatePubSubType> state_in;
};

TEST(BadCommandTest, CableGatewayRejectsNonFiniteCommandsAndKeepsEveryTensionWithinLimits) {
  const std::string dir = scratch_dir("bad_command_cable");
  CableGatewayUnderTest under_test(dir, 106, "third_party");
  ChildProcess& gateway = under_test.gateway;
  auto& command_out = under_test.command_out;
  auto& state_in = under_test.state_in;
  ASSERT_TRUE(under_test.matched()) << read_file(dir + "/gateway.log");

  // 4 s at 1 kHz: every third sample is bad (a different kind each 100 ms),
  // so a good command still arrives well within the 5 ms command timeout.
  hx::CableState state;
  uint64_t states = 0, bad_values = 0, slack_values = 0, bad_sent = 0, good_sent = 0, safe_states = 0;
  uint64_t first_accepted = 0, first_rejected = 0, last_accepted = 0, last_rejected = 0;
  double lowest_commanded = 1e9, highest_commanded = 0, lowest_measured = 1e9;
  int64_t last_safe_stamp_ns = 0;
  const int64_t start = hx::monotonic_ns();
  int64_t next = start;
  for (int k = 0; k < 4000; ++k) {
    next += 1'000'000;
    const bool bad = k >= 300 && k % 3 == 0;
    hx::CableCommand c = bad ? bad_cable_command(k / 100) : good_cable_command();
    (bad ? bad_sent : good_sent) += 1;
    command_out.write(c);
    while (state_in.take_next(state)) {
      if (states++ == 0) {
        first_accepted = state.commands_accepted();
        first_rejected = state.commands_rejected();
      }
      last_accepted = state.commands_accepted();
      last_rejected = state.commands_rejected();
      if (hx::monotonic_ns() - start < 300'000'000) continue;  // start-up: the strings settle to the commands
      // A gap of more than 5 ms in this test's own writing (machine load)
      // puts the gateway in its safe state: a ramp to Tmin, after which a
      // moving hand may slacken a string for a moment. Slack is counted
      // outside those 50 ms windows: what a bad command could cause.
      if (state.mode() == hx::CABLE_SAFE) {
        ++safe_states;
        last_safe_stamp_ns = state.header().stamp_ns();
      }
      const bool after_safe = state.header().stamp_ns() - last_safe_stamp_ns < 50'000'000;
      for (int i = 0; i < 8; ++i) {
        const double commanded = state.commanded_n()[i], measured = state.tension_n()[i];
        if (!std::isfinite(commanded) || commanded < kTmin || commanded > kTmax || !std::isfinite(measured)) ++bad_values;
        if (measured < 0.5 * kTmin && !after_safe) ++slack_values;
        lowest_commanded = std::min(lowest_commanded, commanded);
        highest_commanded = std::max(highest_commanded, commanded);
        lowest_measured = std::min(lowest_measured, measured);
      }
    }
    const int64_t wait = next - hx::monotonic_ns();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
  }
  std::printf("[bad command] cable: %llu good and %llu bad commands sent; %llu states: accepted +%llu, rejected +%llu; "
              "commanded %.3f..%.3f N, lowest measured %.3f N; %llu values non-finite or outside [Tmin, Tmax], %llu "
              "slack, %llu states in the safe state\n",
              static_cast<unsigned long long>(good_sent), static_cast<unsigned long long>(bad_sent),
              static_cast<unsigned long long>(states), static_cast<unsigned long long>(last_accepted - first_accepted),
              static_cast<unsigned long long>(last_rejected - first_rejected), lowest_commanded, highest_commanded,
              lowest_measured, static_cast<unsigned long long>(bad_values),
              static_cast<unsigned long long>(slack_values), static_cast<unsigned long long>(safe_states));
  ASSERT_GT(states, 1000u) << read_file(dir + "/gateway.log");
  EXPECT_EQ(bad_values, 0u);
  EXPECT_EQ(slack_values, 0u);
  // The gateway takes the newest command each cycle: a share of the samples
  // is superseded unseen, but every kind of bad command must have been taken and refused.
  EXPECT_GT(last_rejected - first_rejected, bad_sent / 4);
  EXPECT_GT(last_accepted - first_accepted, good_sent / 4);
  // The stop of the good commands pushes every string above its 5 N: it is
  // rendered, not dropped, and the bad ones never take a string below them.
  EXPECT_GT(highest_commanded, 5.5);
  if (safe_states == 0) {
    EXPECT_GE(lowest_commanded, 5.0);
  }
  gateway.signal(SIGTERM);
  EXPECT_EQ(gateway.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/gateway.log");
}

TEST(BadCommandTest, GloveGatewayRejectsNonFiniteCommandsAndUnknownDirections) {
  const std::string dir = scratch_dir("bad_command_glove");
  const int domain = 107;
  ChildProcess gateway("hx_dexmo_gateway", {"--log-level", "warn"}, domain, dir + "/gateway.log");
  hx::Participant participant(ParticipantOptions{domain, "", "hx_loopback", "bad_command_test"});
  hx::Writer<hx::GloveCommandPubSubType> command_out(participant, "hx/glove/right/command", "control_slow", "third_party");
  hx::Reader<hx::GloveStatePubSubType> state_in(participant, "hx/glove/right/state",
                                                recording_qos(participant, "control_slow"));
  ASSERT_TRUE(wait_until([&] { return command_out.matched_readers() > 0 && state_in.matched_writers() > 0; }, 15.0))
      << read_file(dir + "/gateway.log");
  hx::GloveState state;
  uint64_t states = 0, bad_values = 0, bad_sent = 0;
  uint64_t rejected = 0, accepted = 0;
  double highest_stiffness = 0;
  auto drain = [&] {
    while (state_in.take_next(state)) {
      ++states;
      rejected = state.commands_rejected();
      accepted = state.commands_accepted();
      for (const hx::FingerSensors& f : state.fingers()) {
        if (!std::isfinite(f.applied_target()) || f.applied_target() < 0 || f.applied_target() > 1 ||
            !std::isfinite(f.applied_stiffness()) || f.applied_stiffness() < 0 || f.applied_stiffness() > 1.5) {
          ++bad_values;
        }
        highest_stiffness = std::max(highest_stiffness, f.applied_stiffness());
      }
    }
  };
  // Both ends matched: good commands until the gateway has taken one, then
  // the counters from there on.
  hx::GloveCommand warm_up;
  for (hx::FingerCommand& f : warm_up.fingers()) f.stiffness(0.5);
  ASSERT_TRUE(wait_until(
      [&] {
        command_out.write(warm_up);
        drain();
        return accepted > 0;
      },
      10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  drain();
  const uint64_t accepted_before = accepted, rejected_before = rejected;
  for (int k = 0; k < 90; ++k) {  // 3 s at 30 Hz
    hx::GloveCommand c;
    for (hx::FingerCommand& f : c.fingers()) {
      f.target(0.3);
      f.stiffness(1.2);
      f.direction(hx::FEEDBACK_PALMAR);
      f.enabled(true);
    }
    if (k % 2 == 1) {
      ++bad_sent;
      switch ((k / 2) % 4) {
        case 0: c.fingers()[1].stiffness(kNaN); break;
        case 1: c.fingers()[2].target(kInf); break;
        case 2: c.fingers()[4].direction(9); break;
        case 3: c.fingers()[0].stiffness(-kInf); break;
      }
    }
    command_out.write(c);
    // The last command's state: wait until the gateway has counted it (at most 2 s).
    const bool last = k == 89;
    const int64_t until = hx::monotonic_ns() + (last ? 2'000'000'000 : 33'333'333);
    while (hx::monotonic_ns() < until && !(last && accepted + rejected >= accepted_before + rejected_before + 90u)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(last ? 10 : 33));
      drain();
    }
  }

  std::printf("[bad command] glove: %llu bad of 90 commands; %llu states: accepted %llu, rejected %llu, %llu values "
              "outside the limits, highest applied stiffness %.2f\n",
              static_cast<unsigned long long>(bad_sent), static_cast<unsigned long long>(states),
              static_cast<unsigned long long>(accepted - accepted_before),
              static_cast<unsigned long long>(rejected - rejected_before), static_cast<unsigned long long>(bad_values),
              highest_stiffness);
  ASSERT_GT(states, 100u) << read_file(dir + "/gateway.log");
  EXPECT_EQ(bad_values, 0u);
  EXPECT_EQ(rejected - rejected_before, bad_sent);  // reliable: every command arrives, every bad one is refused
  EXPECT_EQ(accepted - accepted_before, 90u - bad_sent);
  EXPECT_DOUBLE_EQ(highest_stiffness, 1.2);  // the good commands are applied

  // Commands naming a state long gone, or one not yet published, are dropped;
  // one answering the newest state is taken (reliable: exact counts).
  drain();
  const uint64_t accepted_named = accepted;
  hx::GloveCommand named;
  for (hx::FingerCommand& f : named.fingers()) f.stiffness(0.5);
  for (const uint64_t seq : {uint64_t{3}, state.header().seq() + 1'000'000}) {
    for (int k = 0; k < 10; ++k) {
      named.glove_state_seq(seq);
      command_out.write(named);
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  drain();
  const uint64_t after_stale = accepted;
  for (int k = 0; k < 10; ++k) {
    drain();
    named.glove_state_seq(state.header().seq());
    command_out.write(named);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(wait_until(
      [&] {
        drain();
        return accepted >= after_stale + 10;
      },
      2.0));
  std::printf("[bad command] glove: 20 commands naming a stale or unpublished state: accepted %llu; 10 answering "
              "the newest: accepted %llu\n",
              static_cast<unsigned long long>(after_stale - accepted_named),
              static_cast<unsigned long long>(accepted - after_stale));
  EXPECT_EQ(after_stale, accepted_named);
  EXPECT_EQ(accepted, after_stale + 10);
  gateway.signal(SIGTERM);
  EXPECT_EQ(gateway.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/gateway.log");
}

/// A sample's bytes as Fast DDS puts them on the wire (encapsulation first).
std::vector<uint8_t> serialized(hx::CableCommand& command) {
  hx::CableCommandPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&command, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

TEST(BadCommandTest, CableGatewaySurvivesSamplesThatDoNotDeserialize) {
  // Found by tests/fuzz/fuzz_cable_command: Fast CDR throws on a bad
  // encapsulation or a boolean byte other than 0 / 1, and the exception left
  // take_next_sample and stopped the node. Now such a sample is dropped.
  const std::string dir = scratch_dir("bad_command_malformed");
  const int domain = 108;
  ChildProcess gateway("hx_cable_gateway", {"--log-level", "warn"}, domain, dir + "/gateway.log");
  hx::Participant participant(ParticipantOptions{domain, "", "hx_loopback", "bad_command_test"});
  hx::RawWriterQos qos;  // the control_fast contract: best effort, deadline <= 2 ms, lease <= 50 ms
  qos.deadline_ns = 1'000'000;
  qos.liveliness_lease_ns = 50'000'000;
  hx::RawWriter out(participant, "hx/cable/a/command", "hx::CableCommand", qos);
  hx::Reader<hx::CableStatePubSubType> state_in(participant, "hx/cable/a/state",
                                                recording_qos(participant, "control_fast"));
  ASSERT_TRUE(wait_until([&] { return out.matched_readers() > 0 && state_in.matched_writers() > 0; }, 15.0))
      << read_file(dir + "/gateway.log");
  hx::CableCommand good = good_cable_command();
  const std::vector<uint8_t> good_bytes = serialized(good);
  std::vector<uint8_t> bad_encapsulation = good_bytes;
  bad_encapsulation[1] = 0x05;  // 00 05 00 00: not plain CDR
  std::vector<uint8_t> bad_boolean = good_bytes;
  // The last boolean of the sample: CableCommand.grasp_stop.active sits
  // after 4 + header; find it by serialising with active false and true.
  hx::CableCommand off = good;
  off.grasp_stop().active(false);
  const std::vector<uint8_t> off_bytes = serialized(off);
  for (std::size_t i = 0; i < off_bytes.size() && i < good_bytes.size(); ++i)
    if (off_bytes[i] != good_bytes[i]) bad_boolean[i] = 7;
  hx::RawSample sample;
  uint64_t sent_bad = 0;
  for (int k = 0; k < 600; ++k) {  // 0.6 s: good and bad samples in turn
    sample.bytes = k % 3 == 0 ? good_bytes : (k % 3 == 1 ? bad_encapsulation : bad_boolean);
    sent_bad += k % 3 != 0;
    out.write(sample);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  hx::CableState state;
  uint64_t states = 0, accepted = 0;
  while (state_in.take_next(state)) {
    ++states;
    accepted = state.commands_accepted();
  }
  std::printf("[bad command] malformed: %llu undecodable samples sent among good ones; gateway running %d, %llu "
              "commands accepted\n",
              static_cast<unsigned long long>(sent_bad), gateway.running() ? 1 : 0,
              static_cast<unsigned long long>(accepted));
  ASSERT_TRUE(gateway.running()) << read_file(dir + "/gateway.log");
  EXPECT_GT(states, 100u);
  EXPECT_GT(accepted, 20u);  // the good ones still reach it
  gateway.signal(SIGTERM);
  EXPECT_EQ(gateway.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/gateway.log");
}

/// commands_accepted of the newest state in `in` (keeps `latest_seq` the newest state's seq).
uint64_t drain_states(hx::Reader<hx::CableStatePubSubType>& in, uint64_t& latest_seq) {
  hx::CableState state;
  uint64_t accepted = 0;
  while (in.take_next(state)) {
    latest_seq = state.header().seq();
    accepted = state.commands_accepted();
  }
  return accepted;
}

TEST(BadCommandTest, CableGatewayDropsCommandsThatAnswerNoRecentStateOrAnOlderOne) {
  const std::string dir = scratch_dir("bad_command_replayed");
  const int domain = 109;
  CableGatewayUnderTest under_test(dir, domain, "solver_like");
  ChildProcess& gateway = under_test.gateway;
  auto& command_out = under_test.command_out;
  auto& state_in = under_test.state_in;
  ASSERT_TRUE(under_test.matched()) << read_file(dir + "/gateway.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well over 64 states published
  uint64_t seq = 0;
  drain_states(state_in, seq);
  ASSERT_GT(seq, 100u);
  hx::CableCommand c = good_cable_command();
  auto send_for = [&](int n, const std::function<uint64_t()>& echo) {
    for (int k = 0; k < n; ++k) {
      drain_states(state_in, seq);
      c.cable_state_seq(echo());
      command_out.write(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return drain_states(state_in, seq);
  };
  // A recorded command sent again (state 3, long gone), and one that answers
  // a state not yet published: neither is taken.
  const uint64_t after_replayed = send_for(300, [] { return uint64_t{3}; });
  const uint64_t after_future = send_for(300, [&] { return seq + 1'000'000; });
  // Answering each newest state, as the solver does: taken.
  uint64_t last_answered = 0;
  const uint64_t after_answers = send_for(300, [&] { return last_answered = seq; });
  // Then a state older than the one last answered, still among the recent
  // ones when sent (a sample reordered across hosts): not taken.
  const uint64_t after_older = send_for(10, [&] { return last_answered - 5; });
  // A client that names no state (0) is taken, as before.
  const uint64_t after_unnamed = send_for(300, [] { return uint64_t{0}; });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a status (1 Hz) that counts them all
  int code = -1;
  const std::string status = run_capture(binary_dir() + "/hx status --json --timeout 3 --domain " +
                                         std::to_string(domain) + " 2>/dev/null", &code);
  const std::string key = "\"commands_out_of_order\":";
  const std::size_t at = status.find(key);
  const double out_of_order = at == std::string::npos ? -1.0 : std::atof(status.c_str() + at + key.size());
  std::printf("[bad command] replayed: commands_accepted after 300 for state 3: %llu, after 300 for unpublished "
              "states: %llu, after 300 answers: %llu, after 10 for an older state: %llu, after 300 naming none: "
              "%llu; commands_out_of_order %.0f\n",
              static_cast<unsigned long long>(after_replayed), static_cast<unsigned long long>(after_future),
              static_cast<unsigned long long>(after_answers), static_cast<unsigned long long>(after_older),
              static_cast<unsigned long long>(after_unnamed), out_of_order);
  EXPECT_EQ(after_replayed, 0u);
  EXPECT_EQ(after_future, 0u);
  EXPECT_GT(after_answers, 100u);
  // The cycle that takes the last answer may count it after the answers' read.
  EXPECT_LE(after_older, after_answers + 1);
  EXPECT_GT(after_unnamed, after_older + 100);
  // Each dropped command is counted (best effort on a loaded host may lose a few before they arrive).
  EXPECT_GE(out_of_order, 0.9 * (600 + 10)) << status;
  ASSERT_TRUE(gateway.running()) << read_file(dir + "/gateway.log");
  gateway.signal(SIGTERM);
  EXPECT_EQ(gateway.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/gateway.log");
}

TEST(BadCommandTest, CableStateReportsWhatTheInnerLoopSetWhenAStopsPatternJumps) {
  const std::string dir = scratch_dir("bad_command_pattern_jump");
  CableGatewayUnderTest under_test(dir, 120, "third_party");
  auto& command_out = under_test.command_out;
  auto& state_in = under_test.state_in;
  ASSERT_TRUE(under_test.matched()) << read_file(dir + "/gateway.log");
  // The stop 25 mm inside, limited to 10 N (it sits at its limit), the
  // pattern 0.1 per N; every 20th command the pattern is 1e300 per N. Each
  // command answers the newest state, so that the gateway takes it.
  hx::CableCommand c = good_cable_command();
  hx::CableState state;
  uint64_t newest = 0, states = 0, over_tmax = 0, jumps_sent = 0;
  double highest_commanded = 0.0, highest_stop_force = 0.0;
  const int64_t start = hx::monotonic_ns();
  int64_t next = start;
  for (int k = 0; k < 4000; ++k) {
    next += 1'000'000;
    const bool jump = k >= 300 && k % 20 == 0;
    jumps_sent += jump;
    for (int i = 0; i < 8; ++i) c.grasp_tension_per_n()[i] = jump ? 1e300 : 0.1;
    c.cable_state_seq(newest);
    command_out.write(c);
    while (state_in.take_next(state)) {
      newest = state.header().seq();
      if (hx::monotonic_ns() - start < 300'000'000) continue;
      ++states;
      highest_stop_force = std::max(highest_stop_force, state.grasp_stop_force_n());
      for (int i = 0; i < 8; ++i) {
        highest_commanded = std::max(highest_commanded, state.commanded_n()[i]);
        if (!(state.commanded_n()[i] <= kTmax + 1e-9)) ++over_tmax;
      }
    }
    const int64_t wait = next - hx::monotonic_ns();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
  }
  std::printf("[bad command] pattern jumps: %llu sent; %llu states: commanded at most %.3f N (Tmax %.0f N), stop force "
              "at most %.2f N; %llu values above Tmax\n",
              static_cast<unsigned long long>(jumps_sent), static_cast<unsigned long long>(states), highest_commanded,
              kTmax, highest_stop_force, static_cast<unsigned long long>(over_tmax));
  ASSERT_GT(states, 1000u) << read_file(dir + "/gateway.log");
  EXPECT_GT(highest_stop_force, 5.0) << "the stop must be engaged for the case to arise";
  EXPECT_EQ(over_tmax, 0u);
  under_test.gateway.signal(SIGTERM);
  EXPECT_EQ(under_test.gateway.wait(std::chrono::seconds(5)), 0) << read_file(dir + "/gateway.log");
}

}  // namespace
}  // namespace hx::test
