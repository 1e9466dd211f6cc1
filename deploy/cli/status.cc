// hx status: a table of the ComponentStatus of every node on the domain.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <thread>
#include <tuple>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/node.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"
#include "hx/diagnosticsPubSubTypes.h"

namespace hx::cli {

namespace {

const char* state_name(uint8_t s) {
  static const char* names[] = {"starting", "running", "degraded", "stopping", "failed"};
  return s < 5 ? names[s] : "unknown";
}

/// A JSON number, or for a non-finite value the string "nan" / "inf" /
/// "-inf" as hx echo --json writes it (JSON has no NaN).
std::string json_number(double v, const char* format = "%.6g") {
  if (std::isnan(v)) return "\"nan\"";
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

struct StatusOptions {
  DomainOptions domain;
  double timeout_s = 2.5;
  bool json = false;
};

}  // namespace

int print_status_table(const DomainOptions& domain, double timeout_s, bool json, bool quiet_if_none) {
  Participant participant(domain.participant("hx_status"));
  Wakeup wakeup;
  Reader<hx::ComponentStatusPubSubType> reader(participant, std::string(topics::kStatus.name), std::string(topics::kStatus.qos_profile), &wakeup);
  // Latest status per component instance (name, host, pid).
  std::map<std::tuple<std::string, std::string, uint32_t>, hx::ComponentStatus> latest;
  hx::ComponentStatus s;
  const int64_t end = monotonic_ns() + static_cast<int64_t>(timeout_s * 1e9);
  while (monotonic_ns() < end && !stop_flag().load()) {
    wakeup.wait_for(std::chrono::milliseconds(50));
    while (reader.take_next(s)) latest[{s.name().to_string(), s.host().to_string(), s.pid()}] = s;
  }
  if (latest.empty()) {
    if (!quiet_if_none)
      std::cerr << "hx status: no ComponentStatus on domain " << domain.domain_id << " within " << timeout_s
                << " s (is a node running with the same --domain and DDS profile?)\n";
    return 0;
  }
  if (json) {
    std::cout << "[";
    bool first = true;
    for (const auto& [key, c] : latest) {
      std::printf("%s{\"component\":\"%s\",\"host\":\"%s\",\"pid\":%u,\"state\":\"%s\",\"target_rate_hz\":%s,"
                  "\"rate_hz\":%s,\"jitter_p50_us\":%s,\"jitter_p99_us\":%s,\"jitter_max_us\":%s,"
                  "\"cycles\":%llu,\"deadline_misses\":%llu,\"input_deadline_misses\":%llu,\"last_error\":\"%s\",\"values\":{",
                  first ? "" : ",", json_escape(c.name().to_string()).c_str(), json_escape(c.host().to_string()).c_str(),
                  c.pid(), state_name(c.state()), json_number(c.target_rate_hz(), "%.3f").c_str(),
                  json_number(c.loop_rate_hz(), "%.3f").c_str(), json_number(c.jitter_p50_us(), "%.1f").c_str(),
                  json_number(c.jitter_p99_us(), "%.1f").c_str(), json_number(c.jitter_max_us(), "%.1f").c_str(),
                  static_cast<unsigned long long>(c.cycles()), static_cast<unsigned long long>(c.deadline_misses()),
                  static_cast<unsigned long long>(c.input_deadline_misses()), json_escape(c.last_error().to_string()).c_str());
      for (std::size_t i = 0; i < c.values().size(); ++i)
        std::printf("%s\"%s\":%s", i ? "," : "", json_escape(c.values()[i].name().to_string()).c_str(),
                    json_number(c.values()[i].value()).c_str());
      std::printf("}}");
      first = false;
    }
    std::printf("]\n");
    std::fflush(stdout);
    return static_cast<int>(latest.size());
  }
  std::printf("%-18s %-12s %7s %-9s %9s %12s %9s  %s\n", "COMPONENT", "HOST", "PID", "STATE", "RATE (Hz)",
              "JITTER p99", "MISSES", "LAST ERROR / VALUES");
  for (const auto& [key, c] : latest) {
    std::string extra = c.last_error().to_string();
    for (const auto& v : c.values()) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%s%s=%.4g", extra.empty() ? "" : " ", v.name().c_str(), v.value());
      extra += buf;
    }
    char jitter[32];
    if (c.target_rate_hz() > 0) std::snprintf(jitter, sizeof(jitter), "%.0f us", c.jitter_p99_us());
    else std::snprintf(jitter, sizeof(jitter), "-");
    std::printf("%-18s %-12.12s %7u %-9s %9.1f %12s %9llu  %s\n", c.name().c_str(), c.host().c_str(), c.pid(),
                state_name(c.state()), c.loop_rate_hz(), jitter, static_cast<unsigned long long>(c.deadline_misses()),
                extra.c_str());
  }
  std::fflush(stdout);
  return static_cast<int>(latest.size());
}

void add_status_command(CLI::App& app) {
  auto options = std::make_shared<StatusOptions>();
  CLI::App* cmd = app.add_subcommand("status", "Show the ComponentStatus of every node: rate, jitter, deadline misses");
  add_domain_options(*cmd, options->domain);
  CLI::Option* timeout =
      cmd->add_option("--timeout", options->timeout_s,
                      "Seconds to listen (statuses come at 1 Hz; default 2.5, or 6 in a secure lab, where each "
                      "participant first authenticates with every other)");
  cmd->add_flag("--json", options->json, "One JSON array instead of a table");
  cmd->callback([options, timeout] {
    const char* secure = std::getenv("HX_SECURITY_DIR");
    if (timeout->count() == 0 && secure && *secure) options->timeout_s = 6.0;
    exit_code() = print_status_table(options->domain, options->timeout_s, options->json, false) > 0 ? 0 : 1;
  });
}

}  // namespace hx::cli
