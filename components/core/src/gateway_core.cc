#include "hx/core/gateway_core.h"

#include <spdlog/spdlog.h>

#include <cstdlib>

#include "hx/core/node.h"
#include "hx/core/stop.h"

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

namespace {
DriverBudget at_rate_of(const NodeRuntime& node, DriverBudget budget) {
  if (!budget.cycle_given && node.period_ns() > 0) budget.cycle_ns = node.period_ns() / 2;
  return budget;
}
}  // namespace

DriverWatch::DriverWatch(NodeRuntime& node, const DriverBudget& budget, std::string driver_label)
    : node_(node),
      health_(at_rate_of(node, budget)),
      label_(std::move(driver_label)),
      exceptions_(node.counter("driver_exceptions")),
      hardware_errors_(node.counter("driver_hardware_errors")),
      overruns_(node.counter("driver_overruns")),
      faults_(node.counter("driver_faults")),
      max_cycle_us_(node.gauge("driver_max_cycle_us")) {
  // Faults of the processes before this one (hx launch counts their exits).
  if (const char* before = std::getenv("HX_DRIVER_FAULTS"); before && std::atoi(before) > 0)
    faults_.set(static_cast<std::uint64_t>(std::atoi(before)));
}

void DriverWatch::publish() {
  const DriverHealthCounters& c = health_.counters();
  exceptions_.set(c.exceptions);
  hardware_errors_.set(c.hardware_errors);
  overruns_.set(c.overruns);
  max_cycle_us_.set(static_cast<double>(c.max_cycle_ns) * 1e-3);
}

bool DriverWatch::cycle(DriverStatus read, DriverStatus write, const DriverExceptions& exceptions,
                        std::int64_t driver_ns) {
  const DriverFault fault = health_.on_cycle(read, write, exceptions.count, driver_ns);
  publish();
  if (fault != DriverFault::none && !reported_)
    report("the cycle", exceptions, read != DriverStatus::ok ? read : write, driver_ns);
  return fault != DriverFault::none;
}

bool DriverWatch::call(const char* what, DriverStatus status, const DriverExceptions& exceptions) {
  const DriverFault fault = health_.on_call(status, exceptions.count);
  publish();
  if (fault != DriverFault::none && !reported_) report(what, exceptions, status, 0);
  return fault != DriverFault::none;
}

void DriverWatch::report(const char* where, const DriverExceptions& exceptions, DriverStatus status,
                         std::int64_t driver_ns) {
  reported_ = true;
  faults_.increment();
  std::string why;
  switch (health_.fault()) {
    case DriverFault::exception: why = std::string("threw: ") + exceptions.last; break;
    case DriverFault::hardware_error: why = std::string("returned ") + to_string(status); break;
    case DriverFault::overrun:
      why = "overran its cycle budget of " + std::to_string(health_.budget().cycle_ns / 1000) + " us in " +
            std::to_string(health_.budget().overruns_to_fault) + " consecutive cycles (the last took " +
            std::to_string(driver_ns / 1000) + " us)";
      break;
    case DriverFault::none: break;
  }
  const std::string message = "driver " + label_ + " faulted in " + where + ": " + why +
                              "; safe output, exiting (status " + std::to_string(kDriverFaultExit) +
                              ") to be restarted";
  node_.report_error(message);
  node_.set_state(NodeState::kFailed);
  request_stop();
}

}  // namespace hx
