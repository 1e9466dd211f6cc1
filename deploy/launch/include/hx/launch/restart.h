// What the supervisor of `hx launch` does when a node's process ends: the
// node's restart policy, as a pure decision (no processes, no clock), so that
// it is tested on its own (deploy/launch/test/restart_test.cc).
#pragma once

#include <cstdint>
#include <deque>
#include <string>

namespace hx::launch {

enum class RestartMode { never, on_failure, always };

struct RestartPolicy {
  RestartMode mode = RestartMode::on_failure;
  int max_restarts = 5;           ///< give up after this many restarts ...
  double window_s = 60.0;         ///< ... within this many seconds
  double backoff_initial_s = 0.1;  ///< delay before the first restart
  double backoff_max_s = 1.0;      ///< doubling per restart in the window, up to this
};

/// How a process ended.
struct ProcessEnd {
  bool signaled = false;  ///< killed by a signal (a crash, kill -9)
  int code = 0;           ///< exit status, or the signal number when signaled
};

/// A configuration error (exit 2, hx::ConfigError in every hx node) does not
/// heal by restarting: it is never restarted.
constexpr int kConfigErrorExit = 2;
/// A gateway whose driver faulted (hx::kDriverFaultExit, hx/core/driver_health.h):
/// restarted by its policy like any failure, and counted (the next process
/// reports the faults before it as driver_faults: $HX_DRIVER_FAULTS).
constexpr int kDriverFaultExit = 75;

struct RestartDecision {
  bool restart = false;
  double delay_s = 0.0;  ///< wait this long before starting it again
  bool gave_up = false;  ///< it would be restarted, but too often already
  std::string reason;    ///< for the log: why it is (not) restarted
};

/// The restart history of one node and the decision at each end.
class RestartTracker {
 public:
  explicit RestartTracker(RestartPolicy policy) : policy_(policy) {}
  /// The node's process ended at `now_s` (any monotonic seconds).
  RestartDecision on_end(const ProcessEnd& end, double now_s);
  /// Restarts so far (what `hx status` shows).
  int restarts() const { return restarts_; }
  const RestartPolicy& policy() const { return policy_; }

 private:
  RestartPolicy policy_;
  std::deque<double> recent_;  // times of the restarts within the window
  int restarts_ = 0;
};

/// "never", "on-failure" or "always"; throws std::invalid_argument otherwise.
RestartMode parse_restart_mode(const std::string& text);
const char* to_string(RestartMode mode);

/// "exit status 3", "exit status 75 (a driver fault)", "killed by signal 9 (Killed)".
std::string describe(const ProcessEnd& end);

}  // namespace hx::launch
