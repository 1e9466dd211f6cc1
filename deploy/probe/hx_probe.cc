// hx_probe — small nodes for the demo graph, the integration tests and the
// DDS latency benchmark.
//
//   hx_probe publish   --topic T --rate R [--profile P] [--count N]
//       writes hx::Signal (a 0.5 Hz sine) on T at R Hz.
//   hx_probe filter    --in T1 --out T2 --rate R [--per-sample]
//       reads hx::Signal on T1 (control_fast), low-pass filters it, writes it
//       on T2 at R Hz (control_slow). With --per-sample it writes one output
//       per input instead (inputs kept in a deep reader history), so that its
//       outputs are a pure function of the input sequence (replay tests).
//   hx_probe subscribe --topic T [--profile P] --report FILE
//       counts samples and seq gaps, measures the rate and the first
//       deadline miss after the last sample; writes a JSON report at exit.
//   hx_probe pong      (echoes hx/bench/ping to hx/bench/pong)
//   hx_probe ping      --rate R --report FILE   (round-trip times)
//
// Every mode is an hx node: it publishes ComponentStatus and stops cleanly
// on SIGINT/SIGTERM or --duration.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

#include "hx/core/clock.h"
#include "hx/core/command_line.h"
#include "hx/core/loop.h"
#include "hx/core/node.h"
#include "hx/core/safe_type.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/demoPubSubTypes.h"

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>

#include <atomic>

namespace {

struct ProbeOptions {
  std::string topic = "hx/demo/signal";
  std::string in_topic = "hx/demo/signal";
  std::string out_topic = "hx/demo/filtered";
  std::string profile = "control_fast";
  std::string report;
  uint64_t count = 0;
  double hold_s = 0.0;
  int wait_readers = 0;
  bool no_data_sharing = false;
  bool per_sample = false;
  std::string wake = "listener";
};

template <class Qos>
Qos maybe_without_data_sharing(Qos qos, bool off) {
  if (off) qos.data_sharing().off();
  return qos;
}

int run_publish(hx::NodeRuntime& node, const ProbeOptions& o) {
  hx::Participant& p = node.participant();
  auto writer_qos = maybe_without_data_sharing(p.writer_qos(o.profile), o.no_data_sharing);
  if (writer_qos.reliability().kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS) {
    // Reliable keep-last-1 would replace a sample not yet acknowledged by a
    // late reader: keep 4 s at 1 kHz so that a reliable stream loses nothing.
    writer_qos.history().depth = 4096;
    writer_qos.resource_limits().max_samples = 4096;
    writer_qos.resource_limits().max_samples_per_instance = 4096;
  }
  hx::Writer<hx::SignalPubSubType> writer(p, o.topic, writer_qos, node.name());
  hx::Signal sample;
  const int64_t wait_until = hx::monotonic_ns() + 10'000'000'000;
  while (writer.matched_readers() < o.wait_readers && hx::monotonic_ns() < wait_until && !node.stop_requested())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (writer.matched_readers() < o.wait_readers) spdlog::warn("only {} readers matched", writer.matched_readers());
  // The readers' side of the match may lag ours (a best-effort reader drops
  // samples of a writer it has not matched yet).
  if (o.wait_readers > 0) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
  node.set_state(hx::NodeState::kRunning);
  const int64_t start = hx::monotonic_ns();
  while (loop.wait_next(node.stop_flag())) {
    const double t = (hx::monotonic_ns() - start) * 1e-9;
    sample.value(std::sin(2.0 * M_PI * 0.5 * t));
    for (int i = 0; i < 8; ++i) sample.values()[i] = sample.value() * (i + 1);
    writer.write(sample);
    if (o.count > 0 && writer.last_seq() >= o.count) break;
  }
  spdlog::info("published {} samples on {}", writer.last_seq(), o.topic);
  // Stay matched without writing (the readers' deadline then fires).
  const int64_t hold_until = hx::monotonic_ns() + static_cast<int64_t>(o.hold_s * 1e9);
  while (hx::monotonic_ns() < hold_until && !node.stop_requested())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return 0;
}

// One output per input: value and values[i] low-pass filtered in input order.
int run_filter_per_sample(hx::NodeRuntime& node, const ProbeOptions& o) {
  hx::Participant& p = node.participant();
  constexpr int kDepth = 4096;
  auto reader_qos = p.reader_qos(o.profile);  // reliable with --profile control_slow
  reader_qos.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  reader_qos.history().depth = kDepth;
  reader_qos.resource_limits().max_samples = kDepth;
  reader_qos.resource_limits().max_samples_per_instance = kDepth;
  // Over the shared-memory transport a late reader thread finds its samples
  // queued; with data-sharing, a keep-last-1 writer would overwrite them.
  reader_qos.data_sharing().off();
  auto writer_qos = p.writer_qos("control_slow");
  writer_qos.history().depth = kDepth;
  writer_qos.resource_limits().max_samples = kDepth;
  writer_qos.resource_limits().max_samples_per_instance = kDepth;
  hx::Wakeup wakeup;
  hx::Reader<hx::SignalPubSubType> reader(p, o.in_topic, reader_qos, &wakeup, node.input_deadline_sink());
  hx::Writer<hx::SignalPubSubType> writer(p, o.out_topic, writer_qos, node.name());
  hx::Signal in, out;
  double filtered = 0.0;
  std::array<double, 8> filtered_values{};
  hx::Counter& received = node.counter("received");
  node.set_state(hx::NodeState::kRunning);
  while (!node.stop_requested()) {
    wakeup.wait_for(std::chrono::milliseconds(20));
    while (reader.take_next(in)) {
      filtered += 0.05 * (in.value() - filtered);
      out.value(filtered);
      for (int i = 0; i < 8; ++i) {
        filtered_values[i] += 0.05 * (in.values()[i] - filtered_values[i]);
        out.values()[i] = filtered_values[i];
      }
      writer.write(out);
      received.increment();
    }
  }
  return 0;
}

int run_filter(hx::NodeRuntime& node, const ProbeOptions& o) {
  if (o.per_sample) return run_filter_per_sample(node, o);
  hx::Participant& p = node.participant();
  hx::Reader<hx::SignalPubSubType> reader(p, o.in_topic, "control_fast", nullptr, node.input_deadline_sink());
  hx::Writer<hx::SignalPubSubType> writer(p, o.out_topic, "control_slow", node.name());
  hx::Signal in, out;
  double filtered = 0.0;
  hx::Counter& received = node.counter("received");
  hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
  node.set_state(hx::NodeState::kRunning);
  while (loop.wait_next(node.stop_flag())) {
    while (reader.take_next(in)) {
      filtered += 0.05 * (in.value() - filtered);
      received.increment();
    }
    out.value(filtered);
    writer.write(out);
  }
  return 0;
}

int run_subscribe(hx::NodeRuntime& node, const ProbeOptions& o) {
  hx::Participant& p = node.participant();
  hx::Wakeup wakeup;
  hx::Reader<hx::SignalPubSubType> reader(p, o.topic, maybe_without_data_sharing(p.reader_qos(o.profile), o.no_data_sharing),
                                          &wakeup, node.input_deadline_sink(), hx::input_deadline_ns(o.profile));
  // The deadline is watched by this thread (hx/core/deadline_watch.h): it
  // looks every 0.5 ms, a quarter of control_fast's 2 ms.
  const auto poll = reader.events().deadline_ns() > 0 ? std::chrono::microseconds(500) : std::chrono::microseconds(20'000);
  node.set_state(hx::NodeState::kRunning);
  hx::Signal s;
  uint64_t received = 0, gaps = 0, missing = 0, last_seq = 0, first_seq = 0;
  int64_t first_ns = 0, last_ns = 0, first_stamp_ns = 0, last_stamp_ns = 0;
  while (!node.stop_requested()) {
    wakeup.wait_for(poll);
    reader.check_deadline();
    while (reader.take_next(s)) {
      const int64_t now = hx::monotonic_ns();
      if (received == 0) {
        first_ns = now;
        first_seq = s.header().seq();
        first_stamp_ns = s.header().stamp_ns();
      }
      last_ns = now;
      last_stamp_ns = s.header().stamp_ns();
      if (last_seq != 0 && s.header().seq() != last_seq + 1) {
        ++gaps;
        missing += s.header().seq() > last_seq ? s.header().seq() - last_seq - 1 : 0;
      }
      last_seq = s.header().seq();
      ++received;
    }
  }
  // The first deadline miss after the last sample (the writer stopped).
  const int64_t last_data_ns = reader.events().last_data_ns.load();
  const int64_t first_miss_ns = reader.events().first_miss_after_data_ns.load();
  const double deadline_after_us = first_miss_ns > last_data_ns ? (first_miss_ns - last_data_ns) * 1e-3 : -1.0;
  const double rate = received > 1 ? (received - 1) / ((last_ns - first_ns) * 1e-9) : 0.0;
  // What the writer achieved, by its own stamps: samples written per second
  // between the first and the last one received.
  const double writer_rate =
      last_stamp_ns > first_stamp_ns ? (last_seq - first_seq) / ((last_stamp_ns - first_stamp_ns) * 1e-9) : 0.0;
  char json[768];
  std::snprintf(json, sizeof(json),
                "{\"topic\":\"%s\",\"received\":%llu,\"first_seq\":%llu,\"last_seq\":%llu,\"gaps\":%llu,\"missing\":%llu,"
                "\"rate_hz\":%.3f,\"writer_rate_hz\":%.3f,\"deadline_missed\":%llu,\"deadline_after_last_sample_us\":%.1f}\n",
                o.topic.c_str(), static_cast<unsigned long long>(received),
                static_cast<unsigned long long>(received ? last_seq - received - missing + 1 : 0),
                static_cast<unsigned long long>(last_seq), static_cast<unsigned long long>(gaps),
                static_cast<unsigned long long>(missing), rate, writer_rate,
                static_cast<unsigned long long>(reader.deadline_missed()),
                deadline_after_us);
  if (!o.report.empty()) std::ofstream(o.report) << json;
  std::fputs(json, stdout);
  return 0;
}

/// How a node wakes for an input (the three choices of conventions.md 9).
enum class Wake { thread, listener, waitset };

Wake parse_wake(const std::string& name) {
  if (name == "listener") return Wake::listener;
  if (name == "waitset") return Wake::waitset;
  return Wake::thread;
}

/// Calls `on_sample` for each sample: inside on_data_available (listener),
/// or on this thread after a WaitSet wake-up (waitset), or after a Wakeup
/// condition variable signalled by the listener (thread). Runs until stop.
template <class PubSubType, class OnSample>
void serve(hx::NodeRuntime& node, hx::Participant& p, const std::string& topic, const ProbeOptions& o, Wake wake,
           OnSample on_sample) {
  using Data = typename PubSubType::type;
  namespace dds = eprosima::fastdds::dds;
  auto qos = maybe_without_data_sharing(p.reader_qos(o.profile), o.no_data_sharing);
  if (wake == Wake::listener) {
    struct Inline : dds::DataReaderListener {
      explicit Inline(OnSample& f) : f_(f) {}
      void on_data_available(dds::DataReader* reader) override {
        dds::SampleInfo info;
        while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK)
          if (info.valid_data) f_(sample_);
      }
      OnSample& f_;
      Data sample_;
    } listener(on_sample);
    dds::Topic& t = p.topic(topic, dds::TypeSupport(new hx::SafeType<PubSubType>()));
    dds::DataReader* reader = p.subscriber().create_datareader(&t, qos, &listener, dds::StatusMask::data_available());
    while (!node.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    reader->set_listener(nullptr);
    p.subscriber().delete_datareader(reader);
    return;
  }
  if (wake == Wake::waitset) {
    dds::Topic& t = p.topic(topic, dds::TypeSupport(new hx::SafeType<PubSubType>()));
    dds::DataReader* reader = p.subscriber().create_datareader(&t, qos, nullptr, dds::StatusMask::none());
    dds::ReadCondition* ready =
        reader->create_readcondition(dds::ANY_SAMPLE_STATE, dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
    dds::WaitSet waitset;
    waitset.attach_condition(*ready);
    dds::ConditionSeq active;
    Data sample;
    dds::SampleInfo info;
    while (!node.stop_requested()) {
      waitset.wait(active, eprosima::fastrtps::Duration_t(0, 20'000'000));
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) on_sample(sample);
    }
    waitset.detach_condition(*ready);
    reader->delete_readcondition(ready);
    p.subscriber().delete_datareader(reader);
    return;
  }
  hx::Wakeup wakeup;
  hx::Reader<PubSubType> in(p, topic, qos, &wakeup);
  Data sample;
  while (!node.stop_requested()) {
    wakeup.wait_for(std::chrono::milliseconds(20));
    while (in.take_next(sample)) on_sample(sample);
  }
}

int run_pong(hx::NodeRuntime& node, const ProbeOptions& o) {
  hx::Participant& p = node.participant();
  hx::Writer<hx::PingPubSubType> out(p, "hx/bench/pong", maybe_without_data_sharing(p.writer_qos(o.profile), o.no_data_sharing),
                                     node.name());
  node.set_state(hx::NodeState::kRunning);
  serve<hx::PingPubSubType>(node, p, "hx/bench/ping", o, parse_wake(o.wake), [&](hx::Ping& ping) { out.write(ping); });
  return 0;
}

int run_ping(hx::NodeRuntime& node, const ProbeOptions& o) {
  hx::Participant& p = node.participant();
  hx::Writer<hx::PingPubSubType> out(p, "hx/bench/ping", maybe_without_data_sharing(p.writer_qos(o.profile), o.no_data_sharing),
                                     node.name());
  // Answers are timed where they arrive (by the same wake-up as the pong's).
  const std::size_t capacity = o.count > 0 ? o.count + 1 : (1u << 22);
  std::vector<double> rtt_by_seq(capacity, -1.0);
  std::atomic<uint64_t> answered_count{0};
  std::thread receiver([&] {
    serve<hx::PingPubSubType>(node, p, "hx/bench/pong", o, parse_wake(o.wake), [&](hx::Ping& pong) {
      const uint64_t seq = pong.ping_seq();
      if (seq < capacity && rtt_by_seq[seq] < 0) {
        rtt_by_seq[seq] = (hx::monotonic_ns() - pong.origin_ns()) * 1e-3;
        answered_count.fetch_add(1, std::memory_order_relaxed);
      }
    });
  });
  // Wait for the pong node, both ways (its answers come back).
  const int64_t match_deadline = hx::monotonic_ns() + 10'000'000'000;
  while (out.matched_readers() == 0 && hx::monotonic_ns() < match_deadline && !node.stop_requested())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  node.set_state(hx::NodeState::kRunning);
  uint64_t sent = 0;
  hx::Ping ping;
  const uint64_t first = 1;
  hx::FixedRateLoop loop(node.period_ns(), node.loop_statistics());
  while (loop.wait_next(node.stop_flag())) {
    if (sent + 1 >= capacity) break;
    ping.ping_seq(++sent);
    ping.origin_ns(hx::monotonic_ns());
    out.write(ping);
    if (o.count > 0 && sent >= o.count) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the last answers
  hx::request_stop();
  receiver.join();
  std::vector<double> rtt_us;
  for (uint64_t s = first; s <= sent; ++s)
    if (rtt_by_seq[s] >= 0) rtt_us.push_back(rtt_by_seq[s]);
  const uint64_t lost = sent - rtt_us.size();
  std::sort(rtt_us.begin(), rtt_us.end());
  auto pct = [&](double q) {
    if (rtt_us.empty()) return -1.0;
    return rtt_us[std::min(rtt_us.size() - 1, static_cast<std::size_t>(std::ceil(q * rtt_us.size())) - 1)];
  };
  char json[512];
  std::snprintf(json, sizeof(json),
                "{\"transport\":\"%s%s\",\"wake\":\"%s\",\"sent\":%llu,\"answered\":%zu,\"lost\":%llu,"
                "\"rtt_p50_us\":%.1f,\"rtt_p99_us\":%.1f,\"rtt_p999_us\":%.1f,\"rtt_max_us\":%.1f}\n",
                node.participant().options().participant_profile.c_str(), o.no_data_sharing ? "" : "+data_sharing", o.wake.c_str(),
                static_cast<unsigned long long>(sent), rtt_us.size(), static_cast<unsigned long long>(lost), pct(0.50),
                pct(0.99), pct(0.999), rtt_us.empty() ? -1.0 : rtt_us.back());
  if (!o.report.empty()) std::ofstream(o.report) << json;
  std::fputs(json, stdout);
  return rtt_us.empty() ? 1 : 0;
}

using ProbeMode = int (*)(hx::NodeRuntime&, const ProbeOptions&);

/// The subcommands and what each runs; every one takes the node options.
std::map<const CLI::App*, ProbeMode> add_probe_commands(CLI::App& app, ProbeOptions& o, hx::NodeOptions& node_options) {
  auto add = [&](const char* name, const char* description) {
    CLI::App* cmd = app.add_subcommand(name, description);
    hx::CommandLine node_command_line(*cmd);
    hx::add_node_options(node_command_line, node_options);
    cmd->add_option("--profile", o.profile, "Endpoint QoS profile")->capture_default_str();
    cmd->add_flag("--no-data-sharing", o.no_data_sharing, "Turn data-sharing off (transport only)");
    cmd->add_option("--wake", o.wake,
                    "ping/pong: answer inside on_data_available (listener), after a WaitSet wake-up (waitset), or "
                    "after a condition variable the listener signals (thread)")
        ->capture_default_str()
        ->check(CLI::IsMember({"listener", "waitset", "thread"}));
    return cmd;
  };
  CLI::App* publish = add("publish", "Write hx::Signal at --rate");
  publish->add_option("--topic", o.topic, "Topic")->capture_default_str();
  publish->add_option("--count", o.count, "Stop writing after this many samples (0: never)");
  publish->add_option("--wait-readers", o.wait_readers, "Start writing once this many readers matched (10 s at most)");
  publish->add_option("--hold", o.hold_s, "After --count, stay matched this many seconds without writing");
  CLI::App* filter = add("filter", "Low-pass hx::Signal from --in to --out at --rate");
  filter->add_option("--in", o.in_topic, "Input topic")->capture_default_str();
  filter->add_option("--out", o.out_topic, "Output topic")->capture_default_str();
  filter->add_flag("--per-sample", o.per_sample, "One output per input (deterministic given the inputs)");
  CLI::App* subscribe = add("subscribe", "Count hx::Signal samples, gaps, rate and deadline misses");
  subscribe->add_option("--topic", o.topic, "Topic")->capture_default_str();
  subscribe->add_option("--report", o.report, "Write the JSON report to this file at exit");
  CLI::App* pong = add("pong", "Echo hx/bench/ping to hx/bench/pong");
  CLI::App* ping = add("ping", "Ping at --rate, report round-trip percentiles");
  ping->add_option("--count", o.count, "Stop after this many pings (0: use --duration)");
  ping->add_option("--report", o.report, "Write the JSON report to this file at exit");
  return {{publish, run_publish}, {filter, run_filter}, {subscribe, run_subscribe}, {pong, run_pong}, {ping, run_ping}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hx_probe: demo, test and benchmark nodes (publish, filter, subscribe, ping, pong)"};
  app.require_subcommand(1);
  ProbeOptions o;
  hx::NodeOptions node_options;
  node_options.name = "hx_probe";
  node_options.rate_hz = 1000.0;
  const std::map<const CLI::App*, ProbeMode> modes = add_probe_commands(app, o, node_options);
  CLI11_PARSE(app, argc, argv);
  // Exit codes as every node's (run_node_main): 2 a configuration error, 1 another.
  hx::run_node_main("hx_probe", [&]() -> int {
    const CLI::App* chosen = app.get_subcommands().front();
    if (node_options.name == "hx_probe") node_options.name = "probe_" + chosen->get_name();
    hx::NodeRuntime node(node_options);
    return modes.at(chosen)(node, o);
  });
}
