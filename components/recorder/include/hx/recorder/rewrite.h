#pragma once
// Rewriting recordings: the DDS-free half of `hx recover`, `hx cut` and
// `hx merge`. Reads one or more MCAP files (indexed or, for a file left by
// a crash, scanned: every message of a complete, CRC-valid chunk) and writes
// one indexed file holding the selected messages in log-time order:
//
//   - schemas and channels are copied with their names, encodings and
//     metadata (the recorder's QoS); identical ones from several inputs
//     become one (a writer seen by the recorders of two hosts is one channel);
//   - a message keeps its channel, sequence, log and publish times and its
//     payload byte for byte;
//   - with several inputs, the same sample recorded on two hosts (same
//     channel, publish time and payload) is written once and counted;
//   - every Metadata record of the inputs is copied, and one more,
//     "hx.rewrite", says what was done (command, inputs, window, topics).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/mcap_writer.h"

namespace hx::recorder {

struct RewriteOptions {
  std::string command = "rewrite";     ///< recorded in the "hx.rewrite" metadata
  uint64_t start_ns = 0;               ///< log time, inclusive (absolute ns)
  uint64_t end_ns = UINT64_MAX;        ///< log time, inclusive (absolute ns)
  std::vector<std::string> topics;     ///< shell globs; empty: every topic
  std::vector<std::string> exclude;    ///< shell globs
  bool drop_duplicates = true;         ///< with several inputs (see above)
  /// A sample and its copy from another host are at most this far apart in log time.
  uint64_t duplicate_window_ns = 10'000'000'000;
};

struct RewriteInputReport {
  std::string path;
  bool indexed = false;           ///< false: read by a scan (a file not closed)
  uint64_t messages_read = 0;     ///< readable messages in the file
  uint64_t messages_written = 0;  ///< of them, written to the output
  uint64_t outside = 0;           ///< not selected (window or topics)
  uint64_t duplicates = 0;        ///< already written from another input
  std::vector<McapDiagnostic> diagnostics;
};

struct RewriteReport {
  uint64_t messages = 0;  ///< written
  uint64_t duplicates = 0;
  uint32_t schemas = 0;
  uint32_t channels = 0;
  uint32_t metadata = 0;  ///< copied (the "hx.rewrite" record not counted)
  uint64_t first_log_time_ns = 0;
  uint64_t last_log_time_ns = 0;
  std::vector<RewriteInputReport> inputs;
};

/// The first and last log times over every readable message of the inputs
/// (for windows relative to the start of a recording). {0, 0} when empty.
std::pair<uint64_t, uint64_t> log_time_span(const std::vector<McapReader*>& inputs);

/// Writes the selected messages of `inputs` (paths[i] names inputs[i]) to
/// `out`, then closes it. `progress(done, total)` is called about every 64k
/// messages (total = the inputs' message counts). Throws what the writer
/// throws on I/O failure.
RewriteReport rewrite_recordings(const std::vector<McapReader*>& inputs, const std::vector<std::string>& paths,
                                 McapWriter& out, const RewriteOptions& options,
                                 const std::function<void(uint64_t, uint64_t)>& progress = {});

}  // namespace hx::recorder
