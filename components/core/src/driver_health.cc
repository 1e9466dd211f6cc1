#include "hx/core/driver_health.h"

namespace hx {


const char* to_string(DriverFault fault) {
  switch (fault) {
    case DriverFault::none: return "none";
    case DriverFault::exception: return "exception";
    case DriverFault::hardware_error: return "hardware_error";
    case DriverFault::overrun: return "overrun";
  }
  return "unknown";
}

DriverBudget load_driver_budget(const ConfigNode* section, double cycle_rate_hz) {
  DriverBudget budget;
  budget.cycle_ns = static_cast<std::int64_t>(0.5e9 / cycle_rate_hz);
  if (!section) return budget;
  section->expect_only_keys({"cycle_us", "overruns_to_fault"});
  budget.cycle_given = section->has("cycle_us");
  if (budget.cycle_given)
    budget.cycle_ns = static_cast<std::int64_t>(section->get_in_range<double>("cycle_us", 1.0, 1e7) * 1e3);
  budget.overruns_to_fault = section->get_in_range_or<int>("overruns_to_fault", 1, 100000, budget.overruns_to_fault);
  return budget;
}

DriverFault DriverHealth::judge(DriverStatus status, std::uint64_t exceptions_so_far) {
  if (exceptions_so_far > counters_.exceptions) {
    counters_.exceptions = exceptions_so_far;
    return DriverFault::exception;
  }
  if (status == DriverStatus::hardware_error) {
    ++counters_.hardware_errors;
    return DriverFault::hardware_error;
  }
  return DriverFault::none;
}

DriverFault DriverHealth::on_cycle(DriverStatus read, DriverStatus write, std::uint64_t exceptions_so_far,
                                   std::int64_t driver_ns) {
  const std::uint64_t elapsed = driver_ns > 0 ? static_cast<std::uint64_t>(driver_ns) : 0;
  if (elapsed > counters_.max_cycle_ns) counters_.max_cycle_ns = elapsed;
  DriverFault fault = judge(read == DriverStatus::hardware_error ? read : write, exceptions_so_far);
  if (driver_ns > budget_.cycle_ns) {
    ++counters_.overruns;
    if (++consecutive_overruns_ >= budget_.overruns_to_fault && fault == DriverFault::none) fault = DriverFault::overrun;
  } else {
    consecutive_overruns_ = 0;
  }
  if (fault_ == DriverFault::none) fault_ = fault;
  return fault_;
}

DriverFault DriverHealth::on_call(DriverStatus status, std::uint64_t exceptions_so_far) {
  const DriverFault fault = judge(status, exceptions_so_far);
  if (fault_ == DriverFault::none) fault_ = fault;
  return fault_;
}

}  // namespace hx
