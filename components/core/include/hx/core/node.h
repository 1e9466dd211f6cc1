// The runtime every hx node shares: logging, the DDS participant, SIGINT /
// SIGTERM handling, loop statistics and ComponentStatus on
// hx/diagnostics/status at 1 Hz (diagnostics QoS).
//
//   hx::NodeOptions options{"tension_solver", 1000.0};
//   hx::CommandLine app{"..."}; hx::add_node_options(app, options);   // hx/core/command_line.h
//   if (const std::optional<int> exit_code = app.parse(argc, argv)) return *exit_code;
//   hx::NodeRuntime node(options);
//   hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
//   while (loop.wait_next(node.stop_flag())) { ... }
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "hx/core/domain.h"
#include "hx/core/histogram.h"
#include "hx/core/loop.h"
#include "hx/core/metrics.h"
#include "hx/core/participant.h"
#include "hx/core/topic_registry.h"

namespace hx {

class CommandLine;  // hx/core/command_line.h

/// Which devices a component serves (NodeOptions::serves): it takes --glove
/// and/or --platform, the instance names its topics are named from.
enum ServesDevice : unsigned { kServesNoDevice = 0, kServesGlove = 1, kServesPlatform = 2 };

struct NodeOptions {
  std::string name;             // component instance, e.g. "tension_solver"
  unsigned serves = kServesNoDevice;  // ServesDevice flags: adds --glove / --platform
  DeviceNames devices;          // the glove and platform it serves (hx/core/topic_registry.h)
  double rate_hz = 0.0;         // target loop rate; 0 for event-driven nodes
  DomainOptions domain;         // where it joins (hx/core/domain.h)
  std::string log_level = "info";
  double duration_s = 0.0;      // stop after this long; 0: until SIGINT/SIGTERM
  /// SCHED_FIFO priority of the node's threads (the main thread's, inherited
  /// by every middleware thread created after it); 0: normal scheduling.
  int priority = 0;
};

/// --name, the domain options (add_domain_options), --log-level, --duration,
/// --priority (and --rate when the node has a fixed rate, --glove /
/// --platform when it serves a device).
void add_node_options(CommandLine& app, NodeOptions& options);
/// After parsing: a component of a device that is not the default one, not
/// given a --name, is named after it ("dexmo_gateway" serving the glove
/// "left": "dexmo_gateway_left"), so that two instances never share a name.
void name_after_device(const CommandLine& app, NodeOptions& options);

/// Runs a node's body and ends the process (hx::exit_process) with its exit
/// code: a configuration error prints "program: file:line: ..." and exits 2,
/// any other error prints "program: message" and exits 1.
[[noreturn]] void run_node_main(const char* program, const std::function<int()>& body);

/// ComponentStatus state values (idl/hx/diagnostics.idl).
enum class NodeState : uint8_t { kStarting = 0, kRunning = 1, kDegraded = 2, kStopping = 3, kFailed = 4 };

class NodeRuntime {
 public:
  /// Throws DdsError / std::invalid_argument with a clear message.
  explicit NodeRuntime(const NodeOptions& options);
  ~NodeRuntime();
  NodeRuntime(const NodeRuntime&) = delete;
  NodeRuntime& operator=(const NodeRuntime&) = delete;

  Participant& participant() { return *participant_; }
  LoopStatistics& loop_statistics() { return loop_statistics_; }
  const std::atomic<bool>& stop_flag() const;
  bool stop_requested() const { return stop_flag().load(std::memory_order_relaxed); }
  int64_t period_ns() const;
  const std::string& name() const { return options_.name; }
  const NodeOptions& options() const { return options_; }

  void set_state(NodeState state) { state_.store(static_cast<uint8_t>(state)); }
  /// Logs the error and reports it as last_error (not for 1 kHz paths).
  void report_error(const std::string& message);
  /// Deadline misses of the node's inputs (hx/core/deadline_watch.h, and DDS
  /// requested-deadline-missed events); pass to Reader.
  std::atomic<uint64_t>* input_deadline_sink() { return &input_deadline_misses_; }
  /// Runs `check(now_ns)` on the status thread every 20 ms until
  /// remove_periodic_check(id): a component's inputs count the deadlines a
  /// silent writer misses (hx/core/deadline_watch.h). Keep it short.
  int add_periodic_check(std::function<void(int64_t)> check);
  void remove_periodic_check(int id);

  /// A histogram published as <name>_p50_us / <name>_p99_us. Create at start-up.
  DurationHistogram& histogram(const std::string& name);
  /// A count of events published under `name` (hx/core/metrics.h). Create at start-up.
  Counter& counter(const std::string& name);
  /// The latest value of a quantity published under `name`. Create at start-up.
  Gauge& gauge(const std::string& name);

 private:
  void status_thread_main();
  void publish_status(uint8_t state);

  NodeOptions options_;
  std::unique_ptr<Participant> participant_;
  LoopStatistics loop_statistics_;
  std::atomic<uint8_t> state_{static_cast<uint8_t>(NodeState::kStarting)};
  std::atomic<uint64_t> input_deadline_misses_{0};

  std::mutex status_mutex_;  // guards the fields below (never taken in loops)
  std::string last_error_;
  std::deque<std::pair<std::string, DurationHistogram>> histograms_;
  MetricSet metrics_;

  struct StatusPublisher;
  std::unique_ptr<StatusPublisher> status_;
  std::mutex checks_mutex_;  // guards checks_ (the status thread runs them holding it)
  std::vector<std::pair<int, std::function<void(int64_t)>>> checks_;
  int next_check_id_ = 1;
  std::thread status_thread_;
  std::atomic<bool> status_thread_stop_{false};
};

}  // namespace hx
