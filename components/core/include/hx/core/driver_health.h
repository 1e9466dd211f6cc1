// A gateway's judgement of its driver, each cycle: a driver that threw,
// returned hardware_error, or overran its cycle budget too often in a row is
// faulted. Pure (no clock, no process): the gateways feed it what they
// measured, and on a fault go to their safe output and exit with
// kDriverFaultExit, so that the supervisor restarts them by their policy
// (docs/drivers.md, "Containment").
//
// Why the process, not the driver, is restarted: a new process configures
// the driver from its file again, with nothing left of the faulted
// instance (its threads, its link, memory it may have corrupted), and the
// supervisor's policy (backoff, max_restarts within a window, hx status's
// restarts) already says how often that may happen. The budget counts only
// consecutive overruns, so that one cycle stalled by the host (a page
// fault, a preempted core) is counted but does not fault a working driver.
#pragma once

#include <cstdint>

#include "hx/core/config.h"
#include "hx/core/device.h"

namespace hx {

/// The exit status of a gateway whose driver faulted (sysexits' EX_TEMPFAIL:
/// try again). hx launch restarts it by its policy (unlike exit 2, a
/// configuration error) and counts it as driver_faults in the next process.
inline constexpr int kDriverFaultExit = 75;

enum class DriverFault : std::uint8_t { none = 0, exception = 1, hardware_error = 2, overrun = 3 };
const char* to_string(DriverFault fault);

struct DriverBudget {
  /// The driver's read + write of one cycle may take this long (wall time).
  std::int64_t cycle_ns = 500'000;
  /// This many consecutive cycles over it fault the driver.
  int overruns_to_fault = 10;
  /// cycle_ns came from the file; otherwise it is half the period, and a
  /// gateway run at another rate (--rate) takes half of its own (DriverWatch).
  bool cycle_given = false;
};

/// `driver_budget: {cycle_us, overruns_to_fault}` of a gateway file (both
/// optional); the default cycle budget is half of the period.
DriverBudget load_driver_budget(const ConfigNode* section, double cycle_rate_hz);

struct DriverHealthCounters {
  std::uint64_t exceptions = 0;       // calls that threw (contained)
  std::uint64_t hardware_errors = 0;  // calls that returned hardware_error
  std::uint64_t overruns = 0;         // cycles over the budget
  std::uint64_t max_cycle_ns = 0;     // the slowest read + write so far
};

class DriverHealth {
 public:
  explicit DriverHealth(const DriverBudget& budget) : budget_(budget) {}

  /// One cycle: its read and write statuses, the driver's exception count
  /// so far (ContainedDriver::exceptions().count) and how long read + write
  /// took. The first fault it sees (none while healthy); sticky.
  DriverFault on_cycle(DriverStatus read, DriverStatus write, std::uint64_t exceptions_so_far,
                       std::int64_t driver_ns);
  /// A call outside the cycle (activate) that returned `status`.
  DriverFault on_call(DriverStatus status, std::uint64_t exceptions_so_far);

  DriverFault fault() const { return fault_; }
  const DriverHealthCounters& counters() const { return counters_; }
  const DriverBudget& budget() const { return budget_; }

 private:
  DriverFault judge(DriverStatus status, std::uint64_t exceptions_so_far);

  DriverBudget budget_;
  DriverHealthCounters counters_;
  int consecutive_overruns_ = 0;
  DriverFault fault_ = DriverFault::none;
};

}  // namespace hx
