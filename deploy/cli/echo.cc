// hx echo TOPIC: prints the samples of any hx type as YAML documents or JSON
// lines, decoded from the wire with the embedded IDL (no compiled-in types).
#include <iostream>
#include <memory>
#include <thread>

#include "cli.h"
#include "hx/core/security.h"
#include "hx/cdr_decoder.h"
#include "hx/core/clock.h"
#include "hx/core/stop.h"
#include "hx/idl_text.h"
#include "scan.h"

namespace hx::cli {

namespace {

struct EchoOptions {
  DomainOptions domain;
  std::string topic;
  int count = 0;
  double timeout_s = 5.0;
  bool json = false;
};

int run_echo(const EchoOptions& options) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  DiscoveryMonitor monitor;
  Participant participant(options.domain.participant("hx_echo"), &monitor);
  const std::string own = own_guid_prefix(participant);
  std::map<std::string, TopicSeen> topics;
  const int64_t deadline = monotonic_ns() + static_cast<int64_t>(options.timeout_s * 1e9);
  while (!stop_flag().load()) {
    apply_discovery(monitor.drain(), own, topics);
    auto it = topics.find(options.topic);
    if (it != topics.end() && !it->second.writers.empty()) break;
    if (monotonic_ns() > deadline) {
      std::cerr << "hx echo: no writer on '" << options.topic << "' within " << options.timeout_s << " s";
      if (!topics.empty()) {
        std::cerr << "; topics with writers:";
        for (const auto& [name, seen] : topics)
          if (!seen.writers.empty()) std::cerr << " " << name;
      }
      std::cerr << "\n";
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (stop_flag().load()) return 0;
  if (const std::string why =
          security::refusal(security::identity_for("hx_echo", true), std::vector<std::string>{options.topic}, false);
      !why.empty()) {
    std::cerr << "hx echo: " << why << "\n";
    return 2;
  }
  const TopicSeen& seen = topics[options.topic];
  const bool known = types.has(seen.type);
  if (!known) std::cerr << "hx echo: type " << seen.type << " is not an hx type; printing sizes only\n";
  Wakeup wakeup;
  RawReader reader(participant, options.topic, seen.type, seen.any_reliable_writer, seen.any_transient_local_writer,
                   &wakeup);
  RawSample sample;
  eprosima::fastdds::dds::SampleInfo info;
  int printed = 0;
  int64_t last_sample_ns = monotonic_ns();
  while (!stop_flag().load()) {
    wakeup.wait_for(std::chrono::milliseconds(50));
    while (reader.take_next(sample, info)) {
      last_sample_ns = monotonic_ns();
      if (!known) {
        std::cout << "{\"bytes\":" << sample.bytes.size() << "}\n";
      } else {
        try {
          const Value v = types.decode(seen.type, sample.bytes);
          if (options.json) std::cout << to_json(v) << "\n";
          else std::cout << "---\n" << to_yaml(v);
        } catch (const IdlError& e) {
          std::cerr << "hx echo: cannot decode a " << sample.bytes.size() << "-byte sample: " << e.what() << "\n";
        }
      }
      std::cout.flush();
      if (options.count > 0 && ++printed >= options.count) return 0;
    }
    if (printed == 0 && monotonic_ns() - last_sample_ns > static_cast<int64_t>(options.timeout_s * 1e9)) {
      std::cerr << "hx echo: a writer on '" << options.topic << "' exists but sent nothing within " << options.timeout_s
                << " s\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace

void add_echo_command(CLI::App& app) {
  auto options = std::make_shared<EchoOptions>();
  CLI::App* cmd = app.add_subcommand("echo", "Print the samples of a topic (any hx type) as YAML or JSON lines");
  add_domain_options(*cmd, options->domain);
  cmd->add_option("topic", options->topic, "Topic name, e.g. hx/cable/a/state (the platform \"a\")")->required();
  cmd->add_option("-n,--count", options->count, "Stop after this many samples (0: until Ctrl-C)")->capture_default_str();
  cmd->add_option("--timeout", options->timeout_s, "Seconds to wait for a writer and its first sample")
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "JSON lines instead of YAML documents");
  cmd->callback([options] { exit_code() = run_echo(*options); });
}

}  // namespace hx::cli
