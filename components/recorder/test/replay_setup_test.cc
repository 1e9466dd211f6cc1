// What hx replay sends and compares (replay_setup.h): the channels a
// selection picks (never a compared output or a replay's own controls), the
// window, the refusals with the exit code and message hx replay gives, and
// the comparison's trigger and guided input.
#include <gtest/gtest.h>

#include <sstream>

#include "hx/recorder/lockstep.h"
#include "hx/recorder/replay_setup.h"
#include "replay_test_support.h"

namespace hx::recorder {
namespace {

using test::TestRecording;

// 10 cable states 1 ms apart from t = 1 s, the solver's effector and
// command for each, a wrench request for each effector, a replay control:
// of the platform `p` (and no control when `control_too` is false).
void record_platform(TestRecording& r, const std::string& p = "a", bool control_too = true) {
  const auto state = r.writer("hx/cable/" + p + "/state", "hx::CableState", false);
  const auto eff = r.writer("hx/cable/" + p + "/effector", "hx::EffectorState", false);
  const auto request = r.writer("hx/cable/" + p + "/wrench_request", "hx::WrenchRequest", false);
  const auto command = r.writer("hx/cable/" + p + "/command", "hx::CableCommand", false);
  for (uint64_t k = 1; k <= 10; ++k) {
    const uint64_t t = 1'000'000'000 + k * 1'000'000;
    r.add(state, t, test::cable_state(k));
    r.add(eff, t + 100'000, test::effector(100 + k, k));
    r.add(request, t + 200'000, test::wrench_request(200 + k, 100 + k, 1.0));
    r.add(command, t + 300'000, test::cable_command(300 + k, k, 5.0, 200 + k, true));
  }
  if (control_too) r.add(r.writer("hx/replay/control", "hx::ReplayState"), 1'000'000'000, test::cable_state(1));  // any bytes: never replayed
}

ReplaySelection selection(const std::string& file) {
  ReplaySelection s;
  s.file = file;
  return s;
}

// The exit code and message of a refused set-up ({0, ""} when it is not refused).
std::pair<int, std::string> refusal(TestRecording& r, const ReplaySelection& s) {
  std::ostringstream log;
  McapReader& reader = r.read();
  try {
    const ReplayPlan plan = plan_replay(reader, reader.summary(), s, log);
    set_up_comparison(reader, reader.summary(), plan, s);
  } catch (const ReplaySetupError& e) {
    return {e.exit_code(), e.what()};
  }
  return {0, ""};
}

TEST(PlanReplay, EveryChannelButTheReplaysOwnControlsAndTheWindowFromTheFile) {
  TestRecording r;
  record_platform(r);
  std::ostringstream log;
  McapReader& reader = r.read();
  const ReplayPlan plan = plan_replay(reader, reader.summary(), selection(r.path()), log);
  EXPECT_EQ(plan.topics(), (std::vector<std::string>{"hx/cable/a/state", "hx/cable/a/effector", "hx/cable/a/wrench_request",
                                                     "hx/cable/a/command"}));
  EXPECT_EQ(plan.channel_count, 4u);
  EXPECT_EQ(plan.total_messages, 40u);
  EXPECT_EQ(plan.first_ns, 1'001'000'000u);
  EXPECT_EQ(plan.last_ns, 1'010'300'000u);
  EXPECT_EQ(plan.start_log_ns, plan.first_ns);
  EXPECT_EQ(plan.end_log_ns, plan.last_ns);
  EXPECT_NEAR(plan.fastest_period_s, 0.001, 1e-12);  // every topic: 1 ms
  EXPECT_TRUE(plan.writers[1].topic == "hx/cable/a/state" && !plan.writers[1].reliable);  // channel ids from 1
  EXPECT_TRUE(log.str().empty()) << log.str();
}

TEST(PlanReplay, InputsOfAComponentAreWhatItsRoleReadsAndTheWindowIsCut) {
  TestRecording r;
  record_platform(r);
  ReplaySelection s = selection(r.path());
  s.inputs_of = "hx_tension_solver";
  s.start_s = 0.002;
  s.end_s = 0.005;
  std::ostringstream log;
  McapReader& reader = r.read();
  const ReplayPlan plan = plan_replay(reader, reader.summary(), s, log);
  EXPECT_EQ(plan.topics(), (std::vector<std::string>{"hx/cable/a/state", "hx/cable/a/wrench_request"}));
  EXPECT_EQ(plan.start_log_ns, 1'003'000'000u);
  EXPECT_EQ(plan.end_log_ns, 1'006'000'000u);
}

// Two platforms in one recording (issue 23): the inputs of platform b's
// solver are b's, and its comparison is triggered by b's states.
TEST(PlanReplay, InputsOfOneDevicesComponentAreThatDevicesTopics) {
  TestRecording r;
  record_platform(r, "a");
  record_platform(r, "b", false);
  ReplaySelection s = selection(r.path());
  s.inputs_of = "tension_solver";
  s.platform = "b";
  s.compare = {"hx/cable/b/command", "hx/cable/b/effector"};
  std::ostringstream log;
  McapReader& reader = r.read();
  const ReplayPlan plan = plan_replay(reader, reader.summary(), s, log);
  EXPECT_EQ(plan.topics(), (std::vector<std::string>{"hx/cable/b/state", "hx/cable/b/wrench_request"}));
  s.lockstep = true;
  const auto setup = set_up_comparison(reader, reader.summary(), plan, s);
  ASSERT_NE(setup, nullptr);
  EXPECT_EQ(setup->trigger, "hx/cable/b/state");
  ASSERT_NE(setup->guided, nullptr);
  EXPECT_EQ(setup->guided->topic, "hx/cable/b/wrench_request");
  EXPECT_EQ(setup->guided->ack_topic(), "hx/cable/b/effector");
  // Without --platform, every platform's inputs.
  s.platform.clear();
  s.compare.clear();
  s.lockstep = false;
  EXPECT_EQ(plan_replay(reader, reader.summary(), s, log).topics(),
            (std::vector<std::string>{"hx/cable/a/state", "hx/cable/a/wrench_request", "hx/cable/b/state",
                                      "hx/cable/b/wrench_request"}));
}

TEST(PlanReplay, ComparedOutputsAreNeverReplayed) {
  TestRecording r;
  record_platform(r);
  ReplaySelection s = selection(r.path());
  s.compare = {"hx/cable/a/command"};
  std::ostringstream log;
  McapReader& reader = r.read();
  const ReplayPlan plan = plan_replay(reader, reader.summary(), s, log);
  EXPECT_EQ(plan.topics(), (std::vector<std::string>{"hx/cable/a/state", "hx/cable/a/effector", "hx/cable/a/wrench_request"}));
}

TEST(PlanReplay, ContradictingOptionsAreRefusedWithExitTwoAndTheirReason) {
  TestRecording r;
  record_platform(r);
  ReplaySelection s = selection(r.path());
  s.lockstep = true;
  EXPECT_EQ(refusal(r, s),
            std::make_pair(2, std::string("--lockstep needs --compare TOPICS: the outputs that answer each input")));
  s = selection(r.path());
  s.from_first_answer = true;
  EXPECT_EQ(refusal(r, s).first, 2);
  EXPECT_NE(refusal(r, s).second.find("--from-first-answer needs --lockstep"), std::string::npos);
  s = selection(r.path());
  s.compare = {"hx/cable/a/command"};
  s.loop = true;
  EXPECT_EQ(refusal(r, s), std::make_pair(2, std::string("--compare and --loop: a comparison is one pass")));
  s = selection(r.path());
  s.compare = {"hx/cable/a/command"};
  s.topics = {"hx/cable/*"};
  EXPECT_EQ(refusal(r, s),
            std::make_pair(2, std::string("hx/cable/a/command is both replayed (--topics) and compared (--compare)")));
  s = selection(r.path());
  s.inputs_of = "recorder";
  EXPECT_EQ(refusal(r, s).first, 2);
  EXPECT_NE(refusal(r, s).second.find("not a component that reads topics (known: "), std::string::npos);
  EXPECT_NE(refusal(r, s).second.find("tension_solver"), std::string::npos);
  s = selection(r.path());
  s.start_s = 0.002;
  s.end_s = 0.001;
  EXPECT_EQ(refusal(r, s).first, 2);
}

TEST(PlanReplay, NothingToReplayOrAStartPastTheEndExitsOne) {
  TestRecording r;
  record_platform(r);
  ReplaySelection s = selection(r.path());
  s.topics = {"hx/glove/*"};
  EXPECT_EQ(refusal(r, s).first, 1);
  EXPECT_NE(refusal(r, s).second.find("for the selected topics"), std::string::npos);
  s = selection(r.path());
  s.start_s = 60.0;
  EXPECT_EQ(refusal(r, s).first, 1);
  EXPECT_NE(refusal(r, s).second.find("is past the end of the recording"), std::string::npos);
}

TEST(SetUpComparison, TheTriggerIsTheInputTheComparedOutputsAnswerAndTheRecordedOutputsAreLoaded) {
  TestRecording r;
  record_platform(r);
  ReplaySelection s = selection(r.path());
  s.inputs_of = "tension_solver";
  s.compare = {"hx/cable/a/command", "hx/cable/a/effector"};
  s.lockstep = true;
  std::ostringstream log;
  McapReader& reader = r.read();
  const ReplayPlan plan = plan_replay(reader, reader.summary(), s, log);
  const auto setup = set_up_comparison(reader, reader.summary(), plan, s);
  ASSERT_TRUE(setup);
  EXPECT_EQ(setup->trigger, "hx/cable/a/state");
  ASSERT_EQ(setup->comparisons.size(), 2u);
  EXPECT_EQ(setup->types_by_comparison, (std::vector<std::string>{"hx::CableCommand", "hx::EffectorState"}));
  EXPECT_EQ(setup->comparisons[0]->recorded(), 10u);
  EXPECT_TRUE(setup->comparisons[0]->has_recorded(4));
  ASSERT_NE(setup->guided, nullptr);
  EXPECT_EQ(setup->guided->topic, "hx/cable/a/wrench_request");
  EXPECT_EQ(setup->guided->ack_topic(), "hx/cable/a/effector");
  EXPECT_EQ(setup->guide, setup->comparisons[0].get());
  EXPECT_EQ(setup->ack, setup->comparisons[1].get());
}

TEST(SetUpComparison, WithoutCompareThereIsNone) {
  TestRecording r;
  record_platform(r);
  std::ostringstream log;
  McapReader& reader = r.read();
  const ReplayPlan plan = plan_replay(reader, reader.summary(), selection(r.path()), log);
  EXPECT_EQ(set_up_comparison(reader, reader.summary(), plan, selection(r.path())), nullptr);
}

TEST(SetUpComparison, RefusalsNameTheTopic) {
  TestRecording r;
  record_platform(r);
  ReplaySelection s = selection(r.path());
  s.compare = {"hx/glove/right/command"};
  EXPECT_EQ(refusal(r, s), std::make_pair(2, "--compare hx/glove/right/command: not in " + r.path() +
                                                 " (or recorded without a schema)"));
  s.compare = {"hx/cable/a/command", "hx/cable/a/wrench_request"};
  EXPECT_EQ(refusal(r, s).first, 2);
  EXPECT_NE(refusal(r, s).second.find("answers hx/cable/a/effector, the others hx/cable/a/state"), std::string::npos);
  s.compare = {"hx/cable/a/command"};
  s.tolerances = {"tension_n"};
  EXPECT_EQ(refusal(r, s).first, 2);
  EXPECT_EQ(refusal(r, s).second.rfind("--tolerance ", 0), 0u);
  // --lockstep into the solver: its effector must be compared too (the wrench answers it).
  s = selection(r.path());
  s.inputs_of = "tension_solver";
  s.compare = {"hx/cable/a/command"};
  s.lockstep = true;
  EXPECT_EQ(refusal(r, s), std::make_pair(2, std::string("--lockstep into tension_solver: compare hx/cable/a/effector "
                                                         "too (hx/cable/a/wrench_request answers it)")));
  // --lockstep needs the trigger replayed.
  s = selection(r.path());
  s.topics = {"hx/cable/a/wrench_request"};
  s.compare = {"hx/cable/a/command"};
  s.lockstep = true;
  EXPECT_EQ(refusal(r, s).first, 2);
  EXPECT_NE(refusal(r, s).second.find("which is not replayed"), std::string::npos);
}

}  // namespace
}  // namespace hx::recorder
