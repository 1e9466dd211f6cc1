// hx replay FILE: republishes a recording. One raw writer per recorded writer
// (channel), under the original type name and offered QoS (channel metadata),
// with the original spacing in time: message k is sent at the absolute
// deadline start + (log_time_k - log_time_first) / rate (clock_nanosleep, then
// a busy-wait of the last --spin-us). Payloads are sent byte for byte as
// recorded. A progress line goes to stderr; --timing-report writes the
// send-time error figures (actual send time - deadline) as JSON.
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/loop.h"
#include "hx/core/raw.h"
#include "hx/core/security.h"
#include "hx/core/stop.h"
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
  int wait_readers = 1;
  double wait_timeout_s = 2.0;
  double spin_us = 300.0;
  int priority = 10;
  bool priority_explicit = false;  // --priority given: a refusal is a warning
  std::string timing_report;
  bool quiet = false;
};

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

int run_replay(const ReplayOptions& o) {
  McapReader reader = McapReader::openFile(o.file);
  for (const auto& d : reader.diagnostics()) std::cerr << "hx replay: " << o.file << ": " << d.toString() << "\n";
  const recorder::McapSummary summary = reader.summary();

  // The channels to replay and the time span they cover.
  std::vector<recorder::WriterDescription> selected(summary.channels.size() + 1);
  std::vector<bool> replay_channel(65536, false);
  uint64_t first_ns = UINT64_MAX, last_ns = 0, total_messages = 0;
  std::size_t channel_count = 0;
  for (const recorder::ChannelSummary& c : summary.channels) {
    if (!recorder::topic_selected(c.topic, o.topics) ||
        (!o.exclude.empty() && recorder::topic_selected(c.topic, o.exclude)))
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
    std::cerr << "hx replay: nothing to replay in " << o.file << (o.topics.empty() ? "" : " for the selected topics")
              << "\n";
    return 1;
  }
  const uint64_t start_log_ns = first_ns + static_cast<uint64_t>(o.start_s * 1e9);
  if (start_log_ns > last_ns) {
    std::cerr << "hx replay: --start " << o.start_s << " s is past the end of the recording ("
              << (last_ns - first_ns) * 1e-9 << " s)\n";
    return 1;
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

  const double span_s = (last_ns - start_log_ns) * 1e-9 / o.rate;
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
  uint64_t sent = 0, failed = 0, pass = 0;
  const int64_t replay_start = monotonic_ns();
  do {
    ++pass;
    // Read ahead as much as fits (up to 1 M messages, 256 MiB): a recording
    // that fits is in memory before the first send, and a larger one is
    // refilled in batches, so reading rarely runs next to the sends.
    const std::size_t capacity =
        static_cast<std::size_t>(std::clamp<uint64_t>(total_messages + 1, 4096, uint64_t{1} << 20));
    recorder::MessagePrefetcher prefetcher(
        reader, [&](const MessageView& m) { return replay_channel[m.channel->id] && m.log_time_ns >= start_log_ns; },
        capacity);
    prefetcher.wait_until_filled();
    recorder::ReplaySchedule schedule(start_log_ns, monotonic_ns() + 1'000'000, o.rate);
    int64_t next_progress = monotonic_ns() + 1'000'000'000;
    while (const recorder::PrefetchedMessage* m = prefetcher.next()) {
      if (stop_flag().load()) break;
      const int64_t due = schedule.deadline_ns(m->log_time_ns);
      const int64_t now = recorder::wait_until(due, spin_ns);
      if (now < due) break;  // interrupted (Ctrl-C)
      errors.add(now - due);
      sample.bytes.assign(m->bytes.begin(), m->bytes.end());
      const bool written = writers[m->channel_id].writer->write(sample);
      write_times.add(monotonic_ns() - now);
      if (written) {
        ++writers[m->channel_id].sent;
        ++sent;
      } else {
        ++failed;
      }
      if (!o.quiet && now >= next_progress) {
        next_progress += 1'000'000'000;
        const double at_s = (m->log_time_ns - start_log_ns) * 1e-9 / o.rate;
        std::fprintf(stderr, "%sreplay%s: %.1f / %.1f s (%3.0f%%), %llu messages%s", tty ? "\r" : "",
                     o.loop ? (" pass " + std::to_string(pass)).c_str() : "", at_s, span_s,
                     span_s > 0 ? 100.0 * at_s / span_s : 100.0, static_cast<unsigned long long>(sent),
                     tty ? "   " : "\n");
        std::fflush(stderr);
      }
    }
  } while (o.loop && !stop_flag().load());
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

}  // namespace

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
  cmd->add_flag("-q,--quiet", options->quiet, "No progress line or summary");
  cmd->callback([options] { exit_code() = run_replay(*options); });
}

}  // namespace hx::cli
