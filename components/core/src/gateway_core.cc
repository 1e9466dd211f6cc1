#include "hx/core/gateway_core.h"

#include "hx/core/node.h"

namespace hx {

AnsweredStates::Verdict AnsweredStates::take(std::uint64_t state_seq, const Published** answered) {
  if (state_seq == 0) return Verdict::names_none;
  const Published& p = ring_[state_seq % ring_.size()];
  if (p.seq != state_seq || state_seq < newest_taken_) return Verdict::out_of_order;
  newest_taken_ = state_seq;
  if (state_seq > newest_answered_) newest_answered_ = state_seq;
  if (answered) *answered = &p;
  return Verdict::taken;
}

GatewayFigures GatewayFigures::on(NodeRuntime& node, bool haptic_latency, bool stale_cycles) {
  return {node.histogram("answer_latency"),
          haptic_latency ? &node.histogram("haptic_latency") : nullptr,
          node.counter("commands_out_of_order"),
          stale_cycles ? &node.counter("stale_cycles") : nullptr,
          stale_cycles ? &node.gauge("stale_permille") : nullptr,
          node.counter("commands_accepted"),
          node.counter("commands_rejected"),
          node.counter("commands_clamped"),
          node.counter("command_timeouts"),
          node.gauge("safe_state"),
          node.counter("commands_for_another_device")};
}

bool GatewayCore::accept(std::uint64_t state_seq, std::int64_t receive_ns, bool carries_haptic,
                         std::int64_t* state_device_ns) {
  const AnsweredStates::Published* answered = nullptr;
  const AnsweredStates::Verdict verdict = states_.take(state_seq, &answered);
  if (state_device_ns) *state_device_ns = 0;
  if (verdict == AnsweredStates::Verdict::out_of_order) {
    figures_.commands_out_of_order.increment();
    return false;
  }
  commands_seen_ = true;
  if (verdict == AnsweredStates::Verdict::taken) {
    figures_.answer_latency.record(receive_ns - answered->published_ns);
    if (carries_haptic && figures_.haptic_latency) figures_.haptic_latency->record(receive_ns - answered->published_ns);
    if (state_device_ns) *state_device_ns = answered->device_ns;
  }
  return true;
}

void GatewayCore::begin_cycle(std::int64_t wall_now_ns, std::uint64_t last_published_seq, bool loop_closed) {
  if (!figures_.stale_cycles) return;
  if (last_published_seq > 0 && loop_closed) {
    ++window_cycles_;
    if (states_.newest_answered() < last_published_seq) {
      ++window_stale_;
      figures_.stale_cycles->increment();
    }
  }
  if (wall_now_ns - window_start_ns_ >= 1'000'000'000) {
    figures_.stale_permille->set(
        window_cycles_ ? 1000.0 * static_cast<double>(window_stale_) / static_cast<double>(window_cycles_) : 0.0);
    window_cycles_ = window_stale_ = 0;
    window_start_ns_ = wall_now_ns;
  }
}

void GatewayCore::report_status(const DeviceCounters& counters) {
  figures_.commands_accepted.set(counters.commands_accepted);
  figures_.commands_rejected.set(counters.commands_rejected_non_finite);
  figures_.commands_clamped.set(counters.values_clamped);
  figures_.command_timeouts.set(counters.timeouts);
  figures_.safe_state.set(counters.timed_out ? 1.0 : 0.0);
}

}  // namespace hx
