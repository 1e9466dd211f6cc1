#include "hx/core/node.h"

#include <spdlog/spdlog.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hx/core/command_line.h"

#include "hx/core/clock.h"
#include "hx/core/config.h"
#include "hx/core/logging.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/diagnosticsPubSubTypes.h"

namespace hx {

struct NodeRuntime::StatusPublisher {
  explicit StatusPublisher(Participant& participant, const std::string& source)
      : writer(participant, std::string(topics::kStatus.name), std::string(topics::kStatus.qos_profile), source) {}
  Writer<hx::ComponentStatusPubSubType> writer;
  hx::ComponentStatus sample;
  DurationHistogram::Snapshot jitter_before, jitter_now;
  std::deque<DurationHistogram::Snapshot> histogram_before;
  uint64_t cycles_before = 0;
  int64_t window_start_ns = 0;
  bool overflow_reported = false;
};

// The bound of ComponentStatus.values (idl/hx/diagnostics.idl).
constexpr std::size_t kMaxStatusValues = 32;

void add_node_options(CommandLine& app, NodeOptions& options) {
  // A deployment-wide override of the nodes' default priority (0: normal scheduling everywhere).
  if (const char* priority = std::getenv("HX_PRIORITY"); priority && *priority) options.priority = std::atoi(priority);
  app.add_option("--name", options.name, "Component instance name (in ComponentStatus and sample headers)")
      ->capture_default_str();
  if (options.rate_hz > 0.0)
    app.add_option("--rate", options.rate_hz, "Loop rate in Hz")->capture_default_str()->range(0.1, 20000.0);
  // A deployment (hx launch) passes its domain and profiles through the environment.
  add_domain_options(app.app(), options.domain, "this node's name");
  const auto device_name = [](const std::string& name) { return device_name_error(name); };
  if (options.serves & kServesGlove)
    app.add_option("--glove", options.devices.glove,
                   "The glove this component serves: its topics are hx/glove/NAME/... (docs/architecture.md)")
        ->capture_default_str()
        ->check(device_name, "NAME");
  if (options.serves & kServesPlatform)
    app.add_option("--platform", options.devices.platform,
                   "The string platform this component serves: its topics are hx/cable/NAME/... "
                   "(docs/architecture.md)")
        ->capture_default_str()
        ->check(device_name, "NAME");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error or off")->capture_default_str();
  app.add_option("--duration", options.duration_s, "Stop after this many seconds (0: run until SIGINT/SIGTERM)")
      ->capture_default_str()
      ->non_negative();
  app.add_option("--priority", options.priority,
                 "SCHED_FIFO priority of the node's threads, used when permitted (CAP_SYS_NICE or an rtprio "
                 "limit); 0: normal scheduling")
      ->capture_default_str()
      ->range(0, 98);
}

void name_after_device(const CommandLine& app, NodeOptions& options) {
  if (app.count("--name") > 0) return;
  if ((options.serves & kServesGlove) && options.devices.glove != DeviceNames::kDefaultGlove)
    options.name += "_" + options.devices.glove;
  else if (!(options.serves & kServesGlove) && (options.serves & kServesPlatform) &&
           options.devices.platform != DeviceNames::kDefaultPlatform)
    options.name += "_" + options.devices.platform;
}

namespace {

/// SCHED_FIFO for the calling thread, before any other thread exists: the
/// middleware's threads (where the handlers run) inherit it. Why: a loop
/// closes through four processes on a machine that also compiles, records
/// and serves clients; under normal scheduling each hop's wake-up waits for
/// whatever else holds the core (docs/performance.md, "Scheduling").
void use_realtime_priority(const std::string& name, int priority) {
  if (priority <= 0) return;
  sched_param param{};
  param.sched_priority = priority;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0) {
    spdlog::warn("{}: SCHED_FIFO {} not permitted; normal scheduling (latencies follow the machine's load)", name,
                 priority);
  }
}

/// The shutdown budget. Once a stop is requested, a node that has not
/// exited within kShutdownBudgetS exits anyway (SIGALRM, exit code 3). Why:
/// a node stopped by its supervisor's death (PR_SET_PDEATHSIG) after its
/// network namespace was removed was seen spinning in the middleware's
/// teardown at SCHED_FIFO for 40 minutes, with nobody left to kill it.
constexpr unsigned kShutdownBudgetS = 10;
char g_shutdown_message[160];
std::size_t g_shutdown_message_length = 0;

extern "C" void on_shutdown_overrun(int) {
  // Async-signal-safe: write(2) and _exit(2) only.
  ssize_t ignored = write(STDERR_FILENO, g_shutdown_message, g_shutdown_message_length);
  (void)ignored;
  _exit(3);
}

void arm_shutdown_budget(const std::string& name) {
  std::snprintf(g_shutdown_message, sizeof(g_shutdown_message),
                "%s: shutdown did not finish within %u s of the stop request; exiting (code 3)\n", name.c_str(),
                kShutdownBudgetS);
  g_shutdown_message_length = std::strlen(g_shutdown_message);
  struct sigaction action {};
  action.sa_handler = on_shutdown_overrun;
  sigemptyset(&action.sa_mask);
  sigaction(SIGALRM, &action, nullptr);
  alarm(kShutdownBudgetS);
}

}  // namespace

void run_node_main(const char* program, const std::function<int()>& body) {
  int code = 0;
  try {
    code = body();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    code = 1;
  }
  exit_process(code);
}

NodeRuntime::NodeRuntime(const NodeOptions& options) : options_(options) {
  // Every participant of a secure node (the recorder has two) uses its identity.
  if (std::getenv("HX_SECURITY_DIR")) setenv("HX_SECURITY_IDENTITY", options_.name.c_str(), 0);
  setup_logging(options_.name, options_.log_level);
  install_stop_handler();
  use_realtime_priority(options_.name, options_.priority);
  participant_ = std::make_unique<Participant>(participant_options(options_.domain, options_.name, ParticipantRole::kNode));
  status_ = std::make_unique<StatusPublisher>(*participant_, options_.name);
  status_->window_start_ns = monotonic_ns();
  // Started again by hx launch's supervisor: how often (hx status shows it).
  if (const char* restarts = std::getenv("HX_RESTARTS"); restarts && std::atoi(restarts) > 0)
    counter("restarts").set(static_cast<uint64_t>(std::atoi(restarts)));
  publish_status(static_cast<uint8_t>(NodeState::kStarting));
  status_thread_ = std::thread([this] { status_thread_main(); });
  spdlog::info("{} started on domain {} ({}), pid {}", options_.name, options_.domain.domain_id,
               participant_->options().participant_profile, getpid());
}

NodeRuntime::~NodeRuntime() {
  arm_shutdown_budget(options_.name);  // the middleware's teardown too (again if the status thread did)
  status_thread_stop_.store(true);
  if (status_thread_.joinable()) status_thread_.join();
  publish_status(static_cast<uint8_t>(NodeState::kStopping));
  status_.reset();
  participant_.reset();
  spdlog::info("{} stopped", options_.name);
}

const std::atomic<bool>& NodeRuntime::stop_flag() const { return hx::stop_flag(); }

int64_t NodeRuntime::period_ns() const {
  return options_.rate_hz > 0.0 ? static_cast<int64_t>(1e9 / options_.rate_hz) : 0;
}

void NodeRuntime::report_error(const std::string& message) {
  spdlog::error("{}", message);
  std::lock_guard<std::mutex> lock(status_mutex_);
  last_error_ = message;
}

DurationHistogram& NodeRuntime::histogram(const std::string& name) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  histograms_.emplace_back(std::piecewise_construct, std::forward_as_tuple(name), std::forward_as_tuple());
  status_->histogram_before.emplace_back();
  return histograms_.back().second;
}

Counter& NodeRuntime::counter(const std::string& name) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return metrics_.counter(name);
}

Gauge& NodeRuntime::gauge(const std::string& name) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return metrics_.gauge(name);
}

int NodeRuntime::add_periodic_check(std::function<void(int64_t)> check) {
  std::lock_guard<std::mutex> lock(checks_mutex_);
  checks_.emplace_back(next_check_id_, std::move(check));
  return next_check_id_++;
}

void NodeRuntime::remove_periodic_check(int id) {
  std::lock_guard<std::mutex> lock(checks_mutex_);
  checks_.erase(std::remove_if(checks_.begin(), checks_.end(), [id](const auto& c) { return c.first == id; }),
                checks_.end());
}

void NodeRuntime::status_thread_main() {
  const int64_t start_ns = monotonic_ns();
  int64_t next_ns = start_ns + 1'000'000'000;
  bool shutdown_budget_armed = false;
  while (!status_thread_stop_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const int64_t now = monotonic_ns();
    {
      std::lock_guard<std::mutex> lock(checks_mutex_);
      for (const auto& [id, check] : checks_) check(now);
    }
    if (options_.duration_s > 0.0 && now - start_ns >= static_cast<int64_t>(options_.duration_s * 1e9)) request_stop();
    if (stop_requested() && !shutdown_budget_armed) {
      arm_shutdown_budget(options_.name);
      shutdown_budget_armed = true;
    }
    if (now < next_ns) continue;
    next_ns += 1'000'000'000;
    if (next_ns < now) next_ns = now + 1'000'000'000;
    publish_status(stop_requested() ? static_cast<uint8_t>(NodeState::kStopping) : state_.load());
  }
}

void NodeRuntime::publish_status(uint8_t state) {
  StatusPublisher& s = *status_;
  hx::ComponentStatus& out = s.sample;
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  out.name(options_.name);
  out.host(host);
  out.pid(static_cast<uint32_t>(getpid()));
  out.state(state);
  out.target_rate_hz(options_.rate_hz);

  const int64_t now = monotonic_ns();
  const double window_s = std::max(1e-9, (now - s.window_start_ns) * 1e-9);
  const uint64_t cycles = loop_statistics_.cycles.load();
  loop_statistics_.jitter.snapshot(s.jitter_now);
  out.loop_rate_hz(static_cast<double>(cycles - s.cycles_before) / window_s);
  out.jitter_p50_us(DurationHistogram::percentile_us(s.jitter_now, s.jitter_before, 0.50));
  out.jitter_p99_us(DurationHistogram::percentile_us(s.jitter_now, s.jitter_before, 0.99));
  out.jitter_max_us(s.jitter_now.max_ns * 1e-3);
  out.cycles(cycles);
  out.deadline_misses(loop_statistics_.deadline_misses.load());
  out.input_deadline_misses(input_deadline_misses_.load());
  s.jitter_before = s.jitter_now;
  s.cycles_before = cycles;
  s.window_start_ns = now;

  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    out.last_error(last_error_.substr(0, 255));
    out.values().clear();
    auto add = [&](const std::string& name, double value) {
      if (out.values().size() >= kMaxStatusValues) {
        if (!s.overflow_reported) {  // said once: a figure never silently goes missing
          s.overflow_reported = true;
          spdlog::error("status: more than {} figures; '{}' and those after it are not published", kMaxStatusValues,
                        name);
        }
        return;
      }
      hx::NamedValue v;
      v.name(name.substr(0, 32));
      v.value(value);
      out.values().push_back(v);
    };
    std::size_t i = 0;
    for (auto& [name, histogram] : histograms_) {
      DurationHistogram::Snapshot snap;
      histogram.snapshot(snap);
      add(name + "_p50_us", DurationHistogram::percentile_us(snap, s.histogram_before[i], 0.50));
      add(name + "_p99_us", DurationHistogram::percentile_us(snap, s.histogram_before[i], 0.99));
      s.histogram_before[i] = snap;
      ++i;
    }
    metrics_.for_each(add);
  }
  s.writer.write(out);
}

}  // namespace hx
