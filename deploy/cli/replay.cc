// hx replay FILE: republishes a recording (docs/recording.md). The engine is
// the recorder library's (components/recorder: replay_setup.h, player.h,
// lockstep.h, replay_endpoints.h): one raw writer per recorded writer
// (channel), under the original type name and offered QoS, with the original
// spacing in time; or, with --inputs-of/--compare, into a component under
// test, matching its outputs to the recorded ones. This file parses the
// options and prints: a progress line to stderr, the summary, the
// comparison, and with --timing-report the send-time error figures (actual
// send time - deadline) as JSON.
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/loop.h"
#include "hx/core/raw.h"
#include "hx/core/security.h"
#include "hx/core/stop.h"
#include "hx/core/topics.h"
#include "hx/recorder/compare.h"
#include "hx/recorder/lockstep.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/player.h"
#include "hx/recorder/replay_controls.h"
#include "hx/recorder/replay_endpoints.h"
#include "hx/recorder/replay_setup.h"

namespace hx::cli {

namespace {

using recorder::McapReader;

struct ReplayOptions {
  DomainOptions domain;
  recorder::ReplaySelection selection;  // file, topics, window, --compare ...
  double rate = 1.0;
  bool no_keys = false;
  int wait_readers = 1;
  double wait_timeout_s = 2.0;
  double spin_us = 300.0;
  int priority = 10;
  bool priority_explicit = false;  // --priority given: a refusal is a warning
  std::string timing_report;
  bool quiet = false;
  // Replay into a component under test (docs/recording.md).
  double answer_timeout_s = 1.0;
  double warmup_s = 0.0;
  std::string compare_report;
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
void report_comparison(const recorder::ComponentReplay& component, const ReplayOptions& o, std::ostream& json) {
  const recorder::ComponentReplayCounts& r = component.counts();
  json << "{\"inputs_of\":\"" << o.selection.inputs_of << "\",\"lockstep\":" << (o.selection.lockstep ? "true" : "false")
       << ",\"triggers_sent\":" << r.triggers_sent << ",\"triggers_unanswered\":" << r.triggers_unanswered
       << ",\"triggers_skipped\":" << r.triggers_skipped << ",\"triggers_before_first_answer\":" << r.leading_unanswered
       << ",\"topics\":[";
  bool first_topic = true;
  for (const auto& c : component.setup().comparisons) {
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

// After the last input: what the component answered, and exit 1 when it differs.
int report_component(recorder::ComponentReplay& component, const ReplayOptions& o) {
  component.finish();  // the last answers
  const recorder::ComponentReplayCounts& n = component.counts();
  const recorder::ComparisonSetup& setup = component.setup();
  const bool lockstep = o.selection.lockstep;
  if (lockstep)
    std::fprintf(stderr,
                 "hx replay: lockstep: %llu inputs of %s sent, %llu unanswered within %.2g s, %llu not sent (no "
                 "answer in the recording: they never reached the original)%s\n",
                 static_cast<unsigned long long>(n.triggers_sent), setup.trigger.c_str(),
                 static_cast<unsigned long long>(n.triggers_unanswered), o.answer_timeout_s,
                 static_cast<unsigned long long>(n.triggers_skipped),
                 setup.guided ? (", " + setup.guided->topic + ": " + std::to_string(n.guided_answers) +
                                 " sent as answers to " + setup.guided->ack_topic() + ", " +
                                 std::to_string(n.guided_sent) + " otherwise (older or stale), " +
                                 std::to_string(n.guided_missing) + " missing")
                                    .c_str()
                              : "");
  std::ostringstream json;
  report_comparison(component, o, json);
  uint64_t unrecorded = 0;
  for (const auto& c : setup.comparisons) unrecorded = std::max(unrecorded, c->unrecorded());
  if (lockstep && o.selection.from_first_answer && n.leading_unanswered > 0)
    std::fprintf(stderr, "hx replay: --from-first-answer: the first %llu inputs of %s (no answer recorded) not sent\n",
                 static_cast<unsigned long long>(n.leading_unanswered), setup.trigger.c_str());
  else if (lockstep && n.leading_unanswered > 0 && unrecorded > 0)
    std::fprintf(stderr,
                 "hx replay: the recording answers none of the first %llu inputs of %s, yet the component under "
                 "test answered some of them: the original most likely joined late (it matched the writer after its "
                 "first samples) and never saw them, so the histories differ from the start; replay with "
                 "--from-first-answer (docs/recording.md)\n",
                 static_cast<unsigned long long>(n.leading_unanswered), setup.trigger.c_str());
  if (!o.compare_report.empty()) std::ofstream(o.compare_report) << json.str();
  if (!component.differs()) return 0;
  const std::string node = recorder::node_role_name(o.selection.inputs_of);
  std::fprintf(stderr, "hx replay: the outputs differ from the recording%s\n",
               node == "tension_solver"
                   ? " (if that is not expected: is the solver under test run with --wrench-budget-us 100000 "
                     "--wrench-timeout-ms 10000? docs/recording.md)"
               : node == "lookup_service"
                   ? " (if that is not expected: is the lookup under test run with --every-state "
                     "--answer-timeout-ms 250? docs/recording.md)"
                   : "");
  return 1;
}

// A secure lab: the identity's role must grant every replayed topic, or its
// writers would be refused one by one (or, with another lab's permissions,
// never matched). Said before anything is sent.
bool replay_granted(const recorder::ReplayPlan& plan) {
  const std::string why = security::refusal(security::identity_for("hx_replay", true), plan.topics(), true);
  if (why.empty()) return true;
  std::cerr << "hx replay: " << why << ". Replay with an identity whose role grants them: hx security add DIR "
               "replay --role replay, then --identity replay (every topic but the device commands; those only "
               "with the solver's or the lookup's identity), or leave them out with --exclude\n";
  return false;
}

std::unique_ptr<recorder::ReplayWriters> make_writers(Participant& participant, const recorder::ReplayPlan& plan) {
  try {
    return std::make_unique<recorder::ReplayWriters>(participant, plan);
  } catch (const DdsError& e) {
    const char* dir = std::getenv("HX_SECURITY_DIR");
    std::cerr << "hx replay: " << e.what()
              << (dir && *dir ? "; in a secure lab: are the permissions of identity '" +
                                    security::identity_for("hx_replay", true) + "' in " + dir +
                                    " signed by this lab and do they grant it? (hx security add --replace)"
                              : std::string())
              << "\n";
    return nullptr;
  }
}

// The sending thread only (the middleware's and the reader's threads stay
// normal): under normal scheduling a middleware thread waking on the same
// core preempted the busy-wait for ~0.8 ms every 512 ms.
void take_priority(const ReplayOptions& o) {
  if (o.priority > 0) {
    sched_param param{};
    param.sched_priority = o.priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) != 0 && (o.priority_explicit || !o.quiet))
      std::cerr << "hx replay: " << (o.priority_explicit ? "cannot use" : "no") << " SCHED_FIFO priority "
                << o.priority << " (needs CAP_SYS_NICE or an rtprio limit); normal scheduling, timing may suffer\n";
  }
  // Without this a normal-priority sleep may end up to 50 us late, and the
  // late wake-ups beyond the spin window made the p99 of the timing error.
  if (!hx::use_precise_timers() && !o.quiet)
    std::cerr << "hx replay: cannot lower the timer slack (" << std::strerror(errno) << ")\n";
}

void print_progress(const recorder::PlayerProgress& p, bool loop, bool tty) {
  std::fprintf(stderr, "%sreplay%s: %.1f / %.1f s (%3.0f%%), %llu messages, rate %g%s%s", tty ? "\r" : "",
               loop ? (" pass " + std::to_string(p.pass)).c_str() : "", p.at_s, p.span_s, p.percent,
               static_cast<unsigned long long>(p.sent), p.rate, p.paused ? ", paused" : "", tty ? "   " : "\n");
  std::fflush(stderr);
}

void print_summary(const recorder::PlayerResult& r, std::size_t topics, double rate, bool tty) {
  if (tty) std::fprintf(stderr, "\n");
  std::fprintf(stderr,
               "hx replay: %llu messages on %zu topics in %.2f s (rate %.2g); send-time error p50 %.1f us, p99 %.1f "
               "us, max %.1f us%s\n",
               static_cast<unsigned long long>(r.sent), topics, r.elapsed_s, rate,
               r.errors.percentile_abs_ns(0.5) * 1e-3, r.errors.percentile_abs_ns(0.99) * 1e-3,
               r.errors.max_abs_ns() * 1e-3, r.failed ? (", " + std::to_string(r.failed) + " writes refused").c_str() : "");
}

void write_timing_report(const std::string& file, const recorder::PlayerResult& r) {
  std::ofstream report(file);
  std::string json = r.errors.to_json();
  json.insert(json.size() - 1, ",\"sent\":" + std::to_string(r.sent) + ",\"failed\":" + std::to_string(r.failed) +
                                   ",\"elapsed_s\":" + std::to_string(r.elapsed_s) +
                                   ",\"write_p50_us\":" + std::to_string(r.write_times.percentile_abs_ns(0.5) * 1e-3) +
                                   ",\"write_p99_us\":" + std::to_string(r.write_times.percentile_abs_ns(0.99) * 1e-3) +
                                   ",\"write_max_us\":" + std::to_string(r.write_times.max_abs_ns() * 1e-3));
  report << json << "\n";
}

int run_replay(const ReplayOptions& o) {
  McapReader reader = McapReader::openFile(o.selection.file);
  for (const auto& d : reader.diagnostics())
    std::cerr << "hx replay: " << o.selection.file << ": " << d.toString() << "\n";
  const recorder::McapSummary summary = reader.summary();
  recorder::ReplayPlan plan;
  std::unique_ptr<recorder::ComparisonSetup> comparison;  // --compare: the recorded outputs
  try {
    plan = recorder::plan_replay(reader, summary, o.selection, std::cerr);
    comparison = recorder::set_up_comparison(reader, summary, plan, o.selection);
  } catch (const recorder::ReplaySetupError& e) {
    std::cerr << "hx replay: " << e.what() << "\n";
    return e.exit_code();
  }
  if (!replay_granted(plan)) return 2;
  Participant participant(o.domain.participant("hx_replay"));
  const std::unique_ptr<recorder::ReplayWriters> writers = make_writers(participant, plan);
  if (!writers) return 2;
  // The readers and the driver of the component under test (before the participant goes).
  std::unique_ptr<recorder::ComponentReaders> outputs;
  std::unique_ptr<recorder::ComponentReplay> component;
  if (comparison) {
    outputs = std::make_unique<recorder::ComponentReaders>(participant, *comparison);
    component = std::make_unique<recorder::ComponentReplay>(
        *comparison, plan, *outputs,
        recorder::ComponentReplayOptions{o.selection.lockstep, o.answer_timeout_s,
                                         plan.start_log_ns + static_cast<uint64_t>(o.warmup_s * 1e9),
                                         o.selection.from_first_answer});
  }
  // Let the readers of the domain match first.
  const std::vector<std::string> short_of_readers = writers->wait_for_readers(o.wait_readers, o.wait_timeout_s);
  if (!short_of_readers.empty() && !o.quiet) {
    std::cerr << "hx replay: after " << o.wait_timeout_s << " s, fewer than " << o.wait_readers << " readers on:";
    for (const std::string& topic : short_of_readers) std::cerr << " " << topic;
    std::cerr << " (replaying anyway)\n";
  }
  take_priority(o);
  // Controls: keys on a terminal, hx/replay/control from a viewer or a script.
  recorder::PlaybackControl control(o.rate, &std::cerr);
  recorder::ControlChannel controls(participant, control, plan.first_ns, plan.end_log_ns);
  writers->report_positions_to(&controls);
  recorder::TerminalKeys keys(control, o.no_keys || o.quiet ? -1 : 0, plan.first_ns);
  if (keys.active()) std::fprintf(stderr, "hx replay: %s\n", recorder::replay_keys_help());
  recorder::Player player(reader, plan, control, *writers,
                          recorder::PlayerOptions{o.selection.loop, o.spin_us, component.get(), o.selection.lockstep},
                          std::cerr);
  const bool tty = isatty(2);
  const recorder::PlayerResult result =
      o.quiet ? player.run()
              : player.run([&](const recorder::PlayerProgress& p) { print_progress(p, o.selection.loop, tty); });
  writers->wait_for_acknowledgments();  // reliable readers get the last samples before the writers go
  if (!o.quiet) print_summary(result, writers->topic_count(), o.rate, tty);
  if (component)
    if (const int code = report_component(*component, o)) return code;
  if (!o.timing_report.empty()) write_timing_report(o.timing_report, result);
  return result.failed ? 1 : 0;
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
  const int64_t joined_ns = realtime_ns();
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
    // The transient-local history (4 states) comes first, oldest first, and
    // may arrive one by one: the first state taken can be from before the
    // last control (seen under DDS Security, 60 ms after a pause). Where it
    // is now is the first state the replay publishes after this joined (every
    // 100 ms); the newest seen when none comes within 1 s of the first.
    int64_t first_at = 0;
    while (monotonic_ns() < end && !stop_flag().load()) {
      hx::ReplayState s;
      while (state_in.take_next(s)) {
        if (!have_state) first_at = monotonic_ns();
        st = s;
        have_state = true;
      }
      if (have_state && (st.header().stamp_ns() >= joined_ns || monotonic_ns() - first_at > 1'000'000'000)) break;
      wakeup.wait_for(std::chrono::milliseconds(20));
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
  cmd->add_option("file", options->selection.file, "MCAP file written by hx record")->required()->check(CLI::ExistingFile);
  cmd->add_option("--rate", options->rate, "Playback speed (2: twice as fast)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1000.0));
  cmd->add_flag("--loop", options->selection.loop, "Start again at the end (until Ctrl-C)");
  cmd->add_option("--topics", options->selection.topics, "Topics to replay (names or shell globs; default: all)");
  cmd->add_option("--exclude", options->selection.exclude, "Topics not to replay");
  cmd->add_option("--start", options->selection.start_s, "Seconds into the recording to start at")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--end", options->selection.end_s, "Seconds into the recording to end at (default: the end)")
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
  cmd->add_option("--inputs-of", options->selection.inputs_of,
                  "Replay only what this component reads (e.g. tension_solver, lookup_service), to feed one under test")
      ->excludes("--topics");
  const auto device_name = [](const std::string& name) { return device_name_error(name); };
  cmd->add_option("--glove", options->selection.glove,
                  "With --inputs-of: the inputs of this glove's component only (hx/glove/NAME/...; default: every "
                  "glove's)")
      ->needs("--inputs-of")
      ->check(device_name, "NAME");
  cmd->add_option("--platform", options->selection.platform,
                  "With --inputs-of: the inputs of this platform's component only (hx/cable/NAME/...; default: every "
                  "platform's)")
      ->needs("--inputs-of")
      ->check(device_name, "NAME");
  cmd->add_option("--compare", options->selection.compare,
                  "Read these topics from the component under test and match each output to the recorded one for "
                  "the same input (by the seq it echoes); exit 1 past the tolerance");
  cmd->add_option("--tolerance", options->selection.tolerances,
                  "FIELD=VALUE or FIELD=ignore (fnmatch on the field path, e.g. 'tension_n*=1e-6'); default: reals "
                  "1e-9, integers exact, header ignored");
  cmd->add_flag("--lockstep", options->selection.lockstep,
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
  cmd->add_flag("--from-first-answer", options->selection.from_first_answer,
                "In --lockstep, send no input before the first one the recording answers: the original joined the "
                "lab late (it matched the inputs' writer after their first samples) and never saw them");
  cmd->add_option("--compare-report", options->compare_report, "Write the comparison's figures (JSON) to this file");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress line or summary");
  cmd->callback([options] { exit_code() = run_replay(*options); });
}

}  // namespace hx::cli
