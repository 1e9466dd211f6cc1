// hx recover, hx cut, hx merge: write a new, indexed MCAP file from one or
// more recordings (components/recorder/include/hx/recorder/rewrite.h).
//
//   hx recover FILE -o FIXED.mcap      a file left by a crash (no summary):
//                                      every message of a complete chunk kept
//   hx cut FILE --start S --end S [--topics T...] -o OUT
//   hx merge A B [C...] -o OUT         recordings of several hosts, by log time
//
// The output is written to OUT.part and renamed when complete, so an
// interrupted command never leaves a half file under the name asked for; an
// existing OUT is refused unless --force. Progress goes to stderr on long work.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/rewrite.h"

namespace hx::cli {

namespace {

using recorder::McapReader;

struct RewriteCommand {
  std::string name;  // recover, cut, merge
  std::vector<std::string> inputs;
  std::string output;
  bool force = false;
  double start_s = 0.0;
  double end_s = -1.0;  // < 0: to the end
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  bool keep_duplicates = false;
  std::string compression = "zstd";
  bool quiet = false;
};

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  return stat(a.c_str(), &sa) == 0 && stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int run_rewrite(const RewriteCommand& c) {
  const std::string who = "hx " + c.name;
  for (const std::string& in : c.inputs) {
    if (same_file(in, c.output)) {
      std::cerr << who << ": the output " << c.output << " is the input " << in << "; write to another file\n";
      return 2;
    }
  }
  struct stat st {};
  if (!c.force && stat(c.output.c_str(), &st) == 0) {
    std::cerr << who << ": " << c.output << " exists (--force to overwrite)\n";
    return 2;
  }
  recorder::McapWriterOptions mcap;
  if (auto compression = recorder::parseCompression(c.compression)) {
    mcap.compression = *compression;
  } else {
    std::cerr << who << ": unknown --compression '" << c.compression << "' (zstd, lz4 or none)\n";
    return 2;
  }
  mcap.library = "hx " + c.name;

  std::vector<McapReader> readers;
  std::vector<McapReader*> inputs;
  readers.reserve(c.inputs.size());
  for (const std::string& path : c.inputs) {
    try {
      readers.push_back(McapReader::openFile(path));
    } catch (const std::exception& e) {
      std::cerr << who << ": " << e.what() << "\n";
      return 2;
    }
    inputs.push_back(&readers.back());
  }
  for (std::size_t i = 0; i < readers.size(); ++i) {
    McapReader& r = readers[i];
    if (!c.quiet)
      for (const auto& d : r.diagnostics()) std::cerr << who << ": " << c.inputs[i] << ": " << d.toString() << "\n";
    if (!r.isIndexed() && c.name != "recover" && !c.quiet)
      std::cerr << who << ": " << c.inputs[i]
                << " has no usable summary (not closed?): read by a scan, every complete chunk kept (hx recover "
                   "writes a fixed copy)\n";
  }

  // The window, in seconds from the first message of the (earliest) input.
  const auto [first_ns, last_ns] = recorder::log_time_span(inputs);
  if (first_ns == 0 && last_ns == 0) {
    std::cerr << who << ": no readable message in " << (c.inputs.size() == 1 ? c.inputs[0] : "the inputs") << "\n";
    return 1;
  }
  recorder::RewriteOptions options;
  options.command = c.name;
  options.topics = c.topics;
  options.exclude = c.exclude;
  options.drop_duplicates = !c.keep_duplicates;
  const double span_s = (last_ns - first_ns) * 1e-9;
  if (c.start_s > span_s) {
    std::cerr << who << ": --start " << c.start_s << " s is past the end of the recording (" << span_s << " s)\n";
    return 2;
  }
  if (c.end_s >= 0 && c.end_s < c.start_s) {
    std::cerr << who << ": --end " << c.end_s << " s is before --start " << c.start_s << " s\n";
    return 2;
  }
  options.start_ns = first_ns + static_cast<uint64_t>(c.start_s * 1e9);
  if (c.end_s >= 0) options.end_ns = first_ns + static_cast<uint64_t>(c.end_s * 1e9);

  const std::string part = c.output + ".part";
  recorder::RewriteReport report;
  try {
    auto writer = recorder::McapWriter::openFile(part, mcap);
    const bool tty = isatty(2);
    int64_t next_print = monotonic_ns() + 1'000'000'000;
    report = recorder::rewrite_recordings(inputs, c.inputs, *writer, options, [&](uint64_t done, uint64_t total) {
      if (c.quiet || monotonic_ns() < next_print) return;
      next_print = monotonic_ns() + 1'000'000'000;
      std::fprintf(stderr, "%s%s: %llu / %llu messages (%3.0f%%)%s", tty ? "\r" : "", who.c_str(),
                   static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                   total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0, tty ? "   " : "\n");
      std::fflush(stderr);
    });
    if (tty && !c.quiet) std::fprintf(stderr, "\r%*s\r", 60, "");
  } catch (const std::exception& e) {
    std::cerr << who << ": writing " << part << ": " << e.what() << "\n";
    std::remove(part.c_str());
    return 1;
  }
  if (std::rename(part.c_str(), c.output.c_str()) != 0) {
    std::cerr << who << ": cannot rename " << part << " to " << c.output << ": " << std::strerror(errno) << "\n";
    return 1;
  }
  if (!c.quiet) {
    std::fprintf(stderr, "%s: %s: %llu messages on %u channels, %.3f s", who.c_str(), c.output.c_str(),
                 static_cast<unsigned long long>(report.messages), report.channels,
                 report.messages ? (report.last_log_time_ns - report.first_log_time_ns) * 1e-9 : 0.0);
    if (report.duplicates) std::fprintf(stderr, ", %llu duplicates dropped", static_cast<unsigned long long>(report.duplicates));
    std::fprintf(stderr, "\n");
    for (const recorder::RewriteInputReport& in : report.inputs)
      std::fprintf(stderr, "  %s: %s, %llu messages read, %llu written, %llu outside the selection%s\n", in.path.c_str(),
                   in.indexed ? "indexed" : "scanned (not closed)", static_cast<unsigned long long>(in.messages_read),
                   static_cast<unsigned long long>(in.messages_written), static_cast<unsigned long long>(in.outside),
                   in.duplicates ? (", " + std::to_string(in.duplicates) + " duplicates").c_str() : "");
  }
  return 0;
}

void add_output_options(CLI::App& cmd, RewriteCommand& c) {
  cmd.add_option("-o,--output", c.output, "The file to write (indexed MCAP)")->required();
  cmd.add_flag("--force", c.force, "Overwrite the output if it exists");
  cmd.add_option("--compression", c.compression, "Chunk compression of the output: zstd, lz4 or none")
      ->capture_default_str();
  cmd.add_flag("-q,--quiet", c.quiet, "No progress or summary");
}

void add_selection_options(CLI::App& cmd, RewriteCommand& c) {
  cmd.add_option("--start", c.start_s, "Seconds from the first message to start at (inclusive)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--end", c.end_s, "Seconds from the first message to end at (inclusive; default: the end)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--topics", c.topics, "Topics to keep (names or shell globs; default: all)");
  cmd.add_option("--exclude", c.exclude, "Topics to leave out");
}

}  // namespace

void add_rewrite_commands(CLI::App& app) {
  {
    auto c = std::make_shared<RewriteCommand>();
    c->name = "recover";
    CLI::App* cmd = app.add_subcommand(
        "recover", "Rebuild the summary and indexes of a recording left by a crash (every complete message kept)");
    cmd->add_option("file", c->inputs, "MCAP file, e.g. one whose recorder was killed")
        ->required()
        ->expected(1)
        ->check(CLI::ExistingFile);
    add_output_options(*cmd, *c);
    cmd->callback([c] { exit_code() = run_rewrite(*c); });
  }
  {
    auto c = std::make_shared<RewriteCommand>();
    c->name = "cut";
    CLI::App* cmd = app.add_subcommand("cut", "Write a time window and/or some topics of a recording to a new file");
    cmd->add_option("file", c->inputs, "MCAP file")->required()->expected(1)->check(CLI::ExistingFile);
    add_selection_options(*cmd, *c);
    add_output_options(*cmd, *c);
    cmd->callback([c] { exit_code() = run_rewrite(*c); });
  }
  {
    auto c = std::make_shared<RewriteCommand>();
    c->name = "merge";
    CLI::App* cmd = app.add_subcommand(
        "merge", "Merge recordings (e.g. of several hosts) into one file ordered by log time; a sample recorded "
                 "on two hosts is kept once");
    cmd->add_option("files", c->inputs, "MCAP files")->required()->expected(2, 64)->check(CLI::ExistingFile);
    add_selection_options(*cmd, *c);
    cmd->add_flag("--keep-duplicates", c->keep_duplicates,
                  "Keep a sample each time it was recorded (same channel, publish time and payload)");
    add_output_options(*cmd, *c);
    cmd->callback([c] { exit_code() = run_rewrite(*c); });
  }
}

}  // namespace hx::cli
