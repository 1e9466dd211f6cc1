// Replay into a component under test: see lockstep.h.
#include "hx/recorder/lockstep.h"

#include <thread>

#include "hx/core/clock.h"
#include "hx/core/stop.h"
#include "hx/core/topics.h"

namespace hx::recorder {

const SeqEcho& GuidedInput::echo() const {
  static const SeqEcho none{};
  const TopicInfo* info = find_topic(topic);
  return info ? info->answers : none;
}

std::string GuidedInput::ack_topic() const {
  const TopicInfo* info = find_topic(topic);
  return info ? answered_topic(*info, topic) : std::string();
}

GuidedInput GuidedInput::for_guide(const std::string& guide) const {
  DeviceNames devices;
  GuidedInput out = *this;
  if (!topic_matches(guide_topic, guide, &devices)) return out;
  out.topic = topic_for(topic, devices);
  out.guide_topic = guide;
  return out;
}

const std::vector<GuidedInput>& guided_inputs() {
  const auto n = [](std::string_view name) { return std::string(name); };
  static const std::vector<GuidedInput> all = {
      {"tension_solver", n(topics::kWrenchRequest.name), n(topics::kCableCommand.name), "wrench_seq", "wrench_fresh",
       false},
      // The lookup service: the scene's hits answer its frames (frame_seq);
      // the recorded command names the frame whose hits it used (frame_seq).
      // The lookup under test runs with --every-state (the recording chose the
      // states that placed frames) and --answer-timeout-ms 250.
      {"lookup_service", n(topics::kCurveHits.name), n(topics::kGloveCommand.name), "frame_seq", "", true}};
  return all;
}

ComponentReplay::ComponentReplay(ComparisonSetup& setup, const ReplayPlan& plan, ComponentOutputs& outputs,
                                 ComponentReplayOptions options)
    : setup_(setup), plan_(plan), outputs_(outputs), options_(options) {}

uint64_t ComponentReplay::held_key(const std::vector<uint8_t>& bytes) const {
  uint64_t key = 0;
  const bool read = setup_.guided->keyed_by_echo
                        ? read_echo_seq(bytes.data(), bytes.size(), setup_.guided->echo().word_after_header, key)
                        : read_header_seq(bytes.data(), bytes.size(), key);
  return read ? key : 0;
}

const PrefetchedMessage* ComponentReplay::next_read_past() {
  if (read_past_.empty()) return nullptr;
  current_ = std::move(read_past_.front());
  read_past_.pop_front();
  return &current_;
}

void ComponentReplay::before_timed_send(const PrefetchedMessage& m) {
  if (m.log_time_ns >= options_.warmup_end_log_ns || topic_of(m) != setup_.trigger) return;
  uint64_t seq = 0;  // 0 when unreadable
  read_header_seq(m.bytes.data(), m.bytes.size(), seq);
  for (const auto& comparison : setup_.comparisons) comparison->exclude(seq);
}

bool ComponentReplay::sends_trigger(uint64_t seq) {
  // A trigger the recording shows no answer to, after the first answered
  // one, never reached the original (lost on the way, or replaced while it
  // was busy): sending it would give the component a history the original
  // did not have.
  bool answered = false;
  for (const auto& comparison : setup_.comparisons) answered = answered || comparison->has_recorded(seq);
  if (answered) answering_ = true;
  if (!answered && answering_) {
    ++counts_.triggers_skipped;
    return false;
  }
  // Before the first answered one they are sent: the original may have
  // received them without answering (no pose yet, say). With
  // --from-first-answer they are not: the original joined late.
  if (!answered) {
    ++counts_.leading_unanswered;
    if (options_.from_first_answer) return false;
  }
  return true;
}

void ComponentReplay::send_held_up_to(double last, const Send& send) {
  // Requests that are not the answer to this state go with no echo, so that
  // the component takes none of them for the answer to the state it waits
  // on (the original did not: they came late or were stale).
  const std::size_t word = setup_.guided->echo().word_after_header;
  while (!held_.empty() && static_cast<double>(held_.front().first) <= last) {
    std::vector<uint8_t>& bytes = held_.front().second.bytes;
    write_echo_seq(bytes.data(), bytes.size(), word, 0);
    send(held_.front().second);
    ++counts_.guided_sent;
    held_.pop_front();
  }
}

void ComponentReplay::send_answer(uint64_t seq, double named, const Send& send) {
  OutputComparison& ack = *setup_.ack;
  const int64_t end = monotonic_ns() + static_cast<int64_t>(options_.answer_timeout_s * 1e9);
  while (!ack.has_replayed(seq) && monotonic_ns() < end && !stop_flag().load()) {
    outputs_.drain();
    if (!ack.has_replayed(seq)) outputs_.wait(1'000'000);
  }
  while (!held_.empty() && static_cast<double>(held_.front().first) < named) held_.pop_front();
  if (held_.empty() || static_cast<double>(held_.front().first) != named || !ack.has_replayed(seq)) {
    ++counts_.guided_missing;
    return;
  }
  PrefetchedMessage answer = std::move(held_.front().second);
  held_.pop_front();
  if (write_echo_seq(answer.bytes.data(), answer.bytes.size(), setup_.guided->echo().word_after_header,
                     ack.replayed_header_seq(seq))) {
    send(answer);
    ++counts_.guided_answers;
  } else {
    ++counts_.guided_missing;
  }
}

void ComponentReplay::lockstep(const PrefetchedMessage& m, const ReadAhead& read_ahead, const Send& send) {
  const GuidedInput* guided = setup_.guided.get();
  if (guided && topic_of(m) == guided->topic) {
    hold(m);
    return;
  }
  if (topic_of(m) != setup_.trigger) {
    send(m);
    return;
  }
  uint64_t seq = 0;  // 0 when unreadable
  read_header_seq(m.bytes.data(), m.bytes.size(), seq);
  if (m.log_time_ns < options_.warmup_end_log_ns)
    for (const auto& comparison : setup_.comparisons) comparison->exclude(seq);
  // The request the recorded answer names (0: none recorded, or free space).
  const double named = guided ? setup_.guide->recorded_field(seq, guided->guide_field).value_or(0.0) : 0.0;
  const bool fresh = named > 0 && (guided->fresh_field.empty() ||
                                   setup_.guide->recorded_field(seq, guided->fresh_field).value_or(0.0) != 0.0);
  if (!sends_trigger(seq)) return;
  const PrefetchedMessage trigger = m;  // m is invalid once more is read
  if (named > 0) {
    // The request it was solved for may be logged after it: read ahead to it.
    while (held_.empty() || static_cast<double>(held_.back().first) < named) {
      const PrefetchedMessage* ahead = read_ahead();
      if (!ahead) break;
      if (topic_of(*ahead) == guided->topic)
        hold(*ahead);
      else
        read_past_.push_back(*ahead);
    }
    // Older requests the original had before this state (e.g. the first
    // ones, which make the environment live): before it, given 2 ms to land.
    // Stale: the named one too, so that the solver has it when the state
    // comes, waits out its budget and takes it, as the original did. (Sent
    // after the state, a first request came too late once in ~10 replays:
    // the solver, not live yet, answered at once for free space.)
    const uint64_t before = counts_.guided_sent;
    send_held_up_to(fresh ? named - 1 : named, send);
    if (counts_.guided_sent > before) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  send(trigger);
  ++counts_.triggers_sent;
  // Fresh: wait for the ack, then send the request as its answer.
  if (fresh) send_answer(seq, named, send);
  if (!wait_for_answers(seq)) ++counts_.triggers_unanswered;
}

bool ComponentReplay::wait_for_answers(uint64_t seq) {
  bool expected = false;
  for (const auto& c : setup_.comparisons) expected = expected || c->has_recorded(seq);
  const int64_t end =
      monotonic_ns() + (expected ? static_cast<int64_t>(options_.answer_timeout_s * 1e9) : 2'000'000);
  for (;;) {
    outputs_.drain();
    bool all = true;
    for (const auto& c : setup_.comparisons) all = all && (!c->has_recorded(seq) || c->has_replayed(seq));
    if (expected && all) return true;
    if (monotonic_ns() >= end || stop_flag().load()) return !expected;
    outputs_.wait(1'000'000);
  }
}

void ComponentReplay::finish() {
  const int64_t end = monotonic_ns() + static_cast<int64_t>(options_.answer_timeout_s * 1e9);
  while (monotonic_ns() < end && !stop_flag().load()) {
    outputs_.drain();
    outputs_.wait(5'000'000);
  }
  outputs_.drain();
}

bool ComponentReplay::differs() const {
  bool differs = counts_.triggers_unanswered > 0 && options_.lockstep;
  for (const auto& c : setup_.comparisons) differs = differs || c->mismatched() > 0;
  return differs;
}

}  // namespace hx::recorder
