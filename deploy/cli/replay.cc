// hx replay FILE: republishes a recording. One raw writer per recorded writer
// (channel), under the original type name and offered QoS (channel metadata),
// with the original spacing in time: message k is sent at the absolute
// deadline start + (log_time_k - log_time_first) / rate (clock_nanosleep, then
// a busy-wait of the last --spin-us). Payloads are sent byte for byte as
// recorded. A progress line goes to stderr; --timing-report writes the
// send-time error figures (actual send time - deadline) as JSON.
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <cstdio>
#include <deque>
#include <functional>
#include <optional>
#include <fstream>
#include <limits>
#include <sstream>
#include <iostream>
#include <map>
#include <set>
#include <memory>
#include <thread>
#include <vector>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/loop.h"
#include "hx/core/raw.h"
#include "hx/core/security.h"
#include "hx/core/stop.h"
#include "hx/core/topics.h"
#include "hx/cdr_decoder.h"
#include "hx/idl_text.h"
#include "hx/recorder/compare.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/recording.h"
#include "hx/recorder/replay.h"

namespace hx::cli {

namespace {

namespace dds = eprosima::fastdds::dds;
using recorder::McapReader;
using recorder::MessageView;

struct ReplayOptions {
  DomainOptions domain;
  std::string file;
  double rate = 1.0;
  bool loop = false;
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  double start_s = 0.0;
  double end_s = -1.0;  // < 0: to the end
  bool no_keys = false;
  int wait_readers = 1;
  double wait_timeout_s = 2.0;
  double spin_us = 300.0;
  int priority = 10;
  bool priority_explicit = false;  // --priority given: a refusal is a warning
  std::string timing_report;
  bool quiet = false;
  // Replay into a component under test (docs/recording.md).
  std::string inputs_of;
  std::vector<std::string> compare;
  std::vector<std::string> tolerances;
  bool lockstep = false;
  double answer_timeout_s = 1.0;
  double warmup_s = 0.0;
  bool from_first_answer = false;
  std::string compare_report;
};

// In --lockstep, an input that answers one of the component's outputs (the
// environment's wrench request answers the solver's effector estimate, by
// effector_seq). The recorded command for state k names the request it was
// solved for (wrench_seq) and whether that request answered state k's own
// estimate (wrench_fresh):
//   - fresh: after state k, once the solver under test has published its
//     estimate for k, that request is sent with effector_seq set to the
//     estimate's seq, so the solver takes it as the answer, as it did;
//   - stale: the request (and no newer one) is sent after state k, and the
//     solver answers when its budget expires, for the newest request, as it
//     did. The solver under test runs with a budget longer than any hop
//     (--wrench-budget-us 100000) and --wrench-timeout-ms 10000, so that
//     neither a slow machine nor a paused replay changes what it solves for.
// The lookup service's hits are guided the same way (always fresh).
struct GuidedInput {
  std::string node;
  std::string topic;        // the input held back: hx/cable/wrench_request
  std::string guide_topic;  // the compared output that names it: hx/cable/command
  std::string guide_field;  // by its header.seq: wrench_seq
  std::string fresh_field;  // whether it answered the trigger's own ack: wrench_fresh
  std::string ack_topic;    // the output it answers: hx/cable/effector
  // Sets the echo of the ack in a serialized sample of `topic`.
  bool (*set_echo)(std::vector<uint8_t>& bytes, uint64_t ack_seq);
  std::string key_field = "header.seq";  // what guide_field names in a sample of `topic`
};

template <class PubSubType, class Message, class Setter>
bool rewrite_sample(std::vector<uint8_t>& bytes, Setter set) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t in(static_cast<uint32_t>(bytes.size()));
  std::memcpy(in.data, bytes.data(), bytes.size());
  in.length = static_cast<uint32_t>(bytes.size());
  Message message;
  if (!type.deserialize(&in, &message)) return false;
  set(message);
  eprosima::fastrtps::rtps::SerializedPayload_t out(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &out)) return false;
  bytes.assign(out.data, out.data + out.length);
  return true;
}

const std::vector<GuidedInput>& guided_inputs() {
  static const std::vector<GuidedInput> all = {
      {"tension_solver", "hx/cable/wrench_request", "hx/cable/command", "wrench_seq", "wrench_fresh",
       "hx/cable/effector", [](std::vector<uint8_t>& bytes, uint64_t ack_seq) {
         return rewrite_sample<hx::WrenchRequestPubSubType, hx::WrenchRequest>(
             bytes, [&](hx::WrenchRequest& w) { w.effector_seq(ack_seq); });
       }},
      // The lookup service: the scene's hits answer its frames (frame_seq);
      // the recorded command names the frame whose hits it used (frame_seq).
      // The lookup under test runs with --every-state (the recording chose the
      // states that placed frames) and --answer-timeout-ms 250.
      {"lookup_service", "hx/scene/curve_hits", "hx/glove/command", "frame_seq", "", "hx/lookup/frames",
       [](std::vector<uint8_t>& bytes, uint64_t ack_seq) {
         return rewrite_sample<hx::CurveHitsPubSubType, hx::CurveHits>(bytes,
                                                                       [&](hx::CurveHits& h) { h.frame_seq(ack_seq); });
       },
       "frame_seq"}};
  return all;
}

std::string node_role_name(std::string node) {
  if (node.rfind("hx_", 0) == 0) node = node.substr(3);
  return node;
}

uint64_t header_seq(const std::vector<uint8_t>& bytes) {
  uint64_t seq = 0;
  return recorder::read_header_seq(bytes.data(), bytes.size(), seq) ? seq : 0;
}

// The component under test's outputs, matched to the recorded ones.
struct ComponentReplay {
  std::shared_ptr<const IdlTypes> types;
  std::vector<std::unique_ptr<recorder::OutputComparison>> comparisons;
  std::vector<std::unique_ptr<RawReader>> readers;  // by comparison
  Wakeup wakeup;
  std::string trigger;  // the input the outputs echo
  const GuidedInput* guided = nullptr;
  recorder::OutputComparison* guide = nullptr;
  recorder::OutputComparison* ack = nullptr;
  std::deque<std::pair<uint64_t, recorder::PrefetchedMessage>> held;  // guided input samples by header.seq
  std::deque<recorder::PrefetchedMessage> lookahead;  // read past while looking for a held sample
  recorder::PrefetchedMessage current;
  std::string guided_type;  // the DDS type of the guided input
  /// The key the guide names in a held sample (its header.seq, or e.g. CurveHits.frame_seq).
  uint64_t held_key(const std::vector<uint8_t>& bytes) const {
    if (guided->key_field == "header.seq") return header_seq(bytes);
    try {
      const Value v = types->decode(recorder::schema_name_of(guided_type), bytes);
      const Value* key = v.find(guided->key_field);
      return key ? key->unsigned_integer : 0;
    } catch (const std::exception&) {
      return 0;
    }
  }
  uint64_t triggers_sent = 0, triggers_unanswered = 0, triggers_skipped = 0, guided_sent = 0, guided_answers = 0,
           guided_missing = 0, leading_unanswered = 0;
  bool answering = false;  // a trigger with a recorded answer was sent

  /// Takes every output that arrived and compares it.
  void drain() {
    RawSample sample;
    eprosima::fastdds::dds::SampleInfo info;
    for (std::size_t i = 0; i < readers.size(); ++i)
      while (readers[i]->take_next(sample, info))
        if (info.valid_data) comparisons[i]->add_replayed(sample.bytes.data(), sample.bytes.size());
  }
  /// Waits until every compared topic that recorded an answer to trigger `seq`
  /// has the component's answer (or, when none recorded one, 2 ms of quiet).
  bool wait_for_answers(uint64_t seq, double timeout_s) {
    bool expected = false;
    for (const auto& c : comparisons) expected = expected || c->has_recorded(seq);
    const int64_t end = monotonic_ns() + (expected ? static_cast<int64_t>(timeout_s * 1e9) : 2'000'000);
    for (;;) {
      drain();
      bool all = true;
      for (const auto& c : comparisons) all = all && (!c->has_recorded(seq) || c->has_replayed(seq));
      if (expected && all) return true;
      if (monotonic_ns() >= end || stop_flag().load()) return !expected;
      wakeup.wait_for(std::chrono::milliseconds(1));
    }
  }
};

std::string number_text(double v) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.3g", v);
  return text;
}

std::string exact_text(double v) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

// The comparison's figures, as text (stderr) and as JSON (--compare-report).
void report_comparison(const ComponentReplay& r, const ReplayOptions& o, std::ostream& json) {
  json << "{\"inputs_of\":\"" << o.inputs_of << "\",\"lockstep\":" << (o.lockstep ? "true" : "false")
       << ",\"triggers_sent\":" << r.triggers_sent << ",\"triggers_unanswered\":" << r.triggers_unanswered
       << ",\"triggers_skipped\":" << r.triggers_skipped << ",\"triggers_before_first_answer\":" << r.leading_unanswered
       << ",\"topics\":[";
  bool first_topic = true;
  for (const auto& c : r.comparisons) {
    std::fprintf(stderr,
                 "hx replay: compare %s (by %s): %llu recorded (not compared: %llu in the warm-up, %llu whose input "
                 "the file lacks), %llu matched, %llu past tolerance, %llu unanswered, %llu without a recorded "
                 "counterpart\n",
                 c->topic().c_str(), c->echo_field().c_str(), static_cast<unsigned long long>(c->recorded()),
                 static_cast<unsigned long long>(c->warmup()), static_cast<unsigned long long>(c->input_missing()),
                 static_cast<unsigned long long>(c->matched()), static_cast<unsigned long long>(c->mismatched()),
                 static_cast<unsigned long long>(c->unanswered()), static_cast<unsigned long long>(c->unrecorded()));
    if (c->recorded_repeats() || c->replayed_repeats())
      std::fprintf(stderr,
                   "  answered twice: %llu recorded, %llu replayed (each input's last answer compared: a lookup's "
                   "safe command for a frame whose hits came late is followed by the command from them)\n",
                   static_cast<unsigned long long>(c->recorded_repeats()),
                   static_cast<unsigned long long>(c->replayed_repeats()));
    std::vector<const recorder::FieldDifference*> worst;
    for (const auto& [path, d] : c->worst()) worst.push_back(&d);
    std::stable_sort(worst.begin(), worst.end(), [](auto* a, auto* b) { return a->difference > b->difference; });
    std::string line;
    for (std::size_t i = 0; i < worst.size() && i < 6; ++i)
      line += (i ? ", " : "") + worst[i]->path + " " + number_text(worst[i]->difference) + " (tolerance " +
              number_text(worst[i]->tolerance) + ")";
    if (!worst.empty() && worst.front()->difference == 0.0)
      std::fprintf(stderr, "  worst differences: none (%zu fields compared, every one equal)\n", worst.size());
    else if (!line.empty())
      std::fprintf(stderr, "  worst differences: %s\n", line.c_str());
    if (const uint64_t u = c->first_unanswered())
      std::fprintf(stderr, "  first unanswered: the output for input seq %llu\n", static_cast<unsigned long long>(u));
    if (const auto& m = c->first_mismatch())
      std::fprintf(stderr, "  first mismatch: the output for input seq %llu: %s recorded %s, replayed %s (difference %s, tolerance %s)\n",
                   static_cast<unsigned long long>(m->echo), m->path.c_str(), m->recorded.c_str(), m->replayed.c_str(),
                   number_text(m->difference).c_str(), number_text(m->tolerance).c_str());
    json << (first_topic ? "" : ",") << "{\"topic\":\"" << c->topic() << "\",\"echo_field\":\"" << c->echo_field()
         << "\",\"recorded\":" << c->recorded() << ",\"warmup\":" << c->warmup()
         << ",\"input_missing\":" << c->input_missing() << ",\"matched\":" << c->matched()
         << ",\"mismatched\":" << c->mismatched() << ",\"unanswered\":" << c->unanswered()
         << ",\"unrecorded\":" << c->unrecorded() << ",\"undecodable\":" << c->undecodable()
         << ",\"recorded_repeats\":" << c->recorded_repeats() << ",\"replayed_repeats\":" << c->replayed_repeats()
         << ",\"first_unanswered\":" << c->first_unanswered() << ",\"worst\":{";
    bool first = true;
    for (const auto& [path, d] : c->worst()) {
      json << (first ? "" : ",") << "\"" << path << "\":"
           << (std::isfinite(d.difference) ? exact_text(d.difference) : std::string("1e308"));
      first = false;
    }
    json << "}";
    if (const auto& m = c->first_mismatch())
      json << ",\"first_mismatch\":{\"input_seq\":" << m->echo << ",\"field\":\"" << m->path
           << "\",\"recorded\":\"" << m->recorded << "\",\"replayed\":\"" << m->replayed << "\"}";
    json << "}";
    first_topic = false;
  }
  json << "]}\n";
}

dds::LivelinessQosPolicyKind liveliness_kind(const std::string& name) {
  if (name == "manual_by_participant") return dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
  if (name == "manual_by_topic") return dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  return dds::AUTOMATIC_LIVELINESS_QOS;
}

RawWriterQos offered_qos(const recorder::WriterDescription& w) {
  RawWriterQos q;
  q.reliable = w.reliable;
  q.transient_local = w.transient_local;
  // Discovery does not announce the history depth: keep last 1 for best effort
  // (as the control profiles), 4 for transient local (late joiners get a few,
  // as the diagnostics profile), 64 for reliable volatile so that a fast
  // replay never overwrites a sample before it is acknowledged.
  q.history_depth = !w.reliable ? 1 : (w.transient_local ? 4 : 64);
  q.deadline_ns = w.deadline_ns;
  q.liveliness = liveliness_kind(w.liveliness);
  q.liveliness_lease_ns = w.liveliness_lease_ns;
  q.exclusive_ownership = w.exclusive_ownership;
  q.ownership_strength = w.ownership_strength;
  return q;
}

struct ChannelWriter {
  std::string topic;
  std::unique_ptr<RawWriter> writer;
  uint64_t sent = 0;
};

// Pause, step, rate, seek and quit, as asked by keys or hx/replay/control;
// the sending thread consults it before each message.
struct Player {
  explicit Player(double initial_rate) : rate(initial_rate) {}
  recorder::ReplayRequests requests;
  double rate;
  bool paused = false;
  uint64_t step_messages = 0;  // paused: messages still to send at once
  uint64_t step_until_ns = 0;  // paused: send at once while the log time is below this (0: none)
  double period_s = 0.001;     // the fastest replayed topic's period (a "period" step)
  std::atomic<uint64_t> position_ns{0};  // log time of the last message sent
  std::atomic<double> shown_rate{1.0};
  std::atomic<bool> shown_paused{false};
  // The last request (ticket) taken and acted on: hx/replay/state is sent once it is.
  std::atomic<uint64_t> handled{0};
  uint64_t taken = 0;
  void mark_handled() { handled.store(taken, std::memory_order_release); }

  struct Decision {
    bool quit = false;
    std::optional<uint64_t> seek_ns;  // from the first message of the recording
    bool rebase = false;              // the schedule restarts at this message, now
    bool stepping = false;            // send at once (paused, stepping)
  };

  /// Before the message logged at `log_time_ns`: acts on the requests and,
  /// while paused, waits (publishing where it is with `publish`).
  Decision before(uint64_t log_time_ns, const std::function<void()>& publish) {
    Decision d;
    const bool was_paused = paused;
    for (;;) {
      if (requests.pending())
        for (const recorder::ReplayRequest& r : requests.take()) {
          apply(r, log_time_ns, d);
          taken = std::max(taken, r.ticket);
        }
      shown_rate.store(rate);
      shown_paused.store(paused);
      if (d.quit || d.seek_ns || stop_flag().load()) return d;
      if (!paused) break;
      if (step_messages > 0 || (step_until_ns != 0 && log_time_ns < step_until_ns)) {
        d.stepping = true;
        return d;
      }
      step_until_ns = 0;
      mark_handled();
      publish();
      requests.wait_for(100'000'000);
    }
    d.rebase = d.rebase || was_paused;
    return d;
  }
  void after_send(uint64_t log_time_ns) {
    position_ns.store(log_time_ns);
    if (step_messages > 0) --step_messages;
  }

 private:
  void apply(const recorder::ReplayRequest& r, uint64_t log_time_ns, Decision& d) {
    using K = recorder::ReplayRequest::Kind;
    switch (r.kind) {
      case K::kPause: paused = true; break;
      case K::kResume: paused = false; step_messages = 0; step_until_ns = 0; break;
      case K::kToggle: paused = !paused; break;
      case K::kStepMessage:
        paused = true;
        step_messages += r.value >= 1.0 ? static_cast<uint64_t>(r.value) : 1;
        break;
      case K::kStepPeriod:
        paused = true;
        step_until_ns = log_time_ns + static_cast<uint64_t>((r.value > 0 ? r.value : period_s) * 1e9);
        break;
      case K::kSeek: d.seek_ns = static_cast<uint64_t>(std::max(0.0, r.value) * 1e9); break;
      case K::kRate:
        if (r.value >= 0.001 && r.value <= 1000.0 && std::isfinite(r.value)) {
          rate = r.value;
          d.rebase = true;
        } else {
          std::fprintf(stderr, "hx replay: rate %g ignored (0.001 to 1000)\n", r.value);
        }
        break;
      case K::kQuit: d.quit = true; break;
    }
  }
};

// hx/replay/control in, hx/replay/state out (10 Hz), on a thread of its own.
// A control stamped before this replay started is ignored: the topic is
// transient local, so a late joiner would otherwise get old ones.
class ControlChannel {
 public:
  ControlChannel(Participant& participant, Player& player, uint64_t first_ns, uint64_t end_ns)
      : player_(player),
        first_ns_(first_ns),
        duration_s_((end_ns - first_ns) * 1e-9),
        started_realtime_ns_(realtime_ns()),
        control_in_(participant, std::string(topics::kReplayControl.name), std::string(topics::kReplayControl.qos_profile),
                    &wakeup_),
        state_out_(participant, std::string(topics::kReplayState.name), std::string(topics::kReplayState.qos_profile),
                   "hx_replay") {
    thread_ = std::thread([this] { run(); });
  }
  ~ControlChannel() {
    done_.store(true);
    wakeup_.notify();
    thread_.join();
    if (player_.handled.load() >= posted_) acted_stamp_ns_ = posted_stamp_ns_;  // e.g. quit
    publish();  // the last position
    state_out_.dds().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500'000'000));
  }
  /// Where the replay is (sending thread; atomics only).
  void update(uint64_t log_time_ns, uint64_t sent, uint32_t pass) {
    position_ns_.store(log_time_ns, std::memory_order_relaxed);
    sent_.store(sent, std::memory_order_relaxed);
    pass_.store(pass, std::memory_order_relaxed);
  }

 private:
  void run() {
    using K = recorder::ReplayRequest::Kind;
    int64_t next_state = monotonic_ns();
    hx::ReplayControl c;
    while (!done_.load()) {
      wakeup_.wait_for(std::chrono::milliseconds(20));
      while (control_in_.take_next(c)) {
        if (c.header().stamp_ns() < started_realtime_ns_) continue;
        static const K kinds[] = {K::kPause, K::kResume, K::kToggle, K::kStepMessage,
                                  K::kStepPeriod, K::kSeek, K::kRate, K::kQuit};
        if (c.command() < sizeof(kinds) / sizeof(kinds[0])) {
          posted_ = player_.requests.post({kinds[c.command()], c.value()});
          posted_stamp_ns_ = c.header().stamp_ns();
        }
      }
      // Where it is as soon as the replay has acted on what came in (then every 100 ms).
      const bool acted = posted_ > announced_ && player_.handled.load(std::memory_order_acquire) >= posted_;
      if (acted) {
        announced_ = posted_;
        acted_stamp_ns_ = posted_stamp_ns_;
      }
      if (acted || monotonic_ns() >= next_state) {
        publish();
        next_state = monotonic_ns() + 100'000'000;
      }
    }
  }
  void publish() {
    hx::ReplayState st;
    const uint64_t at = position_ns_.load(std::memory_order_relaxed);
    st.position_s(at > first_ns_ ? (at - first_ns_) * 1e-9 : 0.0);
    st.duration_s(duration_s_);
    st.rate(player_.shown_rate.load());
    st.paused(player_.shown_paused.load());
    st.sent(sent_.load(std::memory_order_relaxed));
    st.pass(pass_.load(std::memory_order_relaxed));
    st.control_stamp_ns(acted_stamp_ns_);
    state_out_.write(st);
  }

  Player& player_;
  const uint64_t first_ns_;
  const double duration_s_;
  const int64_t started_realtime_ns_;
  Wakeup wakeup_;
  Reader<hx::ReplayControlPubSubType> control_in_;
  Writer<hx::ReplayStatePubSubType> state_out_;
  std::atomic<uint64_t> position_ns_{0}, sent_{0};
  std::atomic<uint32_t> pass_{0};
  uint64_t posted_ = 0, announced_ = 0;  // tickets
  int64_t posted_stamp_ns_ = 0, acted_stamp_ns_ = 0;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// The keys of recorder::replay_keys_help() on a terminal (raw mode, restored
// at the end); nothing when `fd` is not a terminal.
class KeyReader {
 public:
  KeyReader(Player& player, int fd, uint64_t first_ns) : first_ns_(first_ns), player_(player), fd_(fd) {
    if (fd_ < 0 || !isatty(fd_) || tcgetattr(fd_, &saved_) != 0) {
      fd_ = -1;
      return;
    }
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(fd_, TCSANOW, &raw);
    thread_ = std::thread([this] { run(); });
  }
  ~KeyReader() {
    if (fd_ < 0) return;
    done_.store(true);
    thread_.join();
    tcsetattr(fd_, TCSANOW, &saved_);
  }
  bool active() const { return fd_ >= 0; }

 private:
  void run() {
    while (!done_.load() && !stop_flag().load()) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char key = 0;
      if (read(fd_, &key, 1) != 1) continue;
      const uint64_t at = player_.position_ns.load();
      if (auto r = recorder::request_for_key(key, at > first_ns_ ? (at - first_ns_) * 1e-9 : 0.0, player_.shown_rate.load()))
        player_.requests.post(*r);
    }
  }

  const uint64_t first_ns_;  // for seeks relative to the position
  Player& player_;
  int fd_;
  termios saved_{};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

int run_replay(const ReplayOptions& o) {
  McapReader reader = McapReader::openFile(o.file);
  for (const auto& d : reader.diagnostics()) std::cerr << "hx replay: " << o.file << ": " << d.toString() << "\n";
  const recorder::McapSummary summary = reader.summary();

  // --inputs-of NODE: what the node's role reads (components/core/src/topics.cc).
  std::vector<std::string> selection = o.topics;
  if (!o.inputs_of.empty()) {
    const security::Role* role = security::find_role(node_role_name(o.inputs_of));
    if (!role || role->subscribes.empty() || role->name == "recorder" || role->name == "observer") {
      std::string known;
      for (const security::Role& r : security::roles())
        if (!r.subscribes.empty() && r.name != "recorder" && r.name != "observer" && r.name != "probe")
          known += (known.empty() ? "" : ", ") + r.name;
      std::cerr << "hx replay: --inputs-of '" << o.inputs_of << "': not a component that reads topics (known: " << known
                << ")\n";
      return 2;
    }
    selection = role->subscribes;
  }
  if (o.lockstep && o.compare.empty()) {
    std::cerr << "hx replay: --lockstep needs --compare TOPICS: the outputs that answer each input\n";
    return 2;
  }
  if (o.from_first_answer && !o.lockstep) {
    std::cerr << "hx replay: --from-first-answer needs --lockstep (it skips inputs by their recorded answers)\n";
    return 2;
  }
  if (!o.compare.empty() && o.loop) {
    std::cerr << "hx replay: --compare and --loop: a comparison is one pass\n";
    return 2;
  }
  std::vector<std::string> exclude = o.exclude;
  exclude.insert(exclude.end(), o.compare.begin(), o.compare.end());  // outputs are never replayed
  exclude.push_back("hx/replay/*");  // a recorded replay's controls would drive this one
  for (const std::string& c : o.compare)
    if (recorder::topic_selected(c, o.topics) && !o.topics.empty()) {
      std::cerr << "hx replay: " << c << " is both replayed (--topics) and compared (--compare)\n";
      return 2;
    }

  // The channels to replay and the time span they cover.
  std::vector<recorder::WriterDescription> selected(summary.channels.size() + 1);
  std::vector<bool> replay_channel(65536, false);
  uint64_t first_ns = UINT64_MAX, last_ns = 0, total_messages = 0;
  std::size_t channel_count = 0;
  for (const recorder::ChannelSummary& c : summary.channels) {
    if (!recorder::topic_selected(c.topic, selection) ||
        (!exclude.empty() && recorder::topic_selected(c.topic, exclude)))
      continue;
    const recorder::Channel* channel = reader.channel(c.channel_id);
    if (!channel) continue;
    if (c.message_encoding != "cdr") {
      std::cerr << "hx replay: skipping " << c.topic << ": message encoding '" << c.message_encoding << "' is not cdr\n";
      continue;
    }
    recorder::WriterDescription w;
    try {
      w = recorder::writer_from_channel(c.topic, channel->metadata);
    } catch (const std::invalid_argument& e) {
      if (c.schema_name.empty()) {
        std::cerr << "hx replay: skipping " << c.topic << ": " << e.what() << " and no schema names the type\n";
        continue;
      }
      // Not written by hx_recorder: the type from the schema, default QoS.
      std::cerr << "hx replay: " << e.what() << "; replaying " << c.topic << " as " << c.schema_name
                << " with best-effort volatile QoS\n";
      w.topic = c.topic;
      w.type = c.schema_name;
    }
    if (c.channel_id >= selected.size()) selected.resize(c.channel_id + 1);
    selected[c.channel_id] = w;
    replay_channel[c.channel_id] = true;
    ++channel_count;
    if (c.message_count > 0) {
      first_ns = std::min(first_ns, c.first_log_time_ns);
      last_ns = std::max(last_ns, c.last_log_time_ns);
      total_messages += c.message_count;
    }
  }
  if (channel_count == 0 || total_messages == 0) {
    std::cerr << "hx replay: nothing to replay in " << o.file << (selection.empty() ? "" : " for the selected topics")
              << "\n";
    return 1;
  }
  const uint64_t start_log_ns = first_ns + static_cast<uint64_t>(o.start_s * 1e9);
  if (start_log_ns > last_ns) {
    std::cerr << "hx replay: --start " << o.start_s << " s is past the end of the recording ("
              << (last_ns - first_ns) * 1e-9 << " s)\n";
    return 1;
  }
  if (o.end_s >= 0 && o.end_s < o.start_s) {
    std::cerr << "hx replay: --end " << o.end_s << " s is before --start " << o.start_s << " s\n";
    return 2;
  }
  const uint64_t end_log_ns =
      o.end_s >= 0 ? std::min(last_ns, first_ns + static_cast<uint64_t>(o.end_s * 1e9)) : last_ns;

  // --compare: the recorded outputs, by the input seq they echo.
  std::unique_ptr<ComponentReplay> component;
  if (!o.compare.empty()) {
    component = std::make_unique<ComponentReplay>();
    component->types = std::make_shared<const IdlTypes>(IdlTypes::parse(all_idl()));
    std::vector<recorder::ToleranceRule> rules;
    try {
      for (const std::string& t : o.tolerances) rules.push_back(recorder::parse_tolerance_rule(t));
    } catch (const std::invalid_argument& e) {
      std::cerr << "hx replay: --tolerance " << e.what() << "\n";
      return 2;
    }
    std::map<std::string, recorder::OutputComparison*> by_topic;
    for (const std::string& topic : o.compare) {
      std::string type;
      for (const recorder::ChannelSummary& c : summary.channels)
        if (c.topic == topic && !c.schema_name.empty()) type = c.schema_name;
      if (type.empty()) {
        std::cerr << "hx replay: --compare " << topic << ": not in " << o.file << " (or recorded without a schema)\n";
        return 2;
      }
      try {
        component->comparisons.push_back(
            std::make_unique<recorder::OutputComparison>(*component->types, topic, type, rules));
      } catch (const std::invalid_argument& e) {
        std::cerr << "hx replay: --compare " << e.what() << "\n";
        return 2;
      }
      by_topic[topic] = component->comparisons.back().get();
      const std::string trigger = recorder::output_contract(type)->echoed_topic;
      if (!component->trigger.empty() && trigger != component->trigger) {
        std::cerr << "hx replay: --compare " << topic << " answers " << trigger << ", the others "
                  << component->trigger << ": compare the outputs of one input at a time\n";
        return 2;
      }
      component->trigger = trigger;
    }
    std::set<uint64_t> triggers;  // the inputs the recording holds
    reader.readMessages(recorder::ReadOrder::kLogTime, [&](const MessageView& m) {
      auto it = by_topic.find(m.channel->topic);
      if (it != by_topic.end()) it->second->add_recorded(m.data, m.size);
      uint64_t seq = 0;
      if (m.channel->topic == component->trigger && recorder::read_header_seq(m.data, m.size, seq)) triggers.insert(seq);
      return true;
    });
    for (const auto& c : component->comparisons) c->exclude_unless_input_in(triggers);
    bool trigger_replayed = false;
    for (std::size_t id = 0; id < selected.size(); ++id)
      trigger_replayed = trigger_replayed || (replay_channel[id] && selected[id].topic == component->trigger);
    if (o.lockstep && !trigger_replayed) {
      std::cerr << "hx replay: --lockstep: the compared outputs answer " << component->trigger
                << ", which is not replayed (select it with --topics or --inputs-of)\n";
      return 2;
    }
    for (const GuidedInput& g : guided_inputs())
      if (o.lockstep && g.node == node_role_name(o.inputs_of) && by_topic.count(g.guide_topic)) {
        if (!by_topic.count(g.ack_topic)) {
          std::cerr << "hx replay: --lockstep into " << g.node << ": compare " << g.ack_topic << " too (" << g.topic
                    << " answers it)\n";
          return 2;
        }
        component->guided = &g;
        component->guide = by_topic[g.guide_topic];
        component->ack = by_topic[g.ack_topic];
        for (const recorder::ChannelSummary& ch : summary.channels)
          if (ch.topic == g.topic && !ch.schema_name.empty()) component->guided_type = ch.schema_name;
      }
  }

  // A secure lab: the identity's role must grant every replayed topic, or
  // its writers would be refused one by one (or, with another lab's
  // permissions, never matched). Said before anything is sent.
  std::vector<std::string> replayed;
  for (std::size_t id = 0; id < selected.size(); ++id)
    if (replay_channel[id]) replayed.push_back(selected[id].topic);
  if (const std::string why = security::refusal(security::identity_for("hx_replay", true), replayed, true);
      !why.empty()) {
    std::cerr << "hx replay: " << why << ". Replay with an identity whose role grants them: hx security add DIR "
                 "replay --role replay, then --identity replay (every topic but the device commands; those only "
                 "with the solver's or the lookup's identity), or leave them out with --exclude\n";
    return 2;
  }
  Participant participant(o.domain.participant("hx_replay"));
  std::vector<ChannelWriter> writers(selected.size());
  std::map<std::string, int> topics;
  for (std::size_t id = 0; id < selected.size(); ++id) {
    if (!replay_channel[id]) continue;
    const recorder::WriterDescription& w = selected[id];
    writers[id].topic = w.topic;
    try {
      writers[id].writer = std::make_unique<RawWriter>(participant, w.topic, w.type, offered_qos(w));
    } catch (const DdsError& e) {
      const char* dir = std::getenv("HX_SECURITY_DIR");
      std::cerr << "hx replay: " << e.what()
                << (dir && *dir ? "; in a secure lab: are the permissions of identity '" +
                                      security::identity_for("hx_replay", true) + "' in " + dir +
                                      " signed by this lab and do they grant it? (hx security add --replace)"
                                : std::string())
                << "\n";
      return 2;
    }
    ++topics[w.topic];
  }

  // The readers go before the participant does.
  struct ReadersFirst {
    ComponentReplay* c;
    ~ReadersFirst() {
      if (c) c->readers.clear();
    }
  } readers_first{component.get()};
  if (component) {
    for (const auto& c : component->comparisons) {
      std::string type;
      for (const recorder::ChannelSummary& ch : summary.channels)
        if (ch.topic == c->topic()) type = ch.schema_name;
      // Best effort matches every writer; keep-all: nothing is lost between drains.
      component->readers.push_back(
          std::make_unique<RawReader>(participant, c->topic(), type, false, false, &component->wakeup));
    }
  }

  // Let the readers of the domain match first.
  const int64_t wait_end = monotonic_ns() + static_cast<int64_t>(o.wait_timeout_s * 1e9);
  auto all_matched = [&] {
    for (const ChannelWriter& w : writers)
      if (w.writer && w.writer->matched_readers() < o.wait_readers) return false;
    return true;
  };
  while (o.wait_readers > 0 && !all_matched() && monotonic_ns() < wait_end && !stop_flag().load())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // The readers' side of the match may lag the writers' side (a best-effort
  // reader drops samples of a writer it has not matched yet): let it settle.
  if (o.wait_readers > 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  if (o.wait_readers > 0 && !all_matched() && !o.quiet) {
    std::cerr << "hx replay: after " << o.wait_timeout_s << " s, fewer than " << o.wait_readers
              << " readers on:";
    for (const ChannelWriter& w : writers)
      if (w.writer && w.writer->matched_readers() < o.wait_readers) std::cerr << " " << w.topic;
    std::cerr << " (replaying anyway)\n";
  }

  const double span_s = (end_log_ns - start_log_ns) * 1e-9;  // of the recording
  const int64_t spin_ns = static_cast<int64_t>(o.spin_us * 1e3);
  const bool tty = isatty(2);
  // The sending thread only (the middleware's and the reader's threads stay
  // normal): under normal scheduling a middleware thread waking on the same
  // core preempted the busy-wait for ~0.8 ms every 512 ms.
  if (o.priority > 0) {
    sched_param param{};
    param.sched_priority = o.priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0) {
      if (o.priority_explicit || !o.quiet)
        std::cerr << "hx replay: " << (o.priority_explicit ? "cannot use" : "no") << " SCHED_FIFO priority "
                  << o.priority << " (needs CAP_SYS_NICE or an rtprio limit); normal scheduling, timing may suffer\n";
    }
  }
  // Without this a normal-priority sleep may end up to 50 us late, and the
  // late wake-ups beyond the spin window made the p99 of the timing error.
  if (!hx::use_precise_timers() && !o.quiet)
    std::cerr << "hx replay: cannot lower the timer slack (" << std::strerror(errno) << ")\n";
  recorder::TimingErrors errors;
  errors.reserve(static_cast<std::size_t>(total_messages));
  recorder::TimingErrors write_times;  // how long each write() took
  write_times.reserve(static_cast<std::size_t>(total_messages));
  RawSample sample;
  sample.bytes.reserve(64 * 1024);
  uint64_t sent = 0, failed = 0;
  uint32_t pass = 0;
  const int64_t replay_start = monotonic_ns();
  // Controls: keys on a terminal, hx/replay/control from a viewer or a script.
  Player player(o.rate);
  ControlChannel controls(participant, player, first_ns, end_log_ns);
  double fastest_s = 0.0;  // a "period" step: the fastest replayed topic's period
  for (const recorder::ChannelSummary& c : summary.channels)
    if (c.channel_id < replay_channel.size() && replay_channel[c.channel_id] && c.message_count > 1 &&
        c.last_log_time_ns > c.first_log_time_ns) {
      const double interval = (c.last_log_time_ns - c.first_log_time_ns) * 1e-9 / static_cast<double>(c.message_count - 1);
      fastest_s = fastest_s == 0.0 ? interval : std::min(fastest_s, interval);
    }
  if (fastest_s > 0.0) player.period_s = fastest_s;
  KeyReader keys(player, o.no_keys || o.quiet ? -1 : 0, first_ns);
  if (keys.active()) std::fprintf(stderr, "hx replay: %s\n", recorder::replay_keys_help());
  uint64_t pass_start_ns = start_log_ns;
  bool seeking = false;
  for (;;) {
    if (!seeking) ++pass;
    seeking = false;
    // Read ahead as much as fits (up to 1 M messages, 256 MiB): a recording
    // that fits is in memory before the first send, and a larger one is
    // refilled in batches, so reading rarely runs next to the sends.
    const std::size_t capacity =
        static_cast<std::size_t>(std::clamp<uint64_t>(total_messages + 1, 4096, uint64_t{1} << 20));
    recorder::MessagePrefetcher prefetcher(
        reader,
        [&](const MessageView& m) {
          return replay_channel[m.channel->id] && m.log_time_ns >= pass_start_ns && m.log_time_ns <= end_log_ns;
        },
        capacity);
    prefetcher.wait_until_filled();
    recorder::ReplaySchedule schedule(pass_start_ns, monotonic_ns() + 1'000'000, player.rate);
    int64_t next_progress = monotonic_ns() + 1'000'000'000;
    auto send = [&](const recorder::PrefetchedMessage& message) {
      sample.bytes.assign(message.bytes.begin(), message.bytes.end());
      if (writers[message.channel_id].writer->write(sample)) {
        ++writers[message.channel_id].sent;
        ++sent;
      } else {
        ++failed;
      }
      player.after_send(message.log_time_ns);
      controls.update(message.log_time_ns, sent, pass);
      player.mark_handled();
    };
    // A message put back (a control came while waiting for it) and, in
    // lockstep, the messages read past while looking for a held sample come first.
    std::optional<recorder::PrefetchedMessage> again;
    recorder::PrefetchedMessage again_current;
    auto next_message = [&]() -> const recorder::PrefetchedMessage* {
      if (again) {
        again_current = std::move(*again);
        again.reset();
        return &again_current;
      }
      if (component && !component->lookahead.empty()) {
        component->current = std::move(component->lookahead.front());
        component->lookahead.pop_front();
        return &component->current;
      }
      return prefetcher.next();
    };
    while (const recorder::PrefetchedMessage* m = next_message()) {
      if (stop_flag().load()) break;
      int64_t now = 0;
      const uint64_t log_time_ns = m->log_time_ns;  // m is invalid once more is read (lockstep)
      // Pause, step, rate and seek: before the message is sent.
      const Player::Decision decision =
          player.before(log_time_ns, [&] { controls.update(player.position_ns.load(), sent, pass); });
      if (decision.quit) {
        player.mark_handled();
        stop_flag().store(true);
        break;
      }
      if (decision.seek_ns) {
        if (component) {
          std::fprintf(stderr, "hx replay: seeking is not available with --compare (each input once); ignored\n");
        } else {
          pass_start_ns = std::clamp(first_ns + *decision.seek_ns, start_log_ns, end_log_ns);
          player.position_ns.store(pass_start_ns);
          controls.update(pass_start_ns, sent, pass);
          seeking = true;
          break;
        }
      }
      if (decision.rebase) schedule.rebase(log_time_ns, monotonic_ns(), player.rate);
      if (component && o.lockstep) {
        // As fast as the component answers: each trigger after the answers to the previous one.
        now = monotonic_ns();
        ComponentReplay& c = *component;
        const std::string& topic = writers[m->channel_id].topic;
        if (c.guided && topic == c.guided->topic) {
          c.held.emplace_back(c.held_key(m->bytes), *m);
          continue;
        }
        if (topic != c.trigger) {
          send(*m);
          continue;
        }
        const uint64_t seq = header_seq(m->bytes);
        if (log_time_ns < start_log_ns + static_cast<uint64_t>(o.warmup_s * 1e9))
          for (const auto& comparison : c.comparisons) comparison->exclude(seq);
        // The request the recorded answer names (0: none recorded, or free space).
        const double named = c.guided ? c.guide->recorded_field(seq, c.guided->guide_field).value_or(0.0) : 0.0;
        const bool fresh = named > 0 && (c.guided->fresh_field.empty() ||
                                         c.guide->recorded_field(seq, c.guided->fresh_field).value_or(0.0) != 0.0);
        // Requests that are not the answer to this state go with no echo, so
        // that the component takes none of them for the answer to the state
        // it waits on (the original did not: they came late or were stale).
        auto send_held_up_to = [&](double last) {
          while (!c.held.empty() && static_cast<double>(c.held.front().first) <= last) {
            c.guided->set_echo(c.held.front().second.bytes, 0);
            send(c.held.front().second);
            ++c.guided_sent;
            c.held.pop_front();
          }
        };
        // A trigger the recording shows no answer to, after the first answered
        // one, never reached the original (lost on the way, or replaced while
        // it was busy): sending it would give the component a history the
        // original did not have.
        bool answered = false;
        for (const auto& comparison : c.comparisons) answered = answered || comparison->has_recorded(seq);
        if (answered) c.answering = true;
        if (!answered && c.answering) {
          ++c.triggers_skipped;
          continue;
        }
        // Before the first answered one they are sent: the original may have
        // received them without answering (no pose yet, say). With
        // --from-first-answer they are not: the original joined late.
        if (!answered && !c.answering) {
          ++c.leading_unanswered;
          if (o.from_first_answer) continue;
        }
        const recorder::PrefetchedMessage trigger = *m;  // m is invalid once more is read
        if (named > 0) {
          // The request it was solved for may be logged after it: read ahead to it.
          while ((c.held.empty() || static_cast<double>(c.held.back().first) < named)) {
            const recorder::PrefetchedMessage* ahead = prefetcher.next();
            if (!ahead) break;
            if (writers[ahead->channel_id].topic == c.guided->topic)
              c.held.emplace_back(c.held_key(ahead->bytes), *ahead);
            else
              c.lookahead.push_back(*ahead);
          }
        }
        if (named > 0) {
          // Older requests the original had before this state (e.g. the first
          // ones, which make the environment live): before it, given 2 ms to land.
          const uint64_t before = c.guided_sent;
          send_held_up_to(named - 1);
          if (c.guided_sent > before) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        send(trigger);
        ++c.triggers_sent;
        // Stale: the solver waits out its budget and takes the newest request there is.
        if (named > 0 && !fresh) send_held_up_to(named);
        if (fresh) {
          // Wait for the ack, then send the request as its answer.
          const int64_t end = monotonic_ns() + static_cast<int64_t>(o.answer_timeout_s * 1e9);
          while (!c.ack->has_replayed(seq) && monotonic_ns() < end && !stop_flag().load()) {
            c.drain();
            if (!c.ack->has_replayed(seq)) c.wakeup.wait_for(std::chrono::milliseconds(1));
          }
          while (!c.held.empty() && static_cast<double>(c.held.front().first) < named) c.held.pop_front();
          if (!c.held.empty() && static_cast<double>(c.held.front().first) == named && c.ack->has_replayed(seq)) {
            recorder::PrefetchedMessage answer = std::move(c.held.front().second);
            c.held.pop_front();
            if (c.guided->set_echo(answer.bytes, c.ack->replayed_header_seq(seq))) {
              send(answer);
              ++c.guided_answers;
            } else {
              ++c.guided_missing;
            }
          } else {
            ++c.guided_missing;
          }
        }
        if (!c.wait_for_answers(seq, o.answer_timeout_s)) ++c.triggers_unanswered;
      } else if (decision.stepping) {
        now = monotonic_ns();  // a step sends at once
        send(*m);
      } else {
        const int64_t due = schedule.deadline_ns(m->log_time_ns);
        // A long gap is slept in slices, so that a control is acted on within 20 ms.
        bool replan = false;
        while (due - monotonic_ns() > spin_ns + 20'000'000 && !stop_flag().load()) {
          if (player.requests.wait_for(20'000'000)) {
            replan = true;
            break;
          }
        }
        if (replan || stop_flag().load()) {
          again = *m;  // act on it before this message
          continue;
        }
        now = recorder::wait_until(due, spin_ns);
        if (now < due) break;  // interrupted (Ctrl-C)
        errors.add(now - due);
        if (component && log_time_ns < start_log_ns + static_cast<uint64_t>(o.warmup_s * 1e9) &&
            writers[m->channel_id].topic == component->trigger)
          for (const auto& comparison : component->comparisons) comparison->exclude(header_seq(m->bytes));
        send(*m);
        write_times.add(monotonic_ns() - now);
        if (component) component->drain();
      }
      if (!o.quiet && now >= next_progress) {
        next_progress = now + 1'000'000'000;
        const double at_s = (log_time_ns - first_ns) * 1e-9;
        std::fprintf(stderr, "%sreplay%s: %.1f / %.1f s (%3.0f%%), %llu messages, rate %g%s%s", tty ? "\r" : "",
                     o.loop ? (" pass " + std::to_string(pass)).c_str() : "", at_s, span_s,
                     span_s > 0 ? 100.0 * (log_time_ns - start_log_ns) * 1e-9 / span_s : 100.0,
                     static_cast<unsigned long long>(sent), player.rate, player.paused ? ", paused" : "",
                     tty ? "   " : "\n");
        std::fflush(stderr);
      }
    }
    if (seeking && !stop_flag().load()) continue;
    if (!o.loop || stop_flag().load()) break;
    pass_start_ns = start_log_ns;
  }
  const double elapsed_s = (monotonic_ns() - replay_start) * 1e-9;

  // Reliable readers get the last samples before the writers go.
  for (ChannelWriter& w : writers)
    if (w.writer) w.writer->dds().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));

  if (!o.quiet) {
    if (tty) std::fprintf(stderr, "\n");
    std::fprintf(stderr,
                 "hx replay: %llu messages on %zu topics in %.2f s (rate %.2g); send-time error p50 %.1f us, p99 %.1f "
                 "us, max %.1f us%s\n",
                 static_cast<unsigned long long>(sent), topics.size(), elapsed_s, o.rate,
                 errors.percentile_abs_ns(0.5) * 1e-3, errors.percentile_abs_ns(0.99) * 1e-3,
                 errors.max_abs_ns() * 1e-3,
                 failed ? (", " + std::to_string(failed) + " writes refused").c_str() : "");
  }
  if (component) {  // the last answers
    const int64_t end = monotonic_ns() + static_cast<int64_t>(o.answer_timeout_s * 1e9);
    while (monotonic_ns() < end && !stop_flag().load()) {
      component->drain();
      component->wakeup.wait_for(std::chrono::milliseconds(5));
    }
    component->drain();
    if (o.lockstep)
      std::fprintf(stderr,
                   "hx replay: lockstep: %llu inputs of %s sent, %llu unanswered within %.2g s, %llu not sent (no "
                   "answer in the recording: they never reached the original)%s\n",
                   static_cast<unsigned long long>(component->triggers_sent), component->trigger.c_str(),
                   static_cast<unsigned long long>(component->triggers_unanswered), o.answer_timeout_s,
                   static_cast<unsigned long long>(component->triggers_skipped),
                   component->guided ? (", " + component->guided->topic + ": " + std::to_string(component->guided_answers) +
                                        " sent as answers to " + component->guided->ack_topic + ", " +
                                        std::to_string(component->guided_sent) + " otherwise (older or stale), " +
                                        std::to_string(component->guided_missing) + " missing")
                                           .c_str()
                                     : "");
    std::ostringstream json;
    report_comparison(*component, o, json);
    uint64_t unrecorded = 0;
    for (const auto& c : component->comparisons) unrecorded = std::max(unrecorded, c->unrecorded());
    if (o.lockstep && o.from_first_answer && component->leading_unanswered > 0)
      std::fprintf(stderr, "hx replay: --from-first-answer: the first %llu inputs of %s (no answer recorded) not sent\n",
                   static_cast<unsigned long long>(component->leading_unanswered), component->trigger.c_str());
    else if (o.lockstep && component->leading_unanswered > 0 && unrecorded > 0)
      std::fprintf(stderr,
                   "hx replay: the recording answers none of the first %llu inputs of %s, yet the component under "
                   "test answered some of them: the original most likely joined late (it matched the writer after its "
                   "first samples) and never saw them, so the histories differ from the start; replay with "
                   "--from-first-answer (docs/recording.md)\n",
                   static_cast<unsigned long long>(component->leading_unanswered), component->trigger.c_str());
    if (!o.compare_report.empty()) std::ofstream(o.compare_report) << json.str();
    bool differs = component->triggers_unanswered > 0 && o.lockstep;
    for (const auto& c : component->comparisons) differs = differs || c->mismatched() > 0;
    if (differs) {
      std::fprintf(stderr, "hx replay: the outputs differ from the recording%s\n",
                   node_role_name(o.inputs_of) == "tension_solver"
                       ? " (if that is not expected: is the solver under test run with --wrench-budget-us 100000 "
                         "--wrench-timeout-ms 10000? docs/recording.md)"
                   : node_role_name(o.inputs_of) == "lookup_service"
                       ? " (if that is not expected: is the lookup under test run with --every-state "
                         "--answer-timeout-ms 250? docs/recording.md)"
                       : "");
      return 1;
    }
  }
  if (!o.timing_report.empty()) {
    std::ofstream report(o.timing_report);
    std::string json = errors.to_json();
    json.insert(json.size() - 1, ",\"sent\":" + std::to_string(sent) + ",\"failed\":" + std::to_string(failed) +
                                     ",\"elapsed_s\":" + std::to_string(elapsed_s) +
                                     ",\"write_p50_us\":" + std::to_string(write_times.percentile_abs_ns(0.5) * 1e-3) +
                                     ",\"write_p99_us\":" + std::to_string(write_times.percentile_abs_ns(0.99) * 1e-3) +
                                     ",\"write_max_us\":" + std::to_string(write_times.max_abs_ns() * 1e-3));
    report << json << "\n";
  }
  return failed ? 1 : 0;
}

struct ReplayControlOptions {
  DomainOptions domain;
  std::string command;
  double value = 0.0;
  double wait_s = 3.0;
  bool json = false;
};

std::string state_text(const hx::ReplayState& st, bool json) {
  char text[256];
  if (json)
    std::snprintf(text, sizeof(text),
                  "{\"position_s\":%.9f,\"duration_s\":%.9f,\"rate\":%g,\"paused\":%s,\"sent\":%llu,\"pass\":%u}",
                  st.position_s(), st.duration_s(), st.rate(), st.paused() ? "true" : "false",
                  static_cast<unsigned long long>(st.sent()), st.pass());
  else
    std::snprintf(text, sizeof(text), "%s at %.3f / %.3f s, rate %g, %llu messages sent%s",
                  st.paused() ? "paused" : "playing", st.position_s(), st.duration_s(), st.rate(),
                  static_cast<unsigned long long>(st.sent()), st.pass() > 1 ? (", pass " + std::to_string(st.pass())).c_str() : "");
  return text;
}

// hx replay-control COMMAND [VALUE]: one hx/replay/control sample to the
// running hx replay of the domain, then where it is (hx/replay/state).
int run_replay_control(const ReplayControlOptions& o) {
  static const std::map<std::string, uint8_t> commands = {
      {"pause", hx::REPLAY_PAUSE},         {"resume", hx::REPLAY_RESUME},   {"toggle", hx::REPLAY_TOGGLE},
      {"step", hx::REPLAY_STEP_MESSAGE},   {"step-period", hx::REPLAY_STEP_PERIOD},
      {"seek", hx::REPLAY_SEEK},           {"rate", hx::REPLAY_RATE},       {"quit", hx::REPLAY_QUIT}};
  const auto it = commands.find(o.command);
  if (o.command != "state" && it == commands.end()) {
    std::cerr << "hx replay-control: unknown command '" << o.command
              << "' (pause, resume, toggle, step [N], step-period [S], seek S, rate R, quit, state)\n";
    return 2;
  }
  if (o.command == "rate" && o.value <= 0.0) {
    std::cerr << "hx replay-control: rate needs a value > 0 (e.g. rate 0.5)\n";
    return 2;
  }
  Participant participant(o.domain.participant("hx_replay_control"));
  Wakeup wakeup;
  Reader<hx::ReplayStatePubSubType> state_in(participant, std::string(topics::kReplayState.name),
                                             std::string(topics::kReplayState.qos_profile), &wakeup);
  const int64_t end = monotonic_ns() + static_cast<int64_t>(o.wait_s * 1e9);
  hx::ReplayState st;
  bool have_state = false;
  if (o.command != "state") {
    Writer<hx::ReplayControlPubSubType> control_out(participant, std::string(topics::kReplayControl.name),
                                                    std::string(topics::kReplayControl.qos_profile),
                                                    "hx_replay_control");
    while (control_out.matched_readers() == 0 && monotonic_ns() < end && !stop_flag().load())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (control_out.matched_readers() == 0) {
      std::cerr << "hx replay-control: no hx replay is running on domain " << o.domain.domain_id << " (waited "
                << o.wait_s << " s)\n";
      return 1;
    }
    hx::ReplayControl c;
    c.command(it->second);
    c.value(o.value);
    const int64_t sent_at = realtime_ns();
    control_out.write(c, sent_at);
    control_out.dds().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
    // The state that says the command was acted on (the replay says so within ~20 ms).
    const int64_t state_end = monotonic_ns() + 1'000'000'000;
    while (monotonic_ns() < state_end) {
      hx::ReplayState s;
      while (state_in.take_next(s))
        if (s.control_stamp_ns() == sent_at) {
          st = s;
          have_state = true;
        }
      if (have_state) break;
      wakeup.wait_for(std::chrono::milliseconds(20));
    }
  } else {
    while (!have_state && monotonic_ns() < end && !stop_flag().load()) {
      have_state = state_in.take_latest(st);
      if (!have_state) wakeup.wait_for(std::chrono::milliseconds(20));
    }
  }
  if (!have_state) {
    std::cerr << "hx replay-control: no hx/replay/state from a replay on domain " << o.domain.domain_id << "\n";
    return 1;
  }
  std::cout << state_text(st, o.json) << "\n";
  return 0;
}

}  // namespace

void add_replay_control_command(CLI::App& app) {
  auto options = std::make_shared<ReplayControlOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay-control", "Pause, resume, step, seek or change the rate of the running hx replay (hx/replay/control)");
  add_domain_options(*cmd, options->domain);
  cmd->add_option("command", options->command,
                  "pause, resume, toggle, step [N messages], step-period [S seconds; default the fastest topic's "
                  "period], seek S (from the start), rate R, quit, or state (only say where it is)")
      ->required();
  cmd->add_option("value", options->value, "The command's number");
  cmd->add_option("--wait", options->wait_s, "Longest wait for the replay to be found, s")->capture_default_str();
  cmd->add_flag("--json", options->json, "Print the state as one JSON object");
  cmd->callback([options] { exit_code() = run_replay_control(*options); });
}

void add_replay_command(CLI::App& app) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Republish a recording under the original types and QoS, with the original timing");
  add_domain_options(*cmd, options->domain);
  cmd->add_option("file", options->file, "MCAP file written by hx record")->required()->check(CLI::ExistingFile);
  cmd->add_option("--rate", options->rate, "Playback speed (2: twice as fast)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1000.0));
  cmd->add_flag("--loop", options->loop, "Start again at the end (until Ctrl-C)");
  cmd->add_option("--topics", options->topics, "Topics to replay (names or shell globs; default: all)");
  cmd->add_option("--exclude", options->exclude, "Topics not to replay");
  cmd->add_option("--start", options->start_s, "Seconds into the recording to start at")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--end", options->end_s, "Seconds into the recording to end at (default: the end)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-keys", options->no_keys,
                "Do not read keys from the terminal (space pause/resume, . step, s step a period, + - rate, [ ] seek)");
  cmd->add_option("--wait-readers", options->wait_readers,
                  "Before starting, wait until every writer has matched this many readers (0: do not wait)")
      ->capture_default_str();
  cmd->add_option("--wait-timeout", options->wait_timeout_s, "Longest wait for those readers, s")->capture_default_str();
  cmd->add_option("--spin-us", options->spin_us, "Busy-wait this long before each deadline (timing accuracy vs CPU)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  cmd->add_option("--priority", options->priority,
                  "SCHED_FIFO priority of the sending thread, used when permitted (CAP_SYS_NICE or an rtprio "
                  "limit); 0: normal scheduling")
      ->capture_default_str()
      ->check(CLI::Range(0, 99))
      ->each([options](const std::string&) { options->priority_explicit = true; });
  cmd->add_option("--timing-report", options->timing_report, "Write send-time error percentiles (JSON) to this file");
  cmd->add_option("--inputs-of", options->inputs_of,
                  "Replay only what this component reads (e.g. tension_solver, lookup_service), to feed one under test")
      ->excludes("--topics");
  cmd->add_option("--compare", options->compare,
                  "Read these topics from the component under test and match each output to the recorded one for "
                  "the same input (by the seq it echoes); exit 1 past the tolerance");
  cmd->add_option("--tolerance", options->tolerances,
                  "FIELD=VALUE or FIELD=ignore (fnmatch on the field path, e.g. 'tension_n*=1e-6'); default: reals "
                  "1e-9, integers exact, header ignored");
  cmd->add_flag("--lockstep", options->lockstep,
                "Send each input only once the component has answered the previous one (not on the recorded "
                "timing): the comparison does not depend on load");
  cmd->add_option("--answer-timeout", options->answer_timeout_s, "Longest wait for an answer in --lockstep, s")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 60.0));
  cmd->add_option("--warmup", options->warmup_s,
                  "Do not compare the outputs for the inputs of the first S seconds (a component started on a "
                  "window of a recording lacks the original's history: filters, warm starts)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--from-first-answer", options->from_first_answer,
                "In --lockstep, send no input before the first one the recording answers: the original joined the "
                "lab late (it matched the inputs' writer after their first samples) and never saw them");
  cmd->add_option("--compare-report", options->compare_report, "Write the comparison's figures (JSON) to this file");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress line or summary");
  cmd->callback([options] { exit_code() = run_replay(*options); });
}

}  // namespace hx::cli
