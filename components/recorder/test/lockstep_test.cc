// Replay into a component under test in --lockstep (lockstep.h), against a
// fake tension solver: each state goes once the one before was answered; a
// held wrench request goes as the answer to the solver's own effector
// estimate (its effector_seq rewritten to that estimate's seq); a state the
// recording shows no answer to is skipped after the first answered one, and
// those before it are sent unless --from-first-answer; an unanswered state
// makes the outputs differ.
#include <gtest/gtest.h>

#include <deque>
#include <set>
#include <sstream>

#include "hx/recorder/lockstep.h"
#include "hx/recorder/player.h"
#include "replay_test_support.h"

namespace hx::recorder {
namespace {

using test::TestRecording;

// 10 cable states 1 ms apart; the recorded solver's estimate for state k
// (seq 100 + k), the environment's request answering it (seq 200 + k), the
// command for k rendering that request. `answered(k)`: whether the
// recording holds the estimate and command for state k.
void record_solver(TestRecording& r, const std::function<bool(uint64_t)>& answered) {
  const auto state = r.writer("hx/cable/a/state", "hx::CableState", false);
  const auto eff = r.writer("hx/cable/a/effector", "hx::EffectorState", false);
  const auto request = r.writer("hx/cable/a/wrench_request", "hx::WrenchRequest", false);
  const auto command = r.writer("hx/cable/a/command", "hx::CableCommand", false);
  for (uint64_t k = 1; k <= 10; ++k) {
    const uint64_t t = 1'000'000'000 + k * 1'000'000;
    r.add(state, t, test::cable_state(k));
    if (!answered(k)) continue;
    r.add(eff, t + 100'000, test::effector(100 + k, k));
    r.add(request, t + 200'000, test::wrench_request(200 + k, 100 + k, 0.5 * k));
    r.add(command, t + 300'000, test::cable_command(300 + k, k, 5.0, 200 + k, true));
  }
}

// A tension solver: its estimate for each state at once (seq 500 + k), and
// its command once the request answering that estimate came; with
// `answers` false it says nothing.
class FakeSolver final : public ReplaySink, public ComponentOutputs {
 public:
  ComparisonSetup* setup = nullptr;
  bool answers = true;
  std::vector<uint64_t> states;               // header.seq of the states it got
  std::vector<uint64_t> request_echoes;       // effector_seq of the requests it got
  std::set<uint64_t> waiting;                 // states whose request it waits for

  bool send(const PrefetchedMessage& m) override {
    uint64_t seq = 0;
    read_header_seq(m.bytes.data(), m.bytes.size(), seq);
    hx::WrenchRequest request;
    if (m.channel_id == 1) {  // the first writer: hx/cable/a/state
      states.push_back(seq);
      if (answers) {
        out_.push_back({1, test::effector(500 + seq, seq)});
        waiting.insert(seq);
      }
    } else if (test::deserialize<hx::WrenchRequestPubSubType>(m.bytes, request)) {
      request_echoes.push_back(request.effector_seq());
      const uint64_t state = request.effector_seq() > 500 ? request.effector_seq() - 500 : 0;
      if (answers && waiting.erase(state))
        out_.push_back({0, test::cable_command(900 + state, state, 5.0, request.header().seq(), true)});
    }
    return true;
  }
  void drain() override {
    for (; !out_.empty(); out_.pop_front())
      setup->comparisons[out_.front().first]->add_replayed(out_.front().second.data(), out_.front().second.size());
  }
  void wait(int64_t) override {}

 private:
  std::deque<std::pair<std::size_t, std::vector<uint8_t>>> out_;  // (comparison, sample)
};

struct LockstepRun {
  std::unique_ptr<ComparisonSetup> setup;
  ComponentReplayCounts counts;
  bool differs = false;
};

LockstepRun run_lockstep(TestRecording& r, FakeSolver& solver, bool from_first_answer = false,
                         double answer_timeout_s = 1.0) {
  test::StopFlagReset reset;
  ReplaySelection s;
  s.file = r.path();
  s.inputs_of = "tension_solver";
  s.compare = {"hx/cable/a/command", "hx/cable/a/effector"};
  s.lockstep = true;
  s.from_first_answer = from_first_answer;
  std::ostringstream log;
  McapReader& reader = r.read();
  const ReplayPlan plan = plan_replay(reader, reader.summary(), s, log);
  LockstepRun run;
  run.setup = set_up_comparison(reader, reader.summary(), plan, s);
  solver.setup = run.setup.get();
  ComponentReplay component(*run.setup, plan, solver,
                            ComponentReplayOptions{true, answer_timeout_s, plan.start_log_ns, from_first_answer});
  PlaybackControl control(1.0);
  Player player(reader, plan, control, solver, PlayerOptions{false, 100.0, &component, true}, log);
  player.run();
  component.finish();
  run.counts = component.counts();
  run.differs = component.differs();
  return run;
}

TEST(Lockstep, EachHeldRequestGoesAsTheAnswerToTheSolversOwnEstimateAndEveryOutputMatches) {
  TestRecording r;
  record_solver(r, [](uint64_t) { return true; });
  FakeSolver solver;
  const LockstepRun run = run_lockstep(r, solver);
  EXPECT_EQ(run.counts.triggers_sent, 10u);
  EXPECT_EQ(run.counts.triggers_unanswered, 0u);
  EXPECT_EQ(run.counts.guided_answers, 10u);
  EXPECT_EQ(run.counts.guided_missing, 0u);
  EXPECT_EQ(run.counts.guided_sent, 0u);
  EXPECT_EQ(solver.states, (std::vector<uint64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  // The recorded requests echoed 101..110; each went with the fake's own estimate seq.
  EXPECT_EQ(solver.request_echoes, (std::vector<uint64_t>{501, 502, 503, 504, 505, 506, 507, 508, 509, 510}));
  for (const auto& c : run.setup->comparisons) {
    EXPECT_EQ(c->matched(), 10u) << c->topic();
    EXPECT_EQ(c->mismatched(), 0u) << c->topic();
  }
  EXPECT_FALSE(run.differs);
}

TEST(Lockstep, StatesWithoutARecordedAnswerAreSkippedAfterTheFirstAnsweredOneAndSentBeforeIt) {
  TestRecording r;
  record_solver(r, [](uint64_t k) { return k != 1 && k != 2 && k != 5; });
  FakeSolver solver;
  const LockstepRun run = run_lockstep(r, solver);
  EXPECT_EQ(run.counts.leading_unanswered, 2u);
  EXPECT_EQ(run.counts.triggers_skipped, 1u);
  EXPECT_EQ(run.counts.triggers_sent, 9u);
  EXPECT_EQ(solver.states, (std::vector<uint64_t>{1, 2, 3, 4, 6, 7, 8, 9, 10}));
  EXPECT_EQ(run.setup->comparisons[1]->unrecorded(), 2u);  // the estimates for 1 and 2
  EXPECT_EQ(run.setup->comparisons[0]->matched(), 7u);
}

TEST(Lockstep, FromFirstAnswerSendsNoStateBeforeTheFirstAnsweredOne) {
  TestRecording r;
  record_solver(r, [](uint64_t k) { return k > 2; });
  FakeSolver solver;
  const LockstepRun run = run_lockstep(r, solver, true);
  EXPECT_EQ(run.counts.leading_unanswered, 2u);
  EXPECT_EQ(solver.states, (std::vector<uint64_t>{3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(run.counts.triggers_sent, 8u);
  EXPECT_FALSE(run.differs);
}

TEST(Lockstep, AComponentThatDoesNotAnswerDiffers) {
  TestRecording r;
  record_solver(r, [](uint64_t) { return true; });
  FakeSolver solver;
  solver.answers = false;
  const LockstepRun run = run_lockstep(r, solver, false, 0.01);
  EXPECT_EQ(run.counts.triggers_sent, 10u);
  EXPECT_EQ(run.counts.triggers_unanswered, 10u);
  EXPECT_EQ(run.counts.guided_missing, 10u);  // no estimate to answer
  EXPECT_EQ(run.setup->comparisons[0]->unanswered(), 10u);
  EXPECT_TRUE(run.differs);
}

}  // namespace
}  // namespace hx::recorder
