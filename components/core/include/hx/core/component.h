// One shape for every hx component: ports declared in the constructor from
// the topic registry, a handler per input, timers and watchdogs, and a main
// of a few lines (conventions.md 4, 9 and 11).
//
//   class Echo : public hx::Component {
//    public:
//     struct Options {};
//     using Config = Options;
//     static void add_options(hx::CommandLine&, Options&) {}
//     static Config configure(const Options& o, hx::NodeOptions&) { return o; }
//     Echo(hx::NodeRuntime& node, const Config&) : Component(node) {
//       input(hx::topics::kCableState, [this](const hx::CableState& s, const hx::Received&) { out_.write(...); });
//     }
//    private:
//     hx::Output<hx::CableCommandPubSubType>& out_ = output(hx::topics::kCableCommand);
//   };
//   int main(int argc, char** argv) { return hx::run_component<Echo>(argc, argv, {"echo", "hx_echo: ..."}); }
//
// Who runs a handler, and when. Only the device gateways own clocks: they
// are periodic (periodic() true), and run_component calls their cycle() at
// the node's rate. Every other component reacts to its inputs: an input's
// handler runs inside the middleware's on_data_available, on the thread that
// delivered the sample, with no hand-off to another thread (measured here:
// one hand-off less per hop; docs/performance.md, "Waking for an input").
// Handlers must therefore be bounded and non-blocking: no allocation, no
// logging on the fast path, no lock but their strand.
//
// Strands. Samples of different inputs arrive on different middleware
// threads. A strand serialises the handlers, timers and device cycle that
// share state: one of them runs at a time, holding the strand's mutex (held
// by nothing else, and only for a handler's bounded work). A component has
// one strand by default; one with independent loops (the scene service's
// glove and platform halves) gives each its own, so that a slow curve query
// never delays a 1 kHz haptic answer.
//
// Timers and watchdogs run on the component's timer thread (1 ns timer
// slack, absolute CLOCK_MONOTONIC deadlines) under their strand. A watchdog
// is fed by the input it guards (an atomic store, no wake-up) and fires once
// per silence longer than its timeout: the component then publishes its
// safe output. Its timeouts are counted and published as <name>_timeouts.
//
// Ports and roles. Every input() and output() is recorded (ports()), with
// hx/diagnostics/status, which every component writes. run_component checks
// them against the security role of the program (ComponentProgram::role,
// hx::security::roles() in topics.cc) once the component is constructed,
// before it is set running: a port the role does not grant ends the process
// (exit 1), naming it, at every start of every node, so that a component and
// its grants cannot drift apart unnoticed (else only a secure lab fails).
// `--list-ports` prints the ports and exits after constructing the
// component (tests/ports_test.cc checks the reverse: that a role grants no
// port its component never declares).
//
// Shutdown. run_component calls shutdown() before the component is
// destroyed: from then on no handler, timer or cycle runs, so a handler
// never sees a half-destroyed component. A component must not read a topic
// it writes (a local delivery would re-enter its strand).
#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <type_traits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/command_line.h"
#include "hx/core/config.h"
#include "hx/core/loop.h"
#include "hx/core/node.h"
#include "hx/core/safe_type.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"

namespace hx {

/// When a sample reached the component (CLOCK_MONOTONIC, taken first thing
/// in on_data_available), and which sample of another writer it answers
/// (set by Writer::write_answering; unknown for a writer that names none).
struct Received {
  int64_t receive_ns = 0;
  eprosima::fastrtps::rtps::SampleIdentity sample = eprosima::fastrtps::rtps::SampleIdentity::unknown();  // its own
  eprosima::fastrtps::rtps::SampleIdentity answers = eprosima::fastrtps::rtps::SampleIdentity::unknown();
};

/// Whether a sample answers one of `writer`'s (or names none: a replay, a
/// third-party client).
template <class PubSubType>
bool answers_writer(const Received& received, const Writer<PubSubType>& writer) {
  return received.answers == eprosima::fastrtps::rtps::SampleIdentity::unknown() ||
         received.answers.writer_guid() == writer.guid();
}

/// What a one-writer input does about a second writer (InputOptions::one_writer).
struct WriterPolicy {
  /// The writer an input follows may hand over to another after this long
  /// without a sample (a component restarted by its supervisor): five of
  /// the topic's deadline periods, within [kMinTakeoverNs, kTakeoverNs]
  /// (control_fast's 2 ms deadline: 20 ms; no deadline: 250 ms).
  static constexpr int64_t kTakeoverNs = 250'000'000;
  static constexpr int64_t kMinTakeoverNs = 20'000'000;
  /// deadline_ns: the input's (input_deadline_ns, or its QoS's); 0: none.
  static int64_t takeover_ns(int64_t deadline_ns) {
    if (deadline_ns <= 0) return kTakeoverNs;
    return std::min(kTakeoverNs, std::max(kMinTakeoverNs, 5 * deadline_ns));
  }
  /// The deadline a reader's QoS asks DDS for (0: none).
  static int64_t dds_deadline_ns(const eprosima::fastdds::dds::DataReaderQos& qos) {
    const auto& period = qos.deadline().period;
    if (period == eprosima::fastrtps::c_TimeInfinite) return 0;
    return static_cast<int64_t>(period.seconds) * 1'000'000'000 + period.nanosec;
  }
};

/// Serialises the handlers, timers and cycle that share a component's state.
class Strand {
 public:
  std::mutex& mutex() { return mutex_; }

 private:
  std::mutex mutex_;
};

class Component;

/// A one-shot deadline on the component's timer thread.
class Timer {
 public:
  /// Fires at `deadline_ns` (CLOCK_MONOTONIC) unless re-armed or cancelled
  /// before. Call from a handler or cycle of the timer's strand.
  void arm(int64_t deadline_ns);
  void cancel();
  bool armed() const { return deadline_ns_.load(std::memory_order_relaxed) != kNever; }

 private:
  friend class Component;
  friend class ComponentTimers;
  static constexpr int64_t kNever = INT64_MAX;
  Timer(Component& owner, Strand& strand, std::function<void(int64_t)> on_expiry)
      : owner_(owner), strand_(strand), on_expiry_(std::move(on_expiry)) {}
  Component& owner_;
  Strand& strand_;
  std::function<void(int64_t)> on_expiry_;
  std::atomic<int64_t> deadline_ns_{kNever};
};

/// Covers an input that stops: fed by each sample, fires once per silence
/// longer than the timeout, counted.
class Watchdog {
 public:
  /// An input arrived at `now_ns` (an atomic store; re-arms after an expiry).
  void feed(int64_t now_ns);
  bool expired() const { return expired_.load(std::memory_order_relaxed); }
  uint64_t timeouts() const { return timeouts_.value(); }
  int64_t timeout_ns() const { return timeout_ns_; }

 private:
  friend class Component;
  friend class ComponentTimers;
  Watchdog(Component& owner, Strand& strand, int64_t timeout_ns, std::function<void(int64_t)> on_timeout,
           Counter& timeouts)
      : owner_(owner), strand_(strand), timeout_ns_(timeout_ns), on_timeout_(std::move(on_timeout)), timeouts_(timeouts) {}
  Component& owner_;
  Strand& strand_;
  int64_t timeout_ns_;
  std::function<void(int64_t)> on_timeout_;
  Counter& timeouts_;  // published as <name>_timeouts
  std::atomic<int64_t> last_feed_ns_{0};  // 0: never fed (not armed)
  std::atomic<bool> expired_{false};
  bool armed_ = false;  // fed at least once (touched by feeders only: one strand)
};

/// How an input delivers its samples.
struct InputOptions {
  std::optional<eprosima::fastdds::dds::DataReaderQos> qos;  // default: the topic's profile
  Strand* strand = nullptr;      // default: the component's strand
  bool newest_only = false;      // one call with the newest of the samples waiting (a pose, a table)
  bool counts_as_cycle = false;  // each call is a cycle of the component (hx status: loop rate)
  /// A data port, not an event port: no handler runs on arrival (no wake-up
  /// at all); the component reads the newest sample when it needs it
  /// (Input::take_newest), e.g. a 1 kHz pose read by a 30 Hz loop.
  bool passive = false;
  /// A device topic of other devices than the component's own (the scene
  /// service serves every glove): default, NodeOptions::devices.
  const DeviceNames* devices = nullptr;
  /// Only one writer's samples are taken (default: for a device's topics,
  /// which have one writer each). A second writer sending while the first
  /// does is an error: named in the log and hx status (last_error), its
  /// samples dropped and counted (second_writer_samples). The first may hand
  /// over after WriterPolicy::takeover_ns of silence (a restarted writer).
  std::optional<bool> one_writer;
};

/// What an input tells its component of a second writer (one_writer inputs).
struct WriterWatch {
  std::function<void(const std::string&)> report;  // NodeRuntime::report_error
  Counter* dropped = nullptr;                       // second_writer_samples
};

class InputBase {
 public:
  virtual ~InputBase() = default;
  virtual void close() = 0;
  virtual int matched_writers() const = 0;
  /// A silent writer's deadline misses up to `now_ns` (the status thread, every 20 ms).
  virtual void check_deadline(int64_t now_ns) = 0;
};

/// A reader whose samples call a handler inside on_data_available.
template <class PubSubType>
class Input final : public InputBase, public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Data = typename PubSubType::type;
  using Handler = std::function<void(const Data&, const Received&)>;

  Input(Participant& participant, const std::string& topic, std::string_view qos_profile, Handler handler,
        const InputOptions& options, Strand& strand, const std::atomic<bool>& open, LoopStatistics& statistics,
        std::atomic<uint64_t>* deadline_sink, WriterWatch watch = {})
      : participant_(participant),
        topic_(topic),
        watch_(std::move(watch)),
        handler_(std::move(handler)),
        strand_(strand),
        open_(open),
        newest_only_(options.newest_only),
        passive_(options.passive),
        cycles_(options.counts_as_cycle ? &statistics.cycles : nullptr),
        deadline_sink_(deadline_sink),
        // A profile's deadline is hx's to watch; one in explicit QoS is DDS's.
        deadline_watch_(options.qos ? 0 : input_deadline_ns(qos_profile)) {
    namespace dds = eprosima::fastdds::dds;
    const std::string& name = topic_;
    dds::Topic& t = participant.topic(name, dds::TypeSupport(new SafeType<PubSubType>()));  // a bad sample is dropped
    const dds::DataReaderQos qos = options.qos ? *options.qos : participant.reader_qos(std::string(qos_profile));
    // A passive port listens for matches and deadlines only: data never wakes it.
    dds::StatusMask mask = dds::StatusMask::all();
    if (passive_) mask >> dds::StatusMask::data_available() >> dds::StatusMask::data_on_readers();
    takeover_ns_ = WriterPolicy::takeover_ns(options.qos ? WriterPolicy::dds_deadline_ns(qos) : deadline_watch_.deadline_ns());
    reader_ = participant.subscriber().create_datareader(&t, qos, this, mask);
    if (!reader_) throw DdsError("cannot create a reader on '" + name + "'");
  }
  ~Input() override { close(); }
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  void close() override {
    if (!reader_) return;
    reader_->set_listener(nullptr);
    {
      std::lock_guard<std::mutex> wait_for_a_running_handler(strand_.mutex());
    }
    participant_.subscriber().delete_datareader(reader_);
    reader_ = nullptr;
  }
  int matched_writers() const override { return matched_.load(std::memory_order_relaxed); }
  /// Passive ports: takes every waiting sample into `out`, keeping the
  /// newest; false when none was waiting. Call from the port's strand.
  bool take_newest(Data& out) {
    bool any = false;
    eprosima::fastdds::dds::SampleInfo info;
    const int64_t now_ns = monotonic_ns();
    while (reader_ && reader_->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !from_followed_writer(info, now_ns)) continue;
      received_.fetch_add(1, std::memory_order_relaxed);
      out = scratch_;
      any = true;
    }
    if (any) note_sample(monotonic_ns());
    return any;
  }
  uint64_t received() const { return received_.load(std::memory_order_relaxed); }
  uint64_t deadline_missed() const { return deadline_missed_.load(std::memory_order_relaxed); }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Received received{monotonic_ns()};
    note_sample(received.receive_ns);
    std::lock_guard<std::mutex> lock(strand_.mutex());
    if (!open_.load(std::memory_order_acquire)) return;
    eprosima::fastdds::dds::SampleInfo info;
    bool have = false;
    while (reader->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !from_followed_writer(info, received.receive_ns)) continue;
      received_.fetch_add(1, std::memory_order_relaxed);
      received.sample = info.sample_identity;
      received.answers = info.related_sample_identity;
      if (newest_only_) {
        have = true;
        continue;
      }
      call(received);
    }
    if (have) call(received);
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    count_missed(1);
    report_silence(monotonic_ns());
  }
  void check_deadline(int64_t now_ns) override {
    if (const uint64_t missed = deadline_watch_.check(now_ns)) count_missed(missed);
    if (deadline_watch_.watching()) report_silence(now_ns);
  }

  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count, std::memory_order_relaxed);
  }

 private:
  static constexpr int64_t kSilenceReportNs = 250'000'000;
  void note_sample(int64_t now_ns) {
    if (const uint64_t missed = deadline_watch_.sample(now_ns)) count_missed(missed);
    const int64_t last = last_sample_ns_.exchange(now_ns, std::memory_order_relaxed);
    if (silent_.exchange(false))
      spdlog::info("{}: samples again after {:.0f} ms of silence", topic_, 1e-6 * static_cast<double>(now_ns - last));
  }
  void count_missed(uint64_t missed) {
    deadline_missed_.fetch_add(missed, std::memory_order_relaxed);
    if (deadline_sink_) deadline_sink_->fetch_add(missed, std::memory_order_relaxed);
  }
  /// A writer that has sent before and is now silent for longer than a
  /// stall of this host (a partition, a peer that died): said once.
  void report_silence(int64_t now_ns) {
    const int64_t last = last_sample_ns_.load(std::memory_order_relaxed);
    const int64_t silent_ns = now_ns - last;
    if (last > 0 && silent_ns > kSilenceReportNs && !silent_.exchange(true))
      spdlog::warn("{}: no sample for {:.0f} ms (peer silent: link cut, or the writer stopped)", topic_,
                   1e-6 * static_cast<double>(silent_ns));
  }
  /// One-writer inputs: whether `info`'s writer is the one followed (the
  /// first to send, or one taking over after its silence). Under the strand.
  bool from_followed_writer(const eprosima::fastdds::dds::SampleInfo& info, int64_t now_ns) {
    if (!one_writer_) return true;
    if (following_ && info.publication_handle == followed_) {  // the 1 kHz path: no allocation
      followed_last_ns_ = now_ns;
      return true;
    }
    if (!following_ || now_ns - followed_last_ns_ > takeover_ns_) {
      if (following_)
        spdlog::info("{}: now taking the samples of {} (the writer followed was silent for {:.0f} ms)", topic_,
                     source_of(scratch_), 1e-6 * static_cast<double>(now_ns - followed_last_ns_));
      following_ = true;
      followed_ = info.publication_handle;
      followed_last_ns_ = now_ns;
      followed_source_ = source_of(scratch_);
      return true;
    }
    if (watch_.dropped) watch_.dropped->increment();
    if (!second_writer_reported_) {
      second_writer_reported_ = true;
      const std::string source = source_of(scratch_);
      if (watch_.report)
        watch_.report(topic_ + " has a second writer, " + source + ", beside " + followed_source_ +
                      ": its samples are dropped (counted in second_writer_samples). " +
                      (source == followed_source_
                           ? "Both under one name: two components started with one --name and device, or one "
                             "restarted while its previous writer still sends"
                           : "Two devices or components with one instance name? Give each its own --glove / "
                             "--platform"));
    }
    return false;
  }
  static std::string source_of(const Data& sample) {
    if constexpr (detail::has_header<Data>::value) return "'" + sample.header().source().to_string() + "'";
    return "another writer";
  }

  void call(const Received& received) {
    if (cycles_) cycles_->fetch_add(1, std::memory_order_relaxed);
    handler_(scratch_, received);
  }

  Participant& participant_;
  const std::string topic_;
  const WriterWatch watch_;
  const bool one_writer_ = static_cast<bool>(watch_.report);
  int64_t takeover_ns_ = WriterPolicy::kTakeoverNs;
  bool following_ = false;  // the fields below: under the strand
  eprosima::fastdds::dds::InstanceHandle_t followed_;
  int64_t followed_last_ns_ = 0;
  std::string followed_source_;
  bool second_writer_reported_ = false;
  Handler handler_;
  Strand& strand_;
  const std::atomic<bool>& open_;
  const bool newest_only_;
  const bool passive_;
  std::atomic<uint64_t>* cycles_;
  std::atomic<uint64_t>* deadline_sink_;
  DeadlineWatch deadline_watch_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Data scratch_;
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> deadline_missed_{0};
  std::atomic<int32_t> matched_{0};
  std::atomic<int64_t> last_sample_ns_{0};
  std::atomic<bool> silent_{false};
};

/// An output: the typed writer of hx/core/topic_io.h (stamps seq, time, source).
template <class PubSubType>
using Output = Writer<PubSubType>;

/// A port a component declared: its topic, and whether it writes or reads it.
struct DeclaredPort {
  std::string topic;
  bool writes = false;
};

class ComponentTimers;

class Component {
 public:
  explicit Component(NodeRuntime& node);
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  /// From here on no handler, timer or cycle runs (idempotent).
  void shutdown();

  /// Device gateways: true, and cycle() runs at the node's rate.
  virtual bool periodic() const { return false; }
  /// One device cycle (periodic components), on the main thread.
  virtual void cycle(int64_t /*now_ns*/) {}
  /// After shutdown(), before destruction: a device goes to its safe output.
  virtual void deactivate() {}
  /// The process's exit status after deactivate(): non-zero for a component
  /// that stopped itself on a fault (a gateway's faulted driver:
  /// hx::kDriverFaultExit, hx/core/driver_health.h).
  virtual int exit_code() const { return 0; }

  NodeRuntime& node() { return node_; }
  const std::string& name() const { return node_.name(); }
  Strand& default_strand() { return strand_; }
  /// Every port declared so far, in order (hx/diagnostics/status first).
  const std::vector<DeclaredPort>& ports() const { return ports_; }

 protected:
  /// A reader of `topic`: a device topic is that of the component's devices
  /// (NodeOptions::devices), or of options.devices.
  template <class PubSubType>
  Input<PubSubType>& input(const TopicSpec<PubSubType>& topic, typename Input<PubSubType>::Handler handler,
                           const InputOptions& options = {}) {
    const std::string name = topic.of(options.devices ? *options.devices : devices());
    WriterWatch watch;
    if (options.one_writer.value_or(topic.per_device())) watch = writer_watch();
    auto port = std::make_unique<Input<PubSubType>>(node_.participant(), name, topic.qos_profile, std::move(handler),
                                                    options, options.strand ? *options.strand : strand_, open_,
                                                    node_.loop_statistics(), node_.input_deadline_sink(), watch);
    Input<PubSubType>& ref = *port;
    {
      std::lock_guard<std::mutex> lock(inputs_mutex_);  // the status thread checks them
      inputs_.push_back(std::move(port));
    }
    ports_.push_back({name, false});
    return ref;
  }
  /// A writer of `topic`: a device topic is that of the component's devices,
  /// or of `devices`.
  template <class PubSubType>
  Output<PubSubType>& output(const TopicSpec<PubSubType>& topic, const DeviceNames* devices = nullptr) {
    const std::string name = topic.of(devices ? *devices : this->devices());
    outputs_.push_back(std::make_shared<Output<PubSubType>>(node_.participant(), name, std::string(topic.qos_profile),
                                                            node_.name()));
    ports_.push_back({name, true});
    return *std::static_pointer_cast<Output<PubSubType>>(outputs_.back());
  }
  /// The devices the component serves (--glove, --platform).
  const DeviceNames& devices() const { return node_.options().devices; }
  /// What a one-writer input reports a second writer to.
  WriterWatch writer_watch();
  /// A timer whose expiry runs `on_expiry(now_ns)` under `strand` (default: the component's).
  Timer& timer(std::function<void(int64_t)> on_expiry, Strand* strand = nullptr);
  /// A watchdog published as <name>_timeouts; `on_timeout(now_ns)` runs under `strand`.
  Watchdog& watchdog(const std::string& name, int64_t timeout_ns, std::function<void(int64_t)> on_timeout,
                     Strand* strand = nullptr);
  /// Another strand, for a loop independent of the others.
  Strand& add_strand();
  /// Runs `f` holding `strand` (a device cycle taking what its inputs left).
  template <class F>
  void with(Strand& strand, F&& f) {
    std::lock_guard<std::mutex> lock(strand.mutex());
    f();
  }

 private:
  friend class Timer;
  friend class Watchdog;
  friend class ComponentTimers;

  NodeRuntime& node_;
  Strand strand_;
  std::deque<Strand> strands_;
  std::atomic<bool> open_{true};
  std::mutex inputs_mutex_;  // guards inputs_ against the deadline check (NodeRuntime's status thread)
  std::vector<std::unique_ptr<InputBase>> inputs_;
  int deadline_check_ = 0;  // NodeRuntime::add_periodic_check
  std::vector<std::shared_ptr<void>> outputs_;
  std::vector<DeclaredPort> ports_;
  std::unique_ptr<ComponentTimers> timers_;
  Counter* second_writer_samples_ = nullptr;  // created with the first one-writer input
};

/// What run_component needs to know of a component's program.
struct ComponentProgram {
  ComponentProgram(std::string name_, std::string description_, double rate_hz_ = 0.0, int priority_ = 0,
                   std::string role_ = "", unsigned serves_ = kServesNoDevice)
      : name(std::move(name_)),
        description(std::move(description_)),
        rate_hz(rate_hz_),
        priority(priority_),
        role(std::move(role_)),
        serves(serves_) {}
  std::string name;          // default instance name, e.g. "tension_solver"
  std::string description;   // the --help text
  double rate_hz = 0.0;      // periodic components: the default cycle rate
  /// Default SCHED_FIFO priority (--priority): the control loops' components
  /// run above everything else on the machine when permitted. 0: normal.
  int priority = 0;
  /// The security role whose grants its ports must be (hx::security::roles());
  /// empty: the role named as the program (a stand-in names the role it stands in for).
  std::string role;
  /// The devices it serves (ServesDevice flags): --glove / --platform name
  /// them, and its device topics are theirs.
  unsigned serves = kServesNoDevice;
};

/// The declared ports that `role` does not grant, one line each ("writes
/// hx/x/y"). Throws std::invalid_argument for an unknown role.
std::vector<std::string> ungranted_ports(const std::string& role, const std::vector<DeclaredPort>& ports);
/// Throws std::logic_error naming every declared port `role` does not grant
/// (a component and its role written apart: components/core/src/topics.cc).
void check_ports_granted(const std::string& role, const std::vector<DeclaredPort>& ports);
/// `--list-ports`: "role NAME", then "writes TOPIC" / "reads TOPIC" per port, on stdout.
void print_ports(const std::string& role, const std::vector<DeclaredPort>& ports);

/// Default priorities: devices above the components that answer them.
inline constexpr int kDevicePriority = 30;
inline constexpr int kControlPriority = 20;

/// A component with a mode that needs no DDS (hx_world --replay) provides
///   static std::optional<int> run_offline(const Options&, const Config&);
/// an exit code from it ends the process before the node runtime starts.
template <class C, class = void>
struct HasOfflineMode : std::false_type {};
template <class C>
struct HasOfflineMode<C, std::void_t<decltype(C::run_offline(std::declval<const typename C::Options&>(),
                                                             std::declval<const typename C::Config&>()))>>
    : std::true_type {};

/// The main of a component process. C provides:
///   struct Options;                                    its command-line options
///   static void add_options(CommandLine&, Options&);    (hx/core/command_line.h)
///   using Config = ...;                                what it runs with
///   static Config configure(const Options&, NodeOptions&);   files read, validated (may set the rate)
///   C(NodeRuntime&, Config&);
/// configure() runs before DDS starts, so that a bad file exits at once with
/// a message naming file:line. Then: the node runtime, the component, its
/// cycle at the node's rate (periodic components) or a wait for SIGINT /
/// SIGTERM / --duration, shutdown(), deactivate().
template <class C>
int run_component(int argc, char** argv, const ComponentProgram& program) {
  CommandLine app{program.description};
  NodeOptions node_options;
  node_options.name = program.name;
  node_options.rate_hz = program.rate_hz;
  node_options.priority = program.priority;
  node_options.serves = program.serves;
  add_node_options(app, node_options);
  typename C::Options options;
  C::add_options(app, options);
  bool list_ports = false;
  app.add_flag("--list-ports", list_ports,
               "Print the topics this component writes and reads (after reading its configuration), then exit");
  if (const std::optional<int> exit_code = app.parse(argc, argv)) return *exit_code;
  name_after_device(app, node_options);
  const std::string role = program.role.empty() ? program.name : program.role;
  const std::string program_name = "hx_" + program.name;
  run_node_main(program_name.c_str(), [&]() -> int {
    typename C::Config config = C::configure(options, node_options);
    if constexpr (HasOfflineMode<C>::value) {
      if (const std::optional<int> code = C::run_offline(options, config)) return *code;
    }
    NodeRuntime node(node_options);
    C component(node, config);
    check_ports_granted(role, component.ports());
    if (list_ports) {
      print_ports(role, component.ports());
      component.shutdown();
      component.deactivate();
      return 0;
    }
    node.set_state(NodeState::kRunning);
    if (component.periodic()) {
      FixedRateLoop loop(node.period_ns(), node.loop_statistics());
      while (loop.wait_next(node.stop_flag())) component.cycle(monotonic_ns());
    } else {
      while (!node.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    component.shutdown();
    component.deactivate();
    return component.exit_code();
  });
}

}  // namespace hx
