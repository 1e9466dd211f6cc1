// hx topics: the topics on the domain with type, the contract's QoS profile
// (hx/core/topics.h), writer and reader counts, and the measured rate of
// each; --contract lists the registry itself.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/security.h"
#include "hx/core/stop.h"
#include "hx/core/topics.h"
#include "scan.h"

namespace hx::cli {

namespace {

struct TopicsOptions {
  DomainOptions domain;
  double duration_s = 3.0;
  bool json = false;
  bool contract = false;
};

/// The contract (the topic registry), without joining the domain.
int print_contract(bool json) {
  if (json) {
    std::cout << "[";
    bool first = true;
    for (const TopicInfo& t : topic_registry()) {
      std::printf("%s{\"topic\":\"%.*s\",\"type\":\"%.*s\",\"qos\":\"%.*s\",\"writers\":\"%.*s\"}", first ? "" : ",",
                  static_cast<int>(t.name.size()), t.name.data(), static_cast<int>(t.type_name.size()),
                  t.type_name.data(), static_cast<int>(t.qos_profile.size()), t.qos_profile.data(),
                  static_cast<int>(t.writers.size()), t.writers.data());
      first = false;
    }
    std::cout << "]\n";
    return 0;
  }
  std::printf("%-37s %-22s %-13s %-34s %s\n", "TOPIC", "TYPE", "QOS", "WRITTEN BY", "WHAT");
  for (const TopicInfo& t : topic_registry()) {
    std::printf("%-37.*s %-22.*s %-13.*s %-34.*s %.*s\n", static_cast<int>(t.name.size()), t.name.data(),
                static_cast<int>(t.type_name.size()), t.type_name.data(), static_cast<int>(t.qos_profile.size()),
                t.qos_profile.data(), static_cast<int>(t.writers.size()), t.writers.data(),
                static_cast<int>(t.summary.size()), t.summary.data());
  }
  return 0;
}

/// The contract's QoS profile of `name`, "!type" when its type is not the
/// contract's, "-" outside the contract.
std::string contract_qos(const std::string& name, const std::string& type) {
  const TopicInfo* info = find_topic(name);
  if (!info) return "-";
  if (info->type_name != type) return "!" + std::string(info->type_name);
  return std::string(info->qos_profile);
}

struct RateCounter {
  std::unique_ptr<RawReader> reader;
  uint64_t count = 0;
  int64_t first_ns = 0;
  int64_t last_ns = 0;
};

int run_topics(const TopicsOptions& options) {
  if (options.contract) return print_contract(options.json);
  DiscoveryMonitor monitor;
  Participant participant(options.domain.participant("hx_topics"), &monitor);
  const std::string own = own_guid_prefix(participant);
  std::map<std::string, TopicSeen> topics;
  std::map<std::string, RateCounter> rates;
  std::set<std::string> not_granted;  // a secure lab's topics this identity may not read
  RawSample sample;
  eprosima::fastdds::dds::SampleInfo info;
  const int64_t end = monotonic_ns() + static_cast<int64_t>(options.duration_s * 1e9);
  while (monotonic_ns() < end && !stop_flag().load()) {
    apply_discovery(monitor.drain(), own, topics);
    for (auto& [name, seen] : topics) {
      if (seen.writers.empty() || rates.count(name) || not_granted.count(name)) continue;
      if (!security::refusal(security::identity_for("hx_topics", true), std::vector<std::string>{name}, false)
               .empty()) {
        not_granted.insert(name);  // listed, without a rate
        continue;
      }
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
      std::printf("%s{\"topic\":\"%s\",\"type\":\"%s\",\"qos\":\"%s\",\"writers\":%zu,\"readers\":%zu,\"rate_hz\":%.2f,\"samples\":%llu%s}",
                  first ? "" : ",", name.c_str(), seen.type.c_str(), contract_qos(name, seen.type).c_str(),
                  seen.writers.size(), seen.readers.size(),
                  rate_of(name), static_cast<unsigned long long>(rates.count(name) ? rates[name].count : 0),
                  not_granted.count(name) ? ",\"read_granted\":false" : "");
      std::fflush(stdout);
      first = false;
    }
    std::cout << "]\n";
    return 0;
  }
  std::printf("%-37s %-22s %-13s %7s %7s %10s\n", "TOPIC", "TYPE", "QOS", "WRITERS", "READERS", "RATE (Hz)");
  for (const auto& [name, seen] : topics) {
    const double r = rate_of(name);
    char rate_text[32];
    if (not_granted.count(name)) std::snprintf(rate_text, sizeof(rate_text), "no grant");
    else if (seen.writers.empty()) std::snprintf(rate_text, sizeof(rate_text), "-");
    else if (r == 0.0) std::snprintf(rate_text, sizeof(rate_text), seen.any_transient_local_writer ? "latched" : "0");
    else std::snprintf(rate_text, sizeof(rate_text), "%.1f", r);
    std::printf("%-37s %-22s %-13s %7zu %7zu %10s\n", name.c_str(), seen.type.c_str(),
                contract_qos(name, seen.type).c_str(), seen.writers.size(), seen.readers.size(), rate_text);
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
  cmd->add_flag("--contract", options->contract,
                "List the topics of the hx contract (name, type, QoS profile, writer) without joining the domain");
  cmd->callback([options] { exit_code() = run_topics(*options); });
}

}  // namespace hx::cli
