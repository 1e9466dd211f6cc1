// hx record: records the topics of the domain into an MCAP file by running the
// recorder node (hx_recorder, next to hx) in this process's place, so that
// Ctrl-C and SIGTERM reach it directly and it closes the file cleanly.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <iostream>
#include <memory>
#include <vector>

#include "cli.h"

namespace hx::cli {

namespace {

struct RecordOptions {
  DomainOptions domain;
  std::string output;
  std::vector<std::string> topics;
  bool all = false;
  std::vector<std::string> exclude;
  double duration_s = 0.0;
  std::string compression = "zstd";
  double flush_interval_s = 1.0;
  double split_size_mb = 0.0;
  double split_duration_s = 0.0;
  std::string log_level = "warn";
  bool quiet = false;
};

std::string default_file_name() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char name[64];
  std::strftime(name, sizeof(name), "hx-%Y%m%d-%H%M%S.mcap", &local);
  return name;
}

int run_record(RecordOptions& o) {
  if (o.output.empty()) o.output = default_file_name();
  const std::string recorder = executable_directory() + "/hx_recorder";
  std::vector<std::string> args = {recorder,       "--domain",    std::to_string(o.domain.domain_id),
                                   "--log-level",  o.log_level,   "-o",
                                   o.output,       "--compression", o.compression,
                                   "--flush-interval", std::to_string(o.flush_interval_s)};
  if (!o.domain.profiles_file.empty()) args.insert(args.end(), {"--dds-profiles", o.domain.profiles_file});
  if (!o.domain.participant_profile.empty())
    args.insert(args.end(), {"--dds-participant", o.domain.participant_profile});
  if (o.duration_s > 0.0) args.insert(args.end(), {"--duration", std::to_string(o.duration_s)});
  if (!o.all && !o.topics.empty()) {
    args.push_back("--topics");
    args.insert(args.end(), o.topics.begin(), o.topics.end());
  }
  if (!o.exclude.empty()) {
    args.push_back("--exclude");
    args.insert(args.end(), o.exclude.begin(), o.exclude.end());
  }
  if (!o.quiet) args.push_back("--progress");
  if (o.split_size_mb > 0) args.insert(args.end(), {"--split-size", std::to_string(o.split_size_mb)});
  if (o.split_duration_s > 0) args.insert(args.end(), {"--split-duration", std::to_string(o.split_duration_s)});
  if (!o.quiet)
    std::cerr << "hx record: recording " << (o.all || o.topics.empty() ? "every topic" : "the selected topics")
              << " of domain " << o.domain.domain_id << " to "
              << (o.split_size_mb > 0 || o.split_duration_s > 0
                      ? o.output.substr(0, o.output.size() - (o.output.size() > 5 && o.output.rfind(".mcap") == o.output.size() - 5 ? 5 : 0)) +
                            "-0001.mcap, -0002, ..."
                      : o.output)
              << (o.duration_s > 0 ? " for " + std::to_string(o.duration_s) + " s" : " (Ctrl-C to stop)") << "\n";
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  std::cerr << "hx record: cannot run " << recorder << ": " << std::strerror(errno) << "\n";
  return 2;
}

}  // namespace

void add_record_command(CLI::App& app) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand(
      "record", "Record topics (any type, raw CDR, original QoS) into an MCAP file readable by Foxglove");
  add_domain_options(*cmd, options->domain);
  cmd->add_option("-o,--output", options->output, "MCAP file (default: hx-YYYYmmdd-HHMMSS.mcap)");
  cmd->add_option("--topics", options->topics, "Topics to record (names or shell globs, e.g. 'hx/cable/*')");
  cmd->add_flag("--all", options->all, "Record every topic (the default)");
  cmd->add_option("--exclude", options->exclude, "Topics not to record (names or shell globs)");
  cmd->add_option("--duration", options->duration_s, "Stop after this many seconds (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--compression", options->compression, "Chunk compression: zstd, lz4 or none")->capture_default_str();
  cmd->add_option("--flush-interval", options->flush_interval_s,
                  "Seconds between chunk flushes (a crash loses at most this much)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 60.0));
  cmd->add_option("--split-size", options->split_size_mb,
                  "Start a new file once this one holds this many MB (NAME-0001.mcap, -0002, ...; hx info DIR lists "
                  "them)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--split-duration", options->split_duration_s, "Start a new file every this many seconds")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--log-level", options->log_level, "Recorder log level")->capture_default_str();
  cmd->add_flag("-q,--quiet", options->quiet, "No progress line");
  cmd->callback([options] { exit_code() = run_record(*options); });
}

}  // namespace hx::cli
