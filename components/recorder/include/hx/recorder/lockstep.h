#pragma once
// Replay into a component under test (`hx replay --inputs-of NODE --compare
// TOPICS [--lockstep]`, docs/recording.md): the recorded inputs go to the
// component, its outputs are matched to the recorded ones by the input seq
// they echo (OutputComparison, hx/recorder/compare.h).
//
// In --lockstep each input that the outputs answer (the trigger: a cable or
// glove state) is sent only once the component has answered the one before,
// so the comparison does not depend on load; the other inputs go on as they
// come in the file. An input that answers one of the component's outputs
// (GuidedInput: the environment's wrench request answers the solver's
// effector estimate, by effector_seq) is held back and sent as the recording
// shows the original got it. The recorded command for state k names the
// request it was solved for (wrench_seq) and whether that request answered
// state k's own estimate (wrench_fresh):
//   - fresh: after state k, once the solver under test has published its
//     estimate for k, that request is sent with effector_seq set to the
//     estimate's seq, so the solver takes it as the answer, as it did;
//   - stale: the request (and no newer one) is sent before state k, and the
//     solver answers when its budget expires, for the newest request, as it
//     did. The solver under test runs with a budget longer than any hop
//     (--wrench-budget-us 100000) and --wrench-timeout-ms 10000, so that
//     neither a slow machine nor a paused replay changes what it solves for.
// The lookup service's hits are guided the same way (always fresh).
//
// DDS-free in its logic: the messages go out through a Send function and the
// component's outputs come in through ComponentOutputs (hx replay: a raw
// reader per compared topic), so lockstep_test drives it with a fake component.
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "hx/core/topic_registry.h"
#include "hx/recorder/replay.h"
#include "hx/recorder/replay_setup.h"

namespace hx::recorder {

/// An input held back in --lockstep and sent as the answer to one of the
/// component's outputs.
struct GuidedInput {
  std::string node;         ///< the component: tension_solver
  std::string topic;        ///< the input held back: hx/cable/{platform}/wrench_request
  std::string guide_topic;  ///< the compared output that names it: hx/cable/{platform}/command
  std::string guide_field;  ///< by: wrench_seq
  std::string fresh_field;  ///< whether it answered the trigger's own ack: wrench_fresh (empty: always)
  /// What guide_field names in a held sample: its header.seq (false), or the
  /// seq it echoes (true: a glove command's frame_seq names the hits' frame_seq).
  bool keyed_by_echo = false;

  /// What `topic` answers and by which field (the topic registry's).
  const SeqEcho& echo() const;
  /// The output it answers: hx/cable/a/effector for hx/cable/a/wrench_request.
  std::string ack_topic() const;
  /// This input of the instance whose output `guide` is (hx/cable/a/command).
  GuidedInput for_guide(const std::string& guide) const;
};
/// The solver's wrench requests and the lookup's curve hits.
const std::vector<GuidedInput>& guided_inputs();

/// The component under test's side.
class ComponentOutputs {
 public:
  virtual ~ComponentOutputs() = default;
  /// Hands every output that arrived to its comparison (OutputComparison::add_replayed).
  virtual void drain() = 0;
  /// Returns when an output may have arrived, or after `timeout_ns`.
  virtual void wait(int64_t timeout_ns) = 0;
};

struct ComponentReplayOptions {
  bool lockstep = false;
  double answer_timeout_s = 1.0;   ///< the longest wait for an answer
  uint64_t warmup_end_log_ns = 0;  ///< the outputs for inputs logged before are not compared
  bool from_first_answer = false;  ///< --lockstep: no input before the first one the recording answers
};

/// What was sent to the component and how it answered.
struct ComponentReplayCounts {
  uint64_t triggers_sent = 0;
  uint64_t triggers_unanswered = 0;  ///< within the answer timeout
  uint64_t triggers_skipped = 0;     ///< no recorded answer after the first answered one
  uint64_t leading_unanswered = 0;   ///< before the first answered one
  uint64_t guided_sent = 0;          ///< held inputs sent otherwise (older or stale)
  uint64_t guided_answers = 0;       ///< held inputs sent as answers
  uint64_t guided_missing = 0;
};

class ComponentReplay {
 public:
  using Send = std::function<void(const PrefetchedMessage&)>;
  /// The next message of the file (nullptr at the end), for reading ahead.
  using ReadAhead = std::function<const PrefetchedMessage*()>;

  /// `setup`, `plan` and `outputs` must outlive it.
  ComponentReplay(ComparisonSetup& setup, const ReplayPlan& plan, ComponentOutputs& outputs,
                  ComponentReplayOptions options);

  /// --lockstep: one message of the file, sent (or held, or skipped) as the
  /// recording shows the original got it; a trigger returns once the
  /// component answered it or the answer timeout passed. `m` stays valid
  /// only until `read_ahead` is called.
  void lockstep(const PrefetchedMessage& m, const ReadAhead& read_ahead, const Send& send);
  /// A message read past while looking for a held one: before the file's next (nullptr: none).
  const PrefetchedMessage* next_read_past();

  /// On the recorded timing: before `m` is sent (a trigger in the warm-up is not compared).
  void before_timed_send(const PrefetchedMessage& m);
  /// Takes the outputs that arrived.
  void drain() { outputs_.drain(); }
  /// After the last input: the last answers, within the answer timeout.
  void finish();

  const ComparisonSetup& setup() const { return setup_; }
  const ComponentReplayCounts& counts() const { return counts_; }
  /// Whether the outputs differ from the recording (in --lockstep, also an unanswered trigger).
  bool differs() const;

 private:
  const std::string& topic_of(const PrefetchedMessage& m) const { return plan_.writers[m.channel_id].topic; }
  /// The key the guide names in a held sample.
  uint64_t held_key(const std::vector<uint8_t>& bytes) const;
  void hold(const PrefetchedMessage& m) { held_.emplace_back(held_key(m.bytes), m); }
  /// Whether trigger `seq` is sent (counts those that are not).
  bool sends_trigger(uint64_t seq);
  /// Held inputs up to the key `last`, with no echo (not the answer the component waits on).
  void send_held_up_to(double last, const Send& send);
  /// Fresh: waits for the component's ack of trigger `seq`, then sends the held input `named` as its answer.
  void send_answer(uint64_t seq, double named, const Send& send);
  /// Waits until every compared topic that recorded an answer to trigger `seq`
  /// has the component's answer (or, when none recorded one, 2 ms of quiet).
  bool wait_for_answers(uint64_t seq);

  ComparisonSetup& setup_;
  const ReplayPlan& plan_;
  ComponentOutputs& outputs_;
  const ComponentReplayOptions options_;
  ComponentReplayCounts counts_;
  std::deque<std::pair<uint64_t, PrefetchedMessage>> held_;  // guided input samples by key
  std::deque<PrefetchedMessage> read_past_;
  PrefetchedMessage current_;  // the one handed out by next_read_past()
  bool answering_ = false;     // a trigger with a recorded answer was sent
};

}  // namespace hx::recorder
