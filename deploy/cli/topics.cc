// hx topics: the topics on the domain with type, writer and reader counts,
// and the measured rate of each.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/stop.h"
#include "scan.h"

namespace hx::cli {

namespace {

struct TopicsOptions {
  DomainOptions domain;
  double duration_s = 3.0;
  bool json = false;
};

struct RateCounter {
  std::unique_ptr<RawReader> reader;
  uint64_t count = 0;
  int64_t first_ns = 0;
  int64_t last_ns = 0;
};

int run_topics(const TopicsOptions& options) {
  DiscoveryMonitor monitor;
  Participant participant(options.domain.participant("hx_topics"), &monitor);
  const std::string own = own_guid_prefix(participant);
  std::map<std::string, TopicSeen> topics;
  std::map<std::string, RateCounter> rates;
  RawSample sample;
  eprosima::fastdds::dds::SampleInfo info;
  const int64_t end = monotonic_ns() + static_cast<int64_t>(options.duration_s * 1e9);
  while (monotonic_ns() < end && !stop_flag().load()) {
    apply_discovery(monitor.drain(), own, topics);
    for (auto& [name, seen] : topics) {
      if (seen.writers.empty() || rates.count(name)) continue;
      // Best effort + volatile matches every writer; the rate is of live samples.
      rates[name].reader = std::make_unique<RawReader>(participant, name, seen.type, false, false);
    }
    for (auto& [name, rate] : rates) {
      while (rate.reader->take_next(sample, info)) {
        const int64_t now = monotonic_ns();
        if (rate.count++ == 0) rate.first_ns = now;
        rate.last_ns = now;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (topics.empty()) {
    std::cerr << "hx topics: no topics found on domain " << options.domain.domain_id << " within "
              << options.duration_s << " s (is a node running with the same --domain and DDS profile?)\n";
    return 1;
  }
  auto rate_of = [&](const std::string& name) {
    auto it = rates.find(name);
    if (it == rates.end() || it->second.count < 2) return 0.0;
    return (it->second.count - 1) / ((it->second.last_ns - it->second.first_ns) * 1e-9);
  };
  if (options.json) {
    std::cout << "[";
    bool first = true;
    for (const auto& [name, seen] : topics) {
      std::printf("%s{\"topic\":\"%s\",\"type\":\"%s\",\"writers\":%zu,\"readers\":%zu,\"rate_hz\":%.2f,\"samples\":%llu}",
                  first ? "" : ",", name.c_str(), seen.type.c_str(), seen.writers.size(), seen.readers.size(),
                  rate_of(name), static_cast<unsigned long long>(rates.count(name) ? rates[name].count : 0));
      std::fflush(stdout);
      first = false;
    }
    std::cout << "]\n";
    return 0;
  }
  std::printf("%-28s %-22s %7s %7s %10s\n", "TOPIC", "TYPE", "WRITERS", "READERS", "RATE (Hz)");
  for (const auto& [name, seen] : topics) {
    const double r = rate_of(name);
    char rate_text[32];
    if (seen.writers.empty()) std::snprintf(rate_text, sizeof(rate_text), "-");
    else if (r == 0.0) std::snprintf(rate_text, sizeof(rate_text), seen.any_transient_local_writer ? "latched" : "0");
    else std::snprintf(rate_text, sizeof(rate_text), "%.1f", r);
    std::printf("%-28s %-22s %7zu %7zu %10s\n", name.c_str(), seen.type.c_str(), seen.writers.size(),
                seen.readers.size(), rate_text);
  }
  return 0;
}

}  // namespace

void add_topics_command(CLI::App& app) {
  auto options = std::make_shared<TopicsOptions>();
  CLI::App* cmd = app.add_subcommand("topics", "List the topics on the domain: type, writers, readers, measured rate");
  add_domain_options(*cmd, options->domain);
  cmd->add_option("--duration", options->duration_s, "Seconds to discover and measure rates")
      ->capture_default_str()
      ->check(CLI::Range(0.2, 600.0));
  cmd->add_flag("--json", options->json, "One JSON array instead of a table");
  cmd->callback([options] { exit_code() = run_topics(*options); });
}

}  // namespace hx::cli
