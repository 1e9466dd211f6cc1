// What every device gateway does around its driver, written once for the
// cable units and the glove (beside the device lifecycle, hx/core/device.h).
//
// Each command names the state it answers (cable_state_seq,
// glove_state_seq; 0: a client that names none). The gateway remembers the
// last kRememberedStates states it published, and
//   - takes a command only when it answers one of them, and none older than
//     a state a command already taken answered: a sample reordered across
//     hosts, one left from before this gateway started, or a recorded one
//     sent again (docs/security.md, "Protection") is dropped and counted
//     (commands_out_of_order); a command naming no state is taken;
//   - times every command taken from its state's publication to its arrival
//     (answer_latency_p50/_p99_us; haptic_latency_* for the cable commands
//     that carry the scene's wrench for that state);
//   - counts the cycles that start while commands flow without the answer to
//     the previous state (stale_cycles; stale_permille over the last second);
//   - reports its DeviceCounters in its state message (commands_accepted,
//     commands_rejected, commands_clamped, command_timeouts) and its status
//     (the same names, and safe_state).
//
// Every member is the gateway's strand's (its command handler and its cycle
// hold the strand), except report(), which only stores atomics.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hx/core/device.h"
#include "hx/core/driver_health.h"
#include "hx/core/driver_plugin.h"
#include "hx/core/histogram.h"
#include "hx/core/metrics.h"

namespace hx {

class NodeRuntime;

/// The states a gateway published and the commands it took (no DDS, no clock).
class AnsweredStates {
 public:
  static constexpr std::size_t kRememberedStates = 64;
  struct Published {
    std::uint64_t seq = 0;
    std::int64_t published_ns = 0;  // CLOCK_MONOTONIC, right before the write (answer latency)
    std::int64_t device_ns = 0;     // the cycle's device time (the age of a command's reference)
  };
  enum class Verdict : std::uint8_t {
    taken,         // answers a remembered state, none older than one taken
    names_none,    // state seq 0: a client that names no state
    out_of_order,  // answers no remembered state, or an older one than a command taken
  };

  /// State `seq` is about to be written.
  void published(std::uint64_t seq, std::int64_t published_ns, std::int64_t device_ns) {
    ring_[seq % ring_.size()] = {seq, published_ns, device_ns};
  }
  /// The verdict on a command answering `state_seq`; a taken one moves the
  /// newest answered state on. `answered` is the state it answers (taken only).
  Verdict take(std::uint64_t state_seq, const Published** answered = nullptr);
  /// The newest state a taken command answered (0: none yet).
  std::uint64_t newest_answered() const { return newest_answered_; }
  /// The newest state a command taken named (the floor of the next verdicts).
  std::uint64_t newest_taken() const { return newest_taken_; }

 private:
  std::array<Published, kRememberedStates> ring_{};
  std::uint64_t newest_taken_ = 0;
  std::uint64_t newest_answered_ = 0;
};

/// Where a gateway's figures go (its ComponentStatus: NodeRuntime's
/// histograms and metrics, under the names in this file's header comment).
struct GatewayFigures {
  DurationHistogram& answer_latency;
  /// haptic_latency_*: the commands that say they carry the scene's answer
  /// to the state they name (the cable's wrench_fresh); nullptr: not timed.
  DurationHistogram* haptic_latency;
  Counter& commands_out_of_order;
  /// stale_cycles / stale_permille: for a loop that answers every state (the
  /// cable's; the glove's lookup answers some of them); nullptr: not counted.
  Counter* stale_cycles;
  Gauge* stale_permille;
  Counter& commands_accepted;
  Counter& commands_rejected;
  Counter& commands_clamped;
  Counter& command_timeouts;
  Gauge& safe_state;
  /// Commands answering another device's state (two gateways of one name).
  Counter& commands_for_another_device;

  /// The figures on a node's status, created once at start-up.
  static GatewayFigures on(NodeRuntime& node, bool haptic_latency, bool stale_cycles);
};

/// The answered states, the latencies, the stale cycles and the counters'
/// report of one gateway.
class GatewayCore {
 public:
  explicit GatewayCore(const GatewayFigures& figures) : figures_(figures) {}

  // The command handler.
  /// Whether to take a command answering `state_seq` that arrived at
  /// `receive_ns`; times it when taken (`carries_haptic`: it also closes the
  /// haptic chain). `state_device_ns` gets its state's device time (0: it
  /// names none).
  bool accept(std::uint64_t state_seq, std::int64_t receive_ns, bool carries_haptic = false,
              std::int64_t* state_device_ns = nullptr);
  /// Before accept(): false, counted, for a command that says it answers a
  /// state of another writer than this gateway's (hx::answers_writer): a
  /// second device of the same name, whose states number alike.
  bool meant_for_this_device(bool answers_this_device) {
    if (!answers_this_device) figures_.commands_for_another_device.increment();
    return answers_this_device;
  }
  /// A command has been taken since the start (the loop is closed by someone).
  bool commands_seen() const { return commands_seen_; }
  std::uint64_t newest_answered() const { return states_.newest_answered(); }

  // The cycle.
  /// At the start of a cycle whose previous state was `last_published_seq`:
  /// a stale cycle when commands flow (`loop_closed`: seen, not timed out)
  /// and none answered it yet. `wall_now_ns` closes the 1 s permille window.
  void begin_cycle(std::int64_t wall_now_ns, std::uint64_t last_published_seq, bool loop_closed);
  /// State `seq` is about to be written at `published_ns` (monotonic) for the cycle at `device_ns`.
  void published(std::uint64_t seq, std::int64_t published_ns, std::int64_t device_ns) {
    states_.published(seq, published_ns, device_ns);
  }
  /// The device's counters into its state message and its status.
  template <class StateMessage>
  void report(const DeviceCounters& counters, StateMessage& state) {
    state.commands_accepted(counters.commands_accepted);
    state.commands_rejected(counters.commands_rejected_non_finite);
    state.commands_clamped(counters.values_clamped);
    state.command_timeouts(counters.timeouts);
    report_status(counters);
  }
  /// The counters into the status only.
  void report_status(const DeviceCounters& counters);

 private:
  AnsweredStates states_;
  bool commands_seen_ = false;
  GatewayFigures figures_;
  std::uint64_t window_cycles_ = 0, window_stale_ = 0;
  std::int64_t window_start_ns_ = 0;
};

/// A gateway's driver under watch (hx/core/driver_health.h): each cycle's
/// verdict, published on the node's status as driver_exceptions,
/// driver_hardware_errors, driver_overruns, driver_max_cycle_us and
/// driver_faults (this process's, plus those of the processes before it:
/// $HX_DRIVER_FAULTS, set by hx launch), and what a fault does: the
/// message logged and set as last_error, the node failed, a stop requested.
/// The gateway goes to its safe output itself and returns exit_code(). A
/// budget not given in the file is half of the node's period.
class DriverWatch {
 public:
  DriverWatch(NodeRuntime& node, const DriverBudget& budget, std::string driver_label);

  /// The cycle's statuses and how long read + write took (wall time);
  /// true once the driver has faulted (reported the first time).
  bool cycle(DriverStatus read, DriverStatus write, const DriverExceptions& exceptions, std::int64_t driver_ns);
  /// A call outside the cycle (`what`: "activate"); true when it faulted.
  bool call(const char* what, DriverStatus status, const DriverExceptions& exceptions);
  bool faulted() const { return health_.fault() != DriverFault::none; }
  /// kDriverFaultExit after a fault, else 0.
  int exit_code() const { return faulted() ? kDriverFaultExit : 0; }
  const DriverHealth& health() const { return health_; }

 private:
  void publish();
  void report(const char* where, const DriverExceptions& exceptions, DriverStatus status, std::int64_t driver_ns);

  NodeRuntime& node_;
  DriverHealth health_;
  std::string label_;
  bool reported_ = false;
  Counter& exceptions_;
  Counter& hardware_errors_;
  Counter& overruns_;
  Counter& faults_;
  Gauge& max_cycle_us_;
};

}  // namespace hx
